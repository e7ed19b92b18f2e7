#include "engine/sph/density_eos.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/sph/simd_avx512.hpp"

namespace magchain::sph {

double EquationOfState::pressure(double rho) const {
  const double r = rho / rho0;
  // Whole exponents (the paper's 7) by repeated squaring: a few multiplications instead
  // of std::pow, once per particle and step.
  if (gamma == std::floor(gamma) && gamma >= 1 && gamma <= 64) {
    double power = 1, base = r;
    for (int n = static_cast<int>(gamma); n > 0; n >>= 1, base *= base)
      if (n & 1) power *= base;
    return p0() * (power - 1.0) + pb;
  }
  return p0() * (std::pow(r, gamma) - 1.0) + pb;
}

void compute_density(Particles& p, const NeighbourList& nl, const PeriodicBox& box,
                     const QuinticKernel& kernel, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const std::int32_t* nb = nl.neighbours().data();
  // Positions packed per particle (one 32-byte record a neighbour instead of three loads
  // from three arrays), and one record for the padding entries of the list rows: NaN,
  // so that the r < rcut test drops them.
  struct alignas(32) Pos {
    double x, y, z, pad;
  };
  std::vector<Pos> pos(static_cast<std::size_t>(n) + 1);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) pos[i] = {p.x[i], p.y[i], p.z[i], 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pos[nl.pad_index()] = {nan, nan, nan, 0.0};
  const double rc2 = kernel.rcut * kernel.rcut;
  const Pos* X = pos.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  const double ix = box.inv[0], iy = box.inv[1], iz = box.inv[2];
  const double inv_h = kernel.inv_h, sigma = kernel.sigma, w0 = kernel.w0();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    const double xi = X[i].x, yi = X[i].y, zi = X[i].z;
    double sum = 0;
    const std::int64_t kb = nl.begin(i), ke = nl.padded_end(i);
#if defined(__AVX512F__)
    // The same sum eight neighbours at a time (rows are padded to kRowPad = 8), the
    // eight 32-byte records transposed into x, y, z vectors with 11 shuffles instead of
    // the 24 scalar loads and inserts of the compiler's vectorisation.
    static_assert(NeighbourList::kRowPad == 8);
    {
      const __m512d vxi = _mm512_set1_pd(xi), vyi = _mm512_set1_pd(yi), vzi = _mm512_set1_pd(zi);
      const __m512d vL[3] = {_mm512_set1_pd(Lx), _mm512_set1_pd(Ly), _mm512_set1_pd(Lz)};
      const __m512d vI[3] = {_mm512_set1_pd(ix), _mm512_set1_pd(iy), _mm512_set1_pd(iz)};
      const __m512d vrc2 = _mm512_set1_pd(rc2), vinv_h = _mm512_set1_pd(inv_h);
      const __m512d zero = _mm512_setzero_pd(), c1 = _mm512_set1_pd(1.0),
                    c2 = _mm512_set1_pd(2.0), c3 = _mm512_set1_pd(3.0);
      const __m512d m6 = _mm512_set1_pd(-6.0), p15 = _mm512_set1_pd(15.0);
      const __m512i even = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
      const __m512i odd = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
      __m512d acc = zero;
      for (std::int64_t k = kb; k < ke; k += 8) {
        __m512d z[4];
        for (int l = 0; l < 4; ++l)
          z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(&X[nb[k + 2 * l]].x)),
                                    _mm256_load_pd(&X[nb[k + 2 * l + 1]].x), 1);
        const __m512d t0 = _mm512_unpacklo_pd(z[0], z[1]), t1 = _mm512_unpackhi_pd(z[0], z[1]);
        const __m512d t2 = _mm512_unpacklo_pd(z[2], z[3]), t3 = _mm512_unpackhi_pd(z[2], z[3]);
        const __m512d dx = simd::image8(_mm512_sub_pd(vxi, _mm512_permutex2var_pd(t0, even, t2)), vL[0], vI[0]);
        const __m512d dy = simd::image8(_mm512_sub_pd(vyi, _mm512_permutex2var_pd(t1, even, t3)), vL[1], vI[1]);
        const __m512d dz = simd::image8(_mm512_sub_pd(vzi, _mm512_permutex2var_pd(t0, odd, t2)), vL[2], vI[2]);
        const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        const __m512d q = _mm512_mul_pd(_mm512_mul_pd(r2, simd::inv_sqrt8(r2)), vinv_h);
        const __m512d a = _mm512_max_pd(_mm512_sub_pd(c3, q), zero);
        const __m512d b = _mm512_max_pd(_mm512_sub_pd(c2, q), zero);
        const __m512d c = _mm512_max_pd(_mm512_sub_pd(c1, q), zero);
        const __m512d a2 = _mm512_mul_pd(a, a), b2 = _mm512_mul_pd(b, b), cc = _mm512_mul_pd(c, c);
        const __m512d w = _mm512_fmadd_pd(
            p15, _mm512_mul_pd(_mm512_mul_pd(cc, cc), c),
            _mm512_fmadd_pd(m6, _mm512_mul_pd(_mm512_mul_pd(b2, b2), b), _mm512_mul_pd(_mm512_mul_pd(a2, a2), a)));
        // Entries in the skin and padding entries (NaN) add nothing.
        acc = _mm512_mask_add_pd(acc, _mm512_cmp_pd_mask(r2, vrc2, _CMP_LT_OQ), acc, w);
      }
      sum = _mm512_reduce_add_pd(acc);
    }
#else
#pragma omp simd reduction(+ : sum)
    for (std::int64_t k = kb; k < ke; ++k) {
      const std::int32_t j = nb[k];
      const double dx = PeriodicBox::image(xi - X[j].x, Lx, ix);
      const double dy = PeriodicBox::image(yi - X[j].y, Ly, iy);
      const double dz = PeriodicBox::image(zi - X[j].z, Lz, iz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double q = std::sqrt(r2) * inv_h;
      // Branch-free quintic: each bracket clamped at zero.
      const double a = std::max(3 - q, 0.0), b = std::max(2 - q, 0.0), c = std::max(1 - q, 0.0);
      const double a2 = a * a, b2 = b * b, c2 = c * c;
      const double w = a2 * a2 * a - 6 * (b2 * b2 * b) + 15 * (c2 * c2 * c);
      sum += r2 < rc2 ? w : 0.0;
    }
#endif
    p.d[i] = w0 + sigma * sum;
  }
}

void compute_pressure(Particles& p, double mass, const EquationOfState& eos, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) p.p[i] = eos.pressure(mass * p.d[i]);
}

}  // namespace magchain::sph
