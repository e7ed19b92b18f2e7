#include "engine/sph/forces_eq28.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "engine/sph/pair_pass_jobs.hpp"

// The force pass, compiled once per SIMD target (engine/sph/simd_target.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/sph/forces_eq28.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "engine/sph/neighbour_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace magchain::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The force pass's constants in lanes.
template <class D>
struct ForceLanes {
  hn::Vec<D> central, velocity, eps2, one, tiny, m6, p15;
  ForceLanes(D d, double central_coef, double velocity_coef, double eps2_abs)
      : central(hn::Set(d, central_coef)),
        velocity(hn::Set(d, velocity_coef)),
        eps2(hn::Set(d, eps2_abs)),
        one(hn::Set(d, 1.0)),
        tiny(hn::Set(d, 1e-300)),
        m6(hn::Set(d, -6.0)),
        p15(hn::Set(d, 15.0)) {}
  ForceLanes(D d, const ForceJob& job) : ForceLanes(d, job.central, job.velocity, job.eps2) {}
};

// The sums of row i of the force pass over the neighbours nb[0, count) (count a whole
// number of vectors), lanes of up to 8 neighbours (rows are padded to
// NeighbourList::kRowPad = 8). kVelocityTerm: the viscous operator has a term along v_ij
// (Espanol-Revenga, Morris) besides the central one; kImage: the differences through the
// periodic box (a row that is not interior()). kLimiter: also the no-slip stability
// limiter's sums (ForceSums::limiter).
//
// The constant factors are taken out of the pair sum and applied once a row (job.scale):
// W'(r) = sigma/h (-5) s(q) with s(q) = a^4 - 6 b^4 + 15 c^4, and 1/m. Without the velocity
// term, the records' last field is A/d^2 (ForceJob::rec), so the central coefficient is no
// multiplication either.
struct ForceSums {
  double f[3];
  // kLimiter: sum of k r r^T (xx, yy, zz, xy, xz, yz) with k = A (1/d_i^2 + 1/d_j^2) s/r^3,
  // and sum of the velocity term's coefficient (B (1/d_i^2 + 1/d_j^2) s/r r^2/(r^2 + e h^2)).
  double limiter[7];
};

// With up to four lanes (AVX2, SSE4, the portable target) a row's entries go through
// ForceRowSums in chunks of this many (whole vectors), each in two loops (below).
constexpr std::int64_t kPairChunk = 128;

// nb[0, far) (a whole number of vectors) are far entries (NeighbourList::far_end): the
// kernel's outer bracket alone, which gives the same bits there.
template <bool kVelocityTerm, bool kImage, bool kLimiter, class D>
HWY_INLINE ForceSums ForceRowSums(D d, const PairLanes<D>& pl, const ForceLanes<D>& c,
                                  const double* HWY_RESTRICT R, std::int64_t i,
                                  const std::int32_t* HWY_RESTRICT nb, std::int64_t far,
                                  std::int64_t count) {
  const double* ri = R + 8 * i;
  const auto xi = hn::Set(d, ri[0]), yi = hn::Set(d, ri[1]), zi = hn::Set(d, ri[2]);
  const auto vxi = hn::Set(d, ri[3]), vyi = hn::Set(d, ri[4]), vzi = hn::Set(d, ri[5]);
  const auto Pi = hn::Set(d, ri[6]), Ii = hn::Set(d, ri[7]);
  auto sx = hn::Zero(d), sy = hn::Zero(d), sz = hn::Zero(d);
  hn::Vec<D> lim[7];
  for (auto& v : lim) v = hn::Zero(d);
  // What a vector of pairs needs of its neighbours' records: r_ij, r_ij . v_ij,
  // P_i/d_i^2 + P_j/d_j^2, 1/d_i^2 + 1/d_j^2 (times A without a velocity term), r and
  // 1/r^2; v_ij and max(r^2, tiny) with the velocity term.
  enum Term { kDx, kDy, kDz, kRv, kP, kI, kDist, kInvR2, kDvx, kDvy, kDvz, kRr };
  constexpr int kTerms = kVelocityTerm ? 12 : 8;
  using Terms = hn::Vec<D>[kTerms];
  auto pair_terms = [&](std::int64_t k, Terms& t) HWY_ATTR MAGCHAIN_INLINE_LAMBDA {
    hn::Vec<D> rj[8], r[3];  // the neighbours' records, field by field; r_ij
    LoadRecordsTransposed<8>(d, R, nb + k, rj);
    const auto r2 = RowDifference<kImage>(pl.box, xi, yi, zi, rj[0], rj[1], rj[2], r);
    const auto dvx = hn::Sub(vxi, rj[3]);
    const auto dvy = hn::Sub(vyi, rj[4]);
    const auto dvz = hn::Sub(vzi, rj[5]);
    t[kDx] = r[0];
    t[kDy] = r[1];
    t[kDz] = r[2];
    t[kRv] = hn::MulAdd(r[2], dvz, hn::MulAdd(r[1], dvy, hn::Mul(r[0], dvx)));
    t[kP] = hn::Add(Pi, rj[6]);
    t[kI] = hn::Add(Ii, rj[7]);
    // r and 1/r^2 (coincident particles, r2 = 0, give s(0) = 0 and so zero, not a NaN);
    // 1/r^2 by a division that runs beside the square root (not after it).
    const auto rr = hn::Max(r2, c.tiny);
    t[kDist] = hn::Sqrt(rr);
    t[kInvR2] = hn::Div(c.one, rr);
    if constexpr (kVelocityTerm) {
      t[kDvx] = dvx;
      t[kDvy] = dvy;
      t[kDvz] = dvz;
      t[kRr] = rr;
    }
  };
  auto add_pairs = [&](auto outer_only, const Terms& t) HWY_ATTR {
    const auto dx = t[kDx], dy = t[kDy], dz = t[kDz], inv_r2 = t[kInvR2], Iij = t[kI];
    const auto inv_r = hn::Mul(t[kDist], inv_r2);
    hn::Vec<D> s;
    if constexpr (decltype(outer_only)::value) {
      const auto a = QuinticOuterBracket(d, t[kDist], pl.inv_h);
      const auto a2 = hn::Mul(a, a);
      s = hn::Mul(a2, a2);
    } else {
      hn::Vec<D> a, b, cb;
      QuinticBrackets(d, t[kDist], pl.inv_h, a, b, cb);
      const auto a2 = hn::Mul(a, a), b2 = hn::Mul(b, b), cc = hn::Mul(cb, cb);
      s = hn::MulAdd(c.p15, hn::Mul(cc, cc), hn::MulAdd(c.m6, hn::Mul(b2, b2), hn::Mul(a2, a2)));
    }
    const auto s_over_r = hn::Mul(s, inv_r);  // W'(r)/r without its constant factor
    const auto AIij = kVelocityTerm ? hn::Mul(c.central, Iij) : Iij;
    // Along r_ij = (dx, dy, dz): (A (1/d_i^2 + 1/d_j^2) (r.v)/r^2 - (P_i/d_i^2 +
    // P_j/d_j^2)) W'/r.
    const auto coef = hn::Mul(hn::MulSub(hn::Mul(AIij, t[kRv]), inv_r2, t[kP]), s_over_r);
    // Pairs in the skin (rcut <= r) give s = 0 (the brackets are clamped), as do the
    // padding entries (i itself, at r = 0): they add exact zeros.
    if constexpr (kVelocityTerm) {
      // B (1/d_i^2 + 1/d_j^2) W'/r, times r^2/(r^2 + e h^2) (1 without a regulariser).
      const auto cv = hn::Mul(hn::Mul(hn::Mul(c.velocity, Iij), s_over_r),
                              hn::Div(t[kRr], hn::Add(t[kRr], c.eps2)));
      sx = hn::MulAdd(cv, t[kDvx], hn::MulAdd(coef, dx, sx));
      sy = hn::MulAdd(cv, t[kDvy], hn::MulAdd(coef, dy, sy));
      sz = hn::MulAdd(cv, t[kDvz], hn::MulAdd(coef, dz, sz));
      if constexpr (kLimiter) lim[6] = hn::Add(lim[6], cv);
    } else {
      sx = hn::MulAdd(coef, dx, sx);
      sy = hn::MulAdd(coef, dy, sy);
      sz = hn::MulAdd(coef, dz, sz);
    }
    if constexpr (kLimiter) {
      const auto kr = hn::Mul(hn::Mul(AIij, s_over_r), inv_r2);  // A (1/d_i^2 + 1/d_j^2) s/r^3
      const auto kx = hn::Mul(kr, dx), ky = hn::Mul(kr, dy);
      lim[0] = hn::MulAdd(kx, dx, lim[0]);
      lim[1] = hn::MulAdd(ky, dy, lim[1]);
      lim[2] = hn::MulAdd(hn::Mul(kr, dz), dz, lim[2]);
      lim[3] = hn::MulAdd(kx, dy, lim[3]);
      lim[4] = hn::MulAdd(kx, dz, lim[4]);
      lim[5] = hn::MulAdd(ky, dz, lim[5]);
    }
  };
  if constexpr (hn::MaxLanes(D()) <= 4) {
    // Each chunk in two loops, the pair terms into a buffer and then the kernel and the
    // sums: each loop's chain of dependent operations a vector is short enough that the
    // core overlaps more vectors of it. On AVX-512 one loop is faster (docs/simd.md). The
    // same operations in the same order: the same bits either way.
    HWY_ALIGN double buffer[kTerms * kPairChunk];
    const auto entries = [&](auto outer_only, std::int64_t from, std::int64_t to) HWY_ATTR {
      for (std::int64_t k0 = from; k0 < to; k0 += kPairChunk) {
        const std::int64_t m = std::min(to - k0, kPairChunk);
        for (std::int64_t k = 0; k < m; k += pl.lanes) {
          Terms t;
          pair_terms(k0 + k, t);
          for (int e = 0; e < kTerms; ++e) hn::Store(t[e], d, buffer + e * kPairChunk + k);
        }
        for (std::int64_t k = 0; k < m; k += pl.lanes) {
          Terms t;
          for (int e = 0; e < kTerms; ++e) t[e] = hn::Load(d, buffer + e * kPairChunk + k);
          add_pairs(outer_only, t);
        }
      }
    };
    entries(std::true_type{}, 0, far);
    entries(std::false_type{}, far, count);
  } else {
    for (std::int64_t k = 0; k < far; k += pl.lanes) {
      Terms t;
      pair_terms(k, t);
      add_pairs(std::true_type{}, t);
    }
    for (std::int64_t k = far; k < count; k += pl.lanes) {
      Terms t;
      pair_terms(k, t);
      add_pairs(std::false_type{}, t);
    }
  }
  ForceSums out{};
  out.f[0] = hn::GetLane(hn::SumOfLanes(d, sx));
  out.f[1] = hn::GetLane(hn::SumOfLanes(d, sy));
  out.f[2] = hn::GetLane(hn::SumOfLanes(d, sz));
  if constexpr (kLimiter)
    for (int e = 0; e < 7; ++e) out.limiter[e] = hn::GetLane(hn::SumOfLanes(d, lim[e]));
  return out;
}

// Row i of the force pass, over its list row.
template <bool kVelocityTerm, bool kImage, class D>
HWY_INLINE void ForceRow(D d, const PairLanes<D>& pl, const ForceLanes<D>& c, const ForceJob& job,
                         std::int64_t i) {
  const std::int64_t kb = pl.list->begin(i), ke = pl.list->padded_end(i, pl.lanes);
  const ForceSums sum = ForceRowSums<kVelocityTerm, kImage, false>(d, pl, c, job.rec, i, pl.nb + kb,
                                                                   pl.far_end(i) - kb, ke - kb);
  job.ax[i] = sum.f[0] * job.scale;
  job.ay[i] = sum.f[1] * job.scale;
  job.az[i] = sum.f[2] * job.scale;
}

// Rows [i0, i1) of the force pass (rows in job.skip left alone).
template <bool kVelocityTerm>
void ForceRowsT(const ForceJob& job, std::int64_t i0, std::int64_t i1) {
  using D = hn::CappedTag<double, NeighbourList::kRowPad>;
  const D d;
  const PairLanes<D> pl(d, job.pairs);
  const ForceLanes<D> c(d, job);
  for (std::int64_t i = i0; i < i1; ++i) {
    if (job.skip && job.skip[i]) continue;
    if (pl.interior[i])
      ForceRow<kVelocityTerm, false>(d, pl, c, job, i);
    else
      ForceRow<kVelocityTerm, true>(d, pl, c, job, i);
  }
}

void ForceRowsCentral(const ForceJob& job, std::int64_t i0, std::int64_t i1) {
  ForceRowsT<false>(job, i0, i1);
}
void ForceRowsWithVelocity(const ForceJob& job, std::int64_t i0, std::int64_t i1) {
  ForceRowsT<true>(job, i0, i1);
}

// One no-slip row's pairs with the fluid particles nb[0, count) (no_slip_forces.cpp).
void PlainPairRow(const PlainPairJob& job, std::int64_t i, bool image, const std::int32_t* nb,
                  std::int64_t count, bool limiter, PlainPairSums& out) {
  using D = hn::CappedTag<double, NeighbourList::kRowPad>;
  const D d;
  const PairLanes<D> pl(d, job.pairs);
  const ForceLanes<D> c(d, job.central, job.velocity, job.eps2);
  auto run = [&](auto velocity_term, auto with_image, auto with_limiter) {
    return ForceRowSums<decltype(velocity_term)::value, decltype(with_image)::value,
                        decltype(with_limiter)::value>(d, pl, c, job.rec, i, nb, 0, count);
  };
  using T = std::true_type;
  using F = std::false_type;
  ForceSums sum;
  if (job.velocity != 0)
    sum = image ? (limiter ? run(T{}, T{}, T{}) : run(T{}, T{}, F{}))
                : (limiter ? run(T{}, F{}, T{}) : run(T{}, F{}, F{}));
  else
    sum = image ? (limiter ? run(F{}, T{}, T{}) : run(F{}, T{}, F{}))
                : (limiter ? run(F{}, F{}, T{}) : run(F{}, F{}, F{}));
  for (int k = 0; k < 3; ++k) out.f[k] = sum.f[k] * job.force_scale;
  for (int k = 0; k < 6; ++k) out.rrT[k] = limiter ? sum.limiter[k] * job.drag_scale : 0.0;
  out.velocity = limiter ? sum.limiter[6] * job.drag_scale : 0.0;
}

}  // namespace magchain::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/core_loan.hpp"
#include "engine/sph/simd_dispatch.hpp"

namespace magchain::sph {

ViscousOperator viscous_operator_from_name(const std::string& name) {
  if (name == "paper") return ViscousOperator::Paper;
  if (name == "espanol_revenga") return ViscousOperator::EspanolRevenga;
  if (name == "morris") return ViscousOperator::Morris;
  throw std::invalid_argument("unknown viscous operator \"" + name +
                              "\" (paper, espanol_revenga, morris)");
}

ViscousCoefficients viscous_coefficients(ViscousOperator op, double eta) {
  switch (op) {
    case ViscousOperator::Paper:
      return {(3 + 2) * eta, 0.0, 0.0};
    case ViscousOperator::EspanolRevenga:
      return {5.0 / 6.0 * eta, 5.0 / 6.0 * eta, 0.0};
    case ViscousOperator::Morris:
      return {0.0, eta, 0.01};
  }
  return {(3 + 2) * eta, 0.0, 0.0};
}

void fill_force_records(const Particles& p, const std::vector<double>& vxs,
                        const std::vector<double>& vys, const std::vector<double>& vzs,
                        double central, double velocity, int threads, RecordVector& rec) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  rec.resize(8 * static_cast<std::size_t>(n));
  // Without a velocity term the central coefficient A goes into the records (A/d^2).
  const double id2_scale = velocity != 0 ? 1.0 : central;
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads))
  for (std::int64_t i = 0; i < n; ++i) {
    const double id2 = 1.0 / (p.d[i] * p.d[i]);
    double* r = &rec[8 * i];
    r[0] = p.x[i];
    r[1] = p.y[i];
    r[2] = p.z[i];
    r[3] = vxs[i];
    r[4] = vys[i];
    r[5] = vzs[i];
    r[6] = p.p[i] * id2;
    r[7] = id2_scale * id2;
  }
}

void compute_accelerations(Particles& p, const std::vector<double>& vxs,
                           const std::vector<double>& vys, const std::vector<double>& vzs,
                           const NeighbourList& nl, const PeriodicBox& box,
                           const QuinticKernel& kernel, double eta, double mass, int threads,
                           const std::uint8_t* skip, SimdTarget simd, ViscousOperator op,
                           PassBuffers* buffers) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // Everything a neighbour contributes, packed in one 64-byte record per particle (one
  // cache line per neighbour).
  RecordVector own;
  RecordVector& rec = buffers ? buffers->records : own;
  const ViscousCoefficients vc = viscous_coefficients(op, eta);
  const bool velocity_term = vc.velocity != 0;
  fill_force_records(p, vxs, vys, vzs, vc.central, vc.velocity, threads, rec);
  const ForceJob job{rec.data(),
                     pair_geometry(nl, box, kernel),
                     skip,
                     vc.central,
                     vc.velocity,
                     vc.regulariser * kernel.h * kernel.h,
                     -5.0 * kernel.sigma * kernel.inv_h / mass,  // W'(r) = -5 sigma/h s(q)
                     p.ax.data(),
                     p.ay.data(),
                     p.az.data()};
  using Fn = decltype(HWY_STATIC_DISPATCH(ForceRowsCentral));
  static const SimdEntry<Fn> central_table[] = MAGCHAIN_SIMD_TABLE(ForceRowsCentral);
  static const SimdEntry<Fn> velocity_table[] = MAGCHAIN_SIMD_TABLE(ForceRowsWithVelocity);
  const auto rows =
      velocity_term ? pick_simd(simd, velocity_table) : pick_simd(simd, central_table);
  // Blocks of rows; each row's sum is in list order whatever the block boundaries and
  // whichever thread takes it, so the result does not depend on the thread count.
  BalancedRows own_split;
  BalancedRows& split = buffers ? buffers->force_rows : own_split;
  split.run(n, threads_for_pass(threads),
            [&](std::int64_t i0, std::int64_t i1) { rows(job, i0, i1); });
}

PlainPairs::PlainPairs(const RecordVector& records, const NeighbourList& nl,
                       const PeriodicBox& box, const QuinticKernel& kernel, double central,
                       double velocity, double eps2, SimdTarget simd)
    : job_{records.data(),
           pair_geometry(nl, box, kernel),
           central,
           velocity,
           eps2,
           -5.0 * kernel.sigma * kernel.inv_h,  // W'(r) = -5 sigma/h s(q)
           5.0 * kernel.sigma * kernel.inv_h} {
  static const SimdEntry<decltype(HWY_STATIC_DISPATCH(PlainPairRow))> table[] =
      MAGCHAIN_SIMD_TABLE(PlainPairRow);
  row_ = pick_simd(simd, table);
}

}  // namespace magchain::sph
#endif  // HWY_ONCE
