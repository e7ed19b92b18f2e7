#include "engine/sph/forces_eq28.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  ForceLanes(D d, const ForceJob& job)
      : central(hn::Set(d, job.central)),
        velocity(hn::Set(d, job.velocity)),
        eps2(hn::Set(d, job.eps2)),
        one(hn::Set(d, 1.0)),
        tiny(hn::Set(d, 1e-300)),
        m6(hn::Set(d, -6.0)),
        p15(hn::Set(d, 15.0)) {}
};

// Row i of the force pass, lanes of up to 8 neighbours (rows are padded to
// NeighbourList::kRowPad = 8). kVelocityTerm: the viscous operator has a term along v_ij
// (Espanol-Revenga, Morris) besides the central one; kImage: the differences through the
// periodic box (a row that is not interior()).
//
// The constant factors are taken out of the pair sum and applied once a row (job.scale):
// W'(r) = sigma/h (-5) s(q) with s(q) = a^4 - 6 b^4 + 15 c^4, and 1/m. Without the velocity
// term, the records' last field is A/d^2 (ForceJob::rec), so the central coefficient is no
// multiplication either.
template <bool kVelocityTerm, bool kImage, class D>
HWY_INLINE void ForceRow(D d, const PairLanes<D>& pl, const ForceLanes<D>& c, const ForceJob& job,
                         std::int64_t i) {
  const double* R = job.rec;
  const double* ri = R + 8 * i;
  const auto xi = hn::Set(d, ri[0]), yi = hn::Set(d, ri[1]), zi = hn::Set(d, ri[2]);
  const auto vxi = hn::Set(d, ri[3]), vyi = hn::Set(d, ri[4]), vzi = hn::Set(d, ri[5]);
  const auto Pi = hn::Set(d, ri[6]), Ii = hn::Set(d, ri[7]);
  auto sx = hn::Zero(d), sy = hn::Zero(d), sz = hn::Zero(d);
  const std::int64_t kb = pl.list->begin(i), ke = pl.list->padded_end(i, pl.lanes);
  // With up to four lanes (AVX2, SSE4) a record is transposed in two halves, the second
  // (vy, vz, P/d^2, A/d^2) after the kernel's terms: fewer vectors live at once, where
  // there are 16 registers (the AVX-512 transpose takes the whole record at once).
  constexpr bool kHalves = hn::MaxLanes(D()) <= 4;
  for (std::int64_t k = kb; k < ke; k += pl.lanes) {
    hn::Vec<D> rj[8], r[3];  // the neighbours' records, field by field; r_ij
    hn::Vec<D> r2;
    if constexpr (kHalves) {
      hn::Vec<D> first[4];
      LoadRecordsTransposed<4, D, 8, 0>(d, R, pl.nb + k, first);
      for (int f = 0; f < 4; ++f) rj[f] = first[f];
      r2 = RowDifference<kImage>(pl.box, xi, yi, zi, rj[0], rj[1], rj[2], r);
    } else {
      r2 = LoadNeighbours<8, kImage>(d, pl, R, k, xi, yi, zi, rj, r);
    }
    const auto dx = r[0], dy = r[1], dz = r[2];
    // r and 1/r (coincident particles, r2 = 0, give s(0) = 0 and so zero, not a NaN).
    const auto rr = hn::Max(r2, c.tiny);
    const auto dist = hn::Sqrt(rr);
    // 1/r^2 by a division that runs beside the square root (not after it), 1/r from both.
    const auto inv_r2 = hn::Div(c.one, rr);
    const auto inv_r = hn::Mul(dist, inv_r2);
    hn::Vec<D> a, b, cb;
    QuinticBrackets(d, dist, pl.inv_h, a, b, cb);
    const auto a2 = hn::Mul(a, a), b2 = hn::Mul(b, b), cc = hn::Mul(cb, cb);
    const auto s =
        hn::MulAdd(c.p15, hn::Mul(cc, cc), hn::MulAdd(c.m6, hn::Mul(b2, b2), hn::Mul(a2, a2)));
    const auto s_over_r = hn::Mul(s, inv_r);  // W'(r)/r without its constant factor
    if constexpr (kHalves) {
      hn::Vec<D> second[4];
      LoadRecordsTransposed<4, D, 8, 4>(d, R, pl.nb + k, second);
      for (int f = 0; f < 4; ++f) rj[4 + f] = second[f];
    }
    const auto dvx = hn::Sub(vxi, rj[3]);
    const auto dvy = hn::Sub(vyi, rj[4]);
    const auto dvz = hn::Sub(vzi, rj[5]);
    const auto Pj = rj[6], Ij = rj[7];
    const auto rv = hn::MulAdd(dz, dvz, hn::MulAdd(dy, dvy, hn::Mul(dx, dvx)));  // r_ij . v_ij
    const auto Iij = hn::Add(Ii, Ij);
    const auto AIij = kVelocityTerm ? hn::Mul(c.central, Iij) : Iij;
    // Along r_ij = (dx, dy, dz): (A (1/d_i^2 + 1/d_j^2) (r.v)/r^2 - (P_i/d_i^2 +
    // P_j/d_j^2)) W'/r.
    const auto coef = hn::Mul(hn::MulSub(hn::Mul(AIij, rv), inv_r2, hn::Add(Pi, Pj)), s_over_r);
    // Pairs in the skin (rcut <= r) give s = 0 (the brackets are clamped), as do the
    // padding entries (i itself, at r = 0): they add exact zeros.
    if constexpr (kVelocityTerm) {
      // B (1/d_i^2 + 1/d_j^2) W'/r, times r^2/(r^2 + e h^2) (1 without a regulariser).
      const auto cv =
          hn::Mul(hn::Mul(hn::Mul(c.velocity, Iij), s_over_r), hn::Div(rr, hn::Add(rr, c.eps2)));
      sx = hn::MulAdd(cv, dvx, hn::MulAdd(coef, dx, sx));
      sy = hn::MulAdd(cv, dvy, hn::MulAdd(coef, dy, sy));
      sz = hn::MulAdd(cv, dvz, hn::MulAdd(coef, dz, sz));
    } else {
      sx = hn::MulAdd(coef, dx, sx);
      sy = hn::MulAdd(coef, dy, sy);
      sz = hn::MulAdd(coef, dz, sz);
    }
  }
  job.ax[i] = hn::GetLane(hn::SumOfLanes(d, sx)) * job.scale;
  job.ay[i] = hn::GetLane(hn::SumOfLanes(d, sy)) * job.scale;
  job.az[i] = hn::GetLane(hn::SumOfLanes(d, sz)) * job.scale;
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

void compute_accelerations(Particles& p, const std::vector<double>& vxs,
                           const std::vector<double>& vys, const std::vector<double>& vzs,
                           const NeighbourList& nl, const PeriodicBox& box,
                           const QuinticKernel& kernel, double eta, double mass, int threads,
                           const std::uint8_t* skip, SimdTarget simd, ViscousOperator op,
                           PassBuffers* buffers) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // Everything a neighbour contributes, packed in one 64-byte record per particle (one
  // cache line per neighbour).
  std::vector<double> own;
  std::vector<double>& rec = buffers ? buffers->records : own;
  rec.resize(8 * static_cast<std::size_t>(n));
  const ViscousCoefficients vc = viscous_coefficients(op, eta);
  const bool velocity_term = vc.velocity != 0;
  // Without a velocity term the central coefficient A goes into the records (A/d^2).
  const double id2_scale = velocity_term ? 1.0 : vc.central;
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
  // Blocks of rows; each row's sum is in list order whatever the block boundaries, so
  // the result does not depend on the thread count.
  constexpr std::int64_t kBlock = 64;
  const std::int64_t blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads))
  for (std::int64_t b = 0; b < blocks; ++b) rows(job, b * kBlock, std::min(n, (b + 1) * kBlock));
}

}  // namespace magchain::sph
#endif  // HWY_ONCE
