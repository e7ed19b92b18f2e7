#include "engine/sph/forces_eq28.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/sph/simd_avx512.hpp"

namespace magchain::sph {

namespace {

// One neighbour's record: position, velocity, P/d^2, 1/d^2 (64 bytes, one cache line).
struct alignas(64) Rec {
  double x, y, z, vx, vy, vz, pd2, id2;
};

#if defined(__AVX512F__)
// The records of eight neighbours, one per vector, into eight vectors of one field each
// (f[0] = the eight x, ..., f[7] = the eight 1/d^2): an 8 x 8 transpose in 24 shuffles.
// The compiler's own vectorisation of the loop below builds each field vector from
// eight scalar loads (64 loads and 56 inserts per eight neighbours); this loads each
// record once (bench_sph_throughput, README "Tests and benchmarks").
inline void transpose8(const __m512d r[8], __m512d f[8]) {
  __m512d t[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_unpacklo_pd(r[2 * k], r[2 * k + 1]);      // fields 0 2 4 6 of rows 2k, 2k+1
    t[2 * k + 1] = _mm512_unpackhi_pd(r[2 * k], r[2 * k + 1]);  // fields 1 3 5 7
  }
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  // u[0]: fields 0|4 of rows 0-3; u[1]: 2|6; u[2]: 1|5; u[3]: 3|7; u[4..7]: rows 4-7.
  __m512d u[8];
  for (int h = 0; h < 2; ++h) {
    u[4 * h + 0] = _mm512_permutex2var_pd(t[4 * h + 0], lo, t[4 * h + 2]);
    u[4 * h + 1] = _mm512_permutex2var_pd(t[4 * h + 0], hi, t[4 * h + 2]);
    u[4 * h + 2] = _mm512_permutex2var_pd(t[4 * h + 1], lo, t[4 * h + 3]);
    u[4 * h + 3] = _mm512_permutex2var_pd(t[4 * h + 1], hi, t[4 * h + 3]);
  }
  const __m512i first = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
  const __m512i second = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  const int field_of[4][2] = {{0, 4}, {2, 6}, {1, 5}, {3, 7}};
  for (int k = 0; k < 4; ++k) {
    f[field_of[k][0]] = _mm512_permutex2var_pd(u[k], first, u[k + 4]);
    f[field_of[k][1]] = _mm512_permutex2var_pd(u[k], second, u[k + 4]);
  }
}

#endif

}  // namespace

void compute_accelerations(Particles& p, const std::vector<double>& vxs,
                           const std::vector<double>& vys, const std::vector<double>& vzs,
                           const NeighbourList& nl, const PeriodicBox& box,
                           const QuinticKernel& kernel, double eta, double mass, int threads,
                           const std::uint8_t* skip) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // Everything a neighbour contributes, packed in one 64-byte record per particle (one
  // cache line per neighbour). Record n is the one of the padding entries of the list
  // rows: NaN, so that the r < rcut test drops them.
  std::vector<Rec> rec(static_cast<std::size_t>(n) + 1);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    const double id2 = 1.0 / (p.d[i] * p.d[i]);
    rec[i] = {p.x[i], p.y[i], p.z[i], vxs[i], vys[i], vzs[i], p.p[i] * id2, id2};
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rec[nl.pad_index()] = {nan, nan, nan, nan, nan, nan, nan, nan};
  const std::int32_t* nb = nl.neighbours().data();
  const Rec* R = rec.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  const double ix = box.inv[0], iy = box.inv[1], iz = box.inv[2];
  const double rc2 = kernel.rcut * kernel.rcut;
  const double inv_h = kernel.inv_h;
  const double dw_scale = kernel.sigma * kernel.inv_h;  // W'(r) = dw_scale * s(q)
  const double visc = (3 + 2) * eta;                    // (D + 2) eta0
  const double inv_m = 1.0 / mass;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    if (skip && skip[i]) continue;
    const double xi = R[i].x, yi = R[i].y, zi = R[i].z;
    const double vxi = R[i].vx, vyi = R[i].vy, vzi = R[i].vz;
    const double Pi = R[i].pd2, Ii = R[i].id2;
    double fx = 0, fy = 0, fz = 0;
    // SIMD reduction: the lanes' order is fixed by the binary, so each particle's sum is
    // the same for any thread count.
    const std::int64_t kb = nl.begin(i), ke = nl.padded_end(i);
#if defined(__AVX512F__)
    // The same arithmetic, eight neighbours at a time (rows are padded to kRowPad = 8).
    static_assert(NeighbourList::kRowPad == 8);
    {
      const __m512d vxi8 = _mm512_set1_pd(xi), vyi8 = _mm512_set1_pd(yi), vzi8 = _mm512_set1_pd(zi);
      const __m512d vvx = _mm512_set1_pd(vxi), vvy = _mm512_set1_pd(vyi), vvz = _mm512_set1_pd(vzi);
      const __m512d vPi = _mm512_set1_pd(Pi), vIi = _mm512_set1_pd(Ii);
      const __m512d vLx = _mm512_set1_pd(Lx), vLy = _mm512_set1_pd(Ly), vLz = _mm512_set1_pd(Lz);
      const __m512d vix = _mm512_set1_pd(ix), viy = _mm512_set1_pd(iy), viz = _mm512_set1_pd(iz);
      const __m512d vrc2 = _mm512_set1_pd(rc2), vinv_h = _mm512_set1_pd(inv_h);
      const __m512d vdw = _mm512_set1_pd(dw_scale), vvisc = _mm512_set1_pd(visc);
      const __m512d zero = _mm512_setzero_pd();
      const __m512d c1 = _mm512_set1_pd(1.0), c2 = _mm512_set1_pd(2.0), c3 = _mm512_set1_pd(3.0);
      const __m512d m5 = _mm512_set1_pd(-5.0), p30 = _mm512_set1_pd(30.0), m75 = _mm512_set1_pd(-75.0);
      __m512d sx = zero, sy = zero, sz = zero;
      for (std::int64_t k = kb; k < ke; k += 8) {
        __m512d r[8], f[8];
        for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(&R[nb[k + l]].x);
        transpose8(r, f);
        const __m512d dx = simd::image8(_mm512_sub_pd(vxi8, f[0]), vLx, vix);
        const __m512d dy = simd::image8(_mm512_sub_pd(vyi8, f[1]), vLy, viy);
        const __m512d dz = simd::image8(_mm512_sub_pd(vzi8, f[2]), vLz, viz);
        const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        const __m512d inv_r = simd::inv_sqrt8(r2);
        const __m512d q = _mm512_mul_pd(_mm512_mul_pd(r2, inv_r), vinv_h);
        const __m512d a = _mm512_max_pd(_mm512_sub_pd(c3, q), zero);
        const __m512d b = _mm512_max_pd(_mm512_sub_pd(c2, q), zero);
        const __m512d c = _mm512_max_pd(_mm512_sub_pd(c1, q), zero);
        const __m512d a2 = _mm512_mul_pd(a, a), b2 = _mm512_mul_pd(b, b), c2v = _mm512_mul_pd(c, c);
        const __m512d poly = _mm512_fmadd_pd(
            m75, _mm512_mul_pd(c2v, c2v),
            _mm512_fmadd_pd(p30, _mm512_mul_pd(b2, b2), _mm512_mul_pd(m5, _mm512_mul_pd(a2, a2))));
        const __m512d dw = _mm512_mul_pd(vdw, poly);  // W'(r)
        const __m512d dvx = _mm512_sub_pd(vvx, f[3]), dvy = _mm512_sub_pd(vvy, f[4]),
                      dvz = _mm512_sub_pd(vvz, f[5]);
        const __m512d ev_over_r = _mm512_mul_pd(
            _mm512_fmadd_pd(dz, dvz, _mm512_fmadd_pd(dy, dvy, _mm512_mul_pd(dx, dvx))),
            _mm512_mul_pd(inv_r, inv_r));
        const __m512d coef = _mm512_mul_pd(
            _mm512_fmsub_pd(_mm512_mul_pd(vvisc, _mm512_add_pd(vIi, f[7])), ev_over_r,
                            _mm512_add_pd(vPi, f[6])),
            _mm512_mul_pd(dw, inv_r));
        // Pairs in the skin (rcut <= r) and padding entries (NaN) contribute nothing.
        const __mmask8 in = _mm512_cmp_pd_mask(r2, vrc2, _CMP_LT_OQ);
        sx = _mm512_mask3_fmadd_pd(coef, dx, sx, in);
        sy = _mm512_mask3_fmadd_pd(coef, dy, sy, in);
        sz = _mm512_mask3_fmadd_pd(coef, dz, sz, in);
      }
      fx = _mm512_reduce_add_pd(sx);
      fy = _mm512_reduce_add_pd(sy);
      fz = _mm512_reduce_add_pd(sz);
    }
#else
#pragma omp simd reduction(+ : fx, fy, fz)
    for (std::int64_t k = kb; k < ke; ++k) {
      const std::int32_t j = nb[k];
      const Rec& nj = R[j];
      const double dx = PeriodicBox::image(xi - nj.x, Lx, ix);
      const double dy = PeriodicBox::image(yi - nj.y, Ly, iy);
      const double dz = PeriodicBox::image(zi - nj.z, Lz, iz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      // Pairs in the skin (rcut <= r) and padding entries contribute exactly zero.
      // (Coincident particles, r2 = 0, contribute zero instead of a NaN.)
      const double inv_r = inv_sqrt(r2);
      const double q = r2 * inv_r * inv_h;
      const double a = std::max(3 - q, 0.0), b = std::max(2 - q, 0.0), c = std::max(1 - q, 0.0);
      const double a2 = a * a, b2 = b * b, c2 = c * c;
      const double dw = dw_scale * (-5 * (a2 * a2) + 30 * (b2 * b2) - 75 * (c2 * c2));  // W'(r)
      const double dvx = vxi - nj.vx, dvy = vyi - nj.vy, dvz = vzi - nj.vz;
      const double ev_over_r = (dx * dvx + dy * dvy + dz * dvz) * (inv_r * inv_r);  // (e.v)/r
      // Force along e_ij = (dx, dy, dz)/r; divide by r once for both terms.
      const double coef = (-(Pi + nj.pd2) + visc * (Ii + nj.id2) * ev_over_r) * (dw * inv_r);
      const bool in = r2 < rc2;
      fx += in ? coef * dx : 0.0;
      fy += in ? coef * dy : 0.0;
      fz += in ? coef * dz : 0.0;
    }
#endif
    p.ax[i] = fx * inv_m;
    p.ay[i] = fy * inv_m;
    p.az[i] = fz * inv_m;
  }
}

}  // namespace magchain::sph
