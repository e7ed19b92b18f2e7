#include "engine/sph/density_eos.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "engine/sph/pair_pass_jobs.hpp"

// The density pass, compiled once per SIMD target (engine/sph/simd_target.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/sph/density_eos.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "engine/sph/neighbour_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace magchain::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// sum_j w(q_ij) over the list row of i, lanes of up to 8 neighbours (list rows are padded
// to NeighbourList::kRowPad = 8 entries, a multiple of every lane count); kImage: through
// the periodic box (a row that is not interior()).
template <bool kImage, class D>
HWY_INLINE double DensityRowSum(D d, const PairLanes<D>& pl, const double* HWY_RESTRICT X,
                                std::int64_t i) {
  const auto zero = hn::Zero(d), m6 = hn::Set(d, -6.0), p15 = hn::Set(d, 15.0);
  const auto xi = hn::Set(d, X[4 * i]), yi = hn::Set(d, X[4 * i + 1]),
             zi = hn::Set(d, X[4 * i + 2]);
  auto acc = zero;
  // Pairs in the skin (rcut <= r) give w = 0 (the brackets are clamped); the padding
  // entries past end(i) (i itself) are left out of the row's last vector. The far entries
  // first, with the outer bracket alone (the others are zero there: the same bits).
  const std::int64_t kb = pl.list->begin(i), kf = pl.far_end(i), e = pl.list->end(i),
                     ke = pl.list->padded_end(i, pl.lanes);
  // Each chunk of the row in two loops: the distances r_ij (loads, transpose, square root)
  // into a buffer, then the kernel and the sum. Each loop's chain of dependent operations a
  // vector is then short enough that the core overlaps many vectors of it; in one loop the
  // square root sat in the middle of a chain from the loads to the sum, which left the core
  // waiting (docs/simd.md). The same operations in the same order: the same bits.
  constexpr std::int64_t kChunk = 128;
  HWY_ALIGN double dist[kChunk];
  const auto entries = [&](auto outer_only, std::int64_t from, std::int64_t to) HWY_ATTR {
    for (std::int64_t k0 = from; k0 < to; k0 += kChunk) {
      const std::int64_t m = std::min(to - k0, kChunk);
      for (std::int64_t k = 0; k < m; k += pl.lanes) {
        hn::Vec<D> xj[4], r[3];  // the neighbours' positions; minimum-image r_ij
        hn::Store(hn::Sqrt(LoadNeighbours<4, kImage>(d, pl, X, k0 + k, xi, yi, zi, xj, r)), d,
                  dist + k);
      }
      for (std::int64_t k = 0; k < m; k += pl.lanes) {
        hn::Vec<D> w;
        if constexpr (decltype(outer_only)::value) {
          const auto a = QuinticOuterBracket(d, hn::Load(d, dist + k), pl.inv_h);
          const auto a2 = hn::Mul(a, a);
          w = hn::Mul(hn::Mul(a2, a2), a);
        } else {
          hn::Vec<D> a, b, c;
          QuinticBrackets(d, hn::Load(d, dist + k), pl.inv_h, a, b, c);
          const auto a2 = hn::Mul(a, a), b2 = hn::Mul(b, b), cc = hn::Mul(c, c);
          w = hn::MulAdd(p15, hn::Mul(hn::Mul(cc, cc), c),
                         hn::MulAdd(m6, hn::Mul(hn::Mul(b2, b2), b), hn::Mul(hn::Mul(a2, a2), a)));
        }
        const std::int64_t at = k0 + k;
        acc = at + pl.lanes <= e
                  ? hn::Add(acc, w)
                  : hn::Add(acc,
                            hn::IfThenElseZero(hn::FirstN(d, static_cast<std::size_t>(e - at)), w));
      }
    }
  };
  entries(std::true_type{}, kb, kf);
  entries(std::false_type{}, kf, ke);
  return hn::GetLane(hn::SumOfLanes(d, acc));
}

// Rows [i0, i1): d_i = w0 + sigma sum_j w(q_ij).
void DensityRows(const DensityJob& job, std::int64_t i0, std::int64_t i1) {
  using D = hn::CappedTag<double, NeighbourList::kRowPad>;
  const D d;
  const PairLanes<D> pl(d, job.pairs);
  for (std::int64_t i = i0; i < i1; ++i) {
    const double sum = pl.interior[i] ? DensityRowSum<false>(d, pl, job.pos, i)
                                      : DensityRowSum<true>(d, pl, job.pos, i);
    job.d[i] = job.w0 + job.sigma * sum;
  }
}

}  // namespace magchain::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/core_loan.hpp"
#include "engine/sph/simd_dispatch.hpp"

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
                     const QuinticKernel& kernel, int threads, SimdTarget simd,
                     PassBuffers* buffers) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // Positions packed per particle (one 32-byte record a neighbour instead of loads from
  // three arrays).
  RecordVector own;
  RecordVector& pos = buffers ? buffers->positions : own;
  pos.resize(4 * static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads))
  for (std::int64_t i = 0; i < n; ++i) {
    pos[4 * i] = p.x[i];
    pos[4 * i + 1] = p.y[i];
    pos[4 * i + 2] = p.z[i];
    pos[4 * i + 3] = 0.0;
  }
  const DensityJob job{pos.data(), pair_geometry(nl, box, kernel), kernel.sigma, kernel.w0(),
                       p.d.data()};
  static const SimdEntry<decltype(HWY_STATIC_DISPATCH(DensityRows))> table[] =
      MAGCHAIN_SIMD_TABLE(DensityRows);
  const auto rows = pick_simd(simd, table);
  // Blocks of rows; each row's sum is in list order whatever the block boundaries and
  // whichever thread takes it.
  BalancedRows own_split;
  BalancedRows& split = buffers ? buffers->density_rows : own_split;
  split.run(n, threads_for_pass(threads),
            [&](std::int64_t i0, std::int64_t i1) { rows(job, i0, i1); });
}

void compute_pressure(Particles& p, double mass, const EquationOfState& eos, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads))
  for (std::int64_t i = 0; i < n; ++i) p.p[i] = eos.pressure(mass * p.d[i]);
}

}  // namespace magchain::sph
#endif  // HWY_ONCE
