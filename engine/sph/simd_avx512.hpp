// AVX-512 pieces shared by the hand-vectorised pair passes (density_eos.cpp,
// forces_eq28.cpp): eight pairs at a time, the formulas of their portable loops (not
// their bits: fused multiply-adds, and 1/sqrt by Newton steps). Within one binary the
// sums are still in a fixed order, so the thread count does not change the bits.
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

namespace magchain::sph::simd {

// PeriodicBox::image for eight differences: d - len * nearbyint(d / len).
inline __m512d image8(__m512d d, __m512d len, __m512d inv_len) {
  const __m512d cells =
      _mm512_roundscale_pd(_mm512_mul_pd(d, inv_len), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  return _mm512_fnmadd_pd(len, cells, d);
}

// 1/sqrt(max(r2, 1e-300)) to within a few ulp: the 14-bit estimate of vrsqrt14pd and two
// Newton steps y <- y (3 - r2 y^2)/2 (relative error 2^-14 -> 2^-27 -> 2^-53), in place of
// a square root and a division (README "Tests and benchmarks": bench_sph_chain).
inline __m512d inv_sqrt8(__m512d r2) {
  const __m512d x = _mm512_max_pd(r2, _mm512_set1_pd(1e-300));
  const __m512d half = _mm512_set1_pd(0.5), three = _mm512_set1_pd(3.0);
  __m512d y = _mm512_rsqrt14_pd(x);
  for (int k = 0; k < 2; ++k)
    y = _mm512_mul_pd(_mm512_mul_pd(half, y), _mm512_fnmadd_pd(_mm512_mul_pd(x, y), y, three));
  return y;
}

}  // namespace magchain::sph::simd
#endif
