#include "engine/sph/no_slip_forces.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "engine/core_loan.hpp"
#include "engine/sph/forces_eq28.hpp"

namespace magchain::sph {

std::vector<std::int32_t> no_slip_rows(const Particles& p, const NeighbourList& nl,
                                       std::vector<std::uint8_t>& mask, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  mask.resize(static_cast<std::size_t>(n));
  const std::int32_t* nb = nl.neighbours().data();
  const std::int32_t* bead = p.bead.data();
  std::uint8_t* near = mask.data();
  // Each row on the thread the passes give it (static split), then the rows in order.
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads))
  for (std::int64_t i = 0; i < n; ++i) {
    bool b = bead[i] >= 0;
    for (std::int64_t k = nl.begin(i), e = nl.end(i); k < e && !b; ++k)
      b = bead[NeighbourList::index_of(nb[k])] >= 0;
    near[i] = b;
  }
  std::vector<std::int32_t> rows;
  for (std::int64_t i = 0; i < n; ++i)
    if (near[i]) rows.push_back(static_cast<std::int32_t>(i));
  return rows;
}

namespace {

struct Kinematics {       // what the no-slip rule needs of a bead, world frame
  Vec3 X, arm, v, omega;  // sphere centre, X - com, com velocity, angular velocity
  double a;
};

// The artificial velocity of bead particle c (at xc) in its pair with fluid particle f,
// v = base - extrapolated: base is the bead's velocity at c (rigid reference) or at f's
// surface point, extrapolated = ratio (v_f - that reference velocity at f's side), its
// tangential part times k with the curvature term. ratio: the largest amplification
// (ratio k with the curvature term), which the limiter bounds. gamma (0 <= gamma <= 1)
// scales the ratio: the stability limiter's factor for f.
struct Artificial {
  Vec3 v, extrapolated;
  double ratio;
};

Artificial artificial_velocity(const Vec3& xf, const Vec3& vf, const Vec3& xc, const Kinematics& B,
                               const PeriodicBox& box, const NoSlipSettings& s, double gamma) {
  const Vec3 rf(PeriodicBox::image(xf.x() - B.X.x(), box.L[0], box.inv[0]),
                PeriodicBox::image(xf.y() - B.X.y(), box.L[1], box.inv[1]),
                PeriodicBox::image(xf.z() - B.X.z(), box.L[2], box.inv[2]));
  const Vec3 rc(PeriodicBox::image(xc.x() - B.X.x(), box.L[0], box.inv[0]),
                PeriodicBox::image(xc.y() - B.X.y(), box.L[1], box.inv[1]),
                PeriodicBox::image(xc.z() - B.X.z(), box.L[2], box.inv[2]));
  const double R = rf.norm();
  const Vec3 n = rf / std::max(R, 1e-300);
  const double d_f = R - B.a;
  const double d_c = B.a - rc.dot(n);
  const double cap = s.beta_max - 1;
  double ratio;
  if (s.min_distance > 0)
    ratio = std::min(d_c / std::max(d_f, s.min_distance), cap);
  else
    ratio = d_f > 0 ? std::min(d_c / d_f, cap) : cap;
  ratio *= gamma;
  if (s.rigid_reference) {  // relative to the bead's rigid motion at f and at c
    const Vec3 uf = B.v + B.omega.cross(B.arm + rf);
    const Vec3 uc = B.v + B.omega.cross(B.arm + rc);
    const Vec3 w = vf - uf;
    if (s.curvature) {  // the tangential part to second order (header); k >= 1
      const double k = (1 + std::max(d_f, 0.0) / B.a) * (1 + d_c / B.a);
      const Vec3 w_n = n * n.dot(w);
      const Vec3 ext = ratio * (k * (w - w_n) + w_n);
      return {uc - ext, ext, ratio * k};  // ratio k bounds the amplification (limiter)
    }
    const Vec3 ext = ratio * w;
    return {uc - ext, ext, ratio};
  }
  const Vec3 vs = B.v + B.omega.cross(B.arm + B.a * n);  // relative to the surface point
  const Vec3 ext = ratio * (vf - vs);
  return {vs - ext, ext, ratio};
}

// The largest gamma in [0, 1] with dt lambda_max(A_base + gamma A_ext)/m <= c_max, from
// lambda_max(A + g B) <= lambda_max(A) + g lambda_max(B) (a bound, so the limited
// particle ends up at or below c_max); 1 if the unscaled sum is within it.
double stiffness_factor(const Mat3& A_base, const Mat3& A_ext, double rate_max) {
  const Mat3 sum = A_base + A_ext;
  if (sum.trace() <= rate_max) return 1.0;  // the trace bounds the largest eigenvalue
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(sum, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues()(2) <= rate_max) return 1.0;
  eig.computeDirect(A_base, Eigen::EigenvaluesOnly);
  const double base = eig.eigenvalues()(2);
  eig.computeDirect(A_ext, Eigen::EigenvaluesOnly);
  const double ext = eig.eigenvalues()(2);
  return std::clamp((rate_max - base) / ext, 0.0, 1.0);
}

}  // namespace

std::int64_t compute_no_slip_accelerations(Particles& p, const std::vector<std::int32_t>& rows,
                                           const std::vector<RigidBead>& beads,
                                           const NeighbourList& nl, const PeriodicBox& box,
                                           const QuinticKernel& kernel, const NoSlipSettings& s,
                                           int threads, PassBuffers* buffers) {
  std::vector<Kinematics> kin(beads.size());
  for (std::size_t b = 0; b < beads.size(); ++b) {
    const RigidBead& B = beads[b];
    const Vec3 arm = B.q * B.centre_body;
    kin[b] = {B.com + arm, arm, B.v, B.omega, B.radius};
  }
  const std::int32_t* nb = nl.neighbours().data();
  const double rc2 = kernel.rcut * kernel.rcut;
  const double inv_h = kernel.inv_h, dw_scale = kernel.sigma * kernel.inv_h;
  const double visc = s.central * s.eta, visc_v = s.velocity * s.eta;
  const double inv_m = 1.0 / s.mass;
  const std::int64_t nrows = static_cast<std::int64_t>(rows.size());
  const bool bead_bead = s.bead_bead_pairs;
  const bool limit = s.stiffness_max > 0 && s.dt > 0;
  const double rate_max = limit ? s.stiffness_max / s.dt * s.mass : 0;  // on A (force/velocity)
  // The limiter's factor of each fluid particle, set by its own row (first loop) and read
  // by the bead particles' rows (second loop), so both sides of a pair use the same. Only
  // rows set it, and they put it back to 1 at the end: a kept buffer is all 1 between calls.
  std::vector<double> own;
  std::vector<double>& gamma = buffers ? buffers->gamma : own;
  gamma.resize(p.size(), 1.0);
  // A fluid row's pairs with fluid particles: the force pass's, vectorised, from its records.
  RecordVector own_records;
  const RecordVector* records = buffers ? &buffers->records : &own_records;
  if (records->size() != 8 * p.size()) {
    fill_force_records(p, p.vx, p.vy, p.vz, visc, visc_v, threads, own_records);
    records = &own_records;
  }
  const PlainPairs plain(*records, nl, box, kernel, visc, visc_v, s.regulariser2, s.simd);
  const std::uint8_t* interior = nl.interior();
  const std::int32_t* bead = p.bead.data();
  std::int64_t limited = 0;
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel num_threads(threads_for_pass(threads)) reduction(+ : limited)
    {
      // A fluid row's list entries split: fluid particles (padded with the row's own entry
      // to whole vectors) and bead particles (the no-slip pairs, below).
      std::vector<std::int32_t> fluid_nb, bead_nb;
#pragma omp for schedule(static)
      for (std::int64_t r = 0; r < nrows; ++r) {
        const std::int32_t i = rows[r];
        const int bi = p.bead[i];
        if ((bi < 0) != (pass == 0)) continue;  // fluid rows first, then bead rows
        const Vec3 xi(p.x[i], p.y[i], p.z[i]);
        const Vec3 vi0(p.vx[i], p.vy[i], p.vz[i]);
        const double Ii = 1.0 / (p.d[i] * p.d[i]);
        Vec3 f = Vec3::Zero(), f_ext = Vec3::Zero();
        Mat3 A_base = Mat3::Zero(), A_ext = Mat3::Zero();
        const std::int32_t* entries = nb + nl.begin(i);
        std::int64_t count = nl.count(i);
        if (bi < 0) {
          // Without a branch (fluid and bead particles alternate unpredictably): each entry
          // is written to both, and only the right count moves on.
          fluid_nb.resize(static_cast<std::size_t>(count) + NeighbourList::kRowPad);
          bead_nb.resize(static_cast<std::size_t>(count));
          std::int64_t nf = 0, nbd = 0;
          for (std::int64_t k = 0; k < count; ++k) {
            const std::int32_t e = entries[k];
            const bool is_bead = bead[NeighbourList::index_of(e)] >= 0;
            fluid_nb[nf] = e;
            bead_nb[nbd] = e;
            nf += !is_bead;
            nbd += is_bead;
          }
          while (nf % NeighbourList::kRowPad != 0) fluid_nb[nf++] = NeighbourList::entry_of(i);
          const PlainPairSums sum = plain.row(i, !interior[i], fluid_nb.data(), nf, limit);
          f = Vec3(sum.f[0], sum.f[1], sum.f[2]);
          if (limit) {
            A_base << sum.rrT[0] + sum.velocity, sum.rrT[3], sum.rrT[4],  //
                sum.rrT[3], sum.rrT[1] + sum.velocity, sum.rrT[5],        //
                sum.rrT[4], sum.rrT[5], sum.rrT[2] + sum.velocity;
          }
          entries = bead_nb.data();
          count = nbd;
        }
        for (std::int64_t k = 0; k < count; ++k) {
          const std::int32_t j = NeighbourList::index_of(entries[k]);
          const int bj = p.bead[j];
          if (bi >= 0 && bj >= 0 && (bi == bj || !bead_bead)) continue;
          const double dx = PeriodicBox::image(p.x[i] - p.x[j], box.L[0], box.inv[0]);
          const double dy = PeriodicBox::image(p.y[i] - p.y[j], box.L[1], box.inv[1]);
          const double dz = PeriodicBox::image(p.z[i] - p.z[j], box.L[2], box.inv[2]);
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= rc2) continue;
          const Vec3 xj(p.x[j], p.y[j], p.z[j]);
          Vec3 vi = vi0, vj(p.vx[j], p.vy[j], p.vz[j]), ext = Vec3::Zero();
          double Pi = p.p[i], Pj = p.p[j], ratio = 0;
          if (bi < 0 && bj >= 0) {  // fluid i, bead particle j
            const Artificial art = artificial_velocity(xi, vi0, xj, kin[bj], box, s, 1.0);
            vj = art.v;
            ext = art.extrapolated;
            ratio = art.ratio;
            Pj = Pi;
          } else if (bi >= 0 && bj < 0) {  // bead particle i, fluid j
            vi = artificial_velocity(xj, vj, xi, kin[bi], box, s, gamma[j]).v;
            Pi = Pj;
          }
          const double Ij = 1.0 / (p.d[j] * p.d[j]);
          const double inv_r = inv_sqrt(r2);
          const double q = r2 * inv_r * inv_h;
          const double a = std::max(3 - q, 0.0), b = std::max(2 - q, 0.0), c = std::max(1 - q, 0.0);
          const double a2 = a * a, b2 = b * b, c2 = c * c;
          const double dw = dw_scale * (-5 * (a2 * a2) + 30 * (b2 * b2) - 75 * (c2 * c2));
          const double dvx = vi.x() - vj.x(), dvy = vi.y() - vj.y(), dvz = vi.z() - vj.z();
          const double ev_over_r = (dx * dvx + dy * dvy + dz * dvz) * (inv_r * inv_r);
          const double coef = (-(Pi * Ii + Pj * Ij) + visc * (Ii + Ij) * ev_over_r) * (dw * inv_r);
          f += coef * Vec3(dx, dy, dz);
          // The term along v_ij of the Espanol-Revenga and Morris operators (0 for Eq. 28).
          const double kv =
              visc_v != 0 ? -visc_v * (Ii + Ij) * dw * inv_r * (r2 / (r2 + s.regulariser2)) : 0.0;
          if (visc_v != 0) f -= kv * Vec3(dvx, dvy, dvz);
          if (limit && bi < 0) {
            // The viscous pair term as a drag on v_i: kappa r r^T (1 + ratio) (kappa carries
            // the 1/|r|^2 of e e^T).
            const Vec3 rv(dx, dy, dz);
            const double kappa = -visc * (Ii + Ij) * dw * inv_r * (inv_r * inv_r);
            const Mat3 ee = rv * rv.transpose();
            A_base += kappa * ee + kv * Mat3::Identity();
            if (bj >= 0) {
              A_ext += (kappa * ratio) * ee + (kv * ratio) * Mat3::Identity();
              f_ext -= (kappa * rv.dot(ext)) * rv + kv * ext;
            }
          }
        }
        if (limit && bi < 0 && A_ext.trace() > 0) {
          const double g = stiffness_factor(A_base, A_ext, rate_max);
          if (g < 1) {
            gamma[i] = g;
            f -= (1 - g) * f_ext;
            ++limited;
          }
        }
        p.ax[i] = f.x() * inv_m;
        p.ay[i] = f.y() * inv_m;
        p.az[i] = f.z() * inv_m;
      }
    }
  }
  for (const std::int32_t i : rows) gamma[i] = 1.0;
  return limited;
}

void bead_hydrodynamic_loads(const Particles& p, double mass, std::vector<RigidBead>& beads) {
  for (auto& B : beads) {
    const Mat3 R = B.q.toRotationMatrix();
    Vec3 F = Vec3::Zero(), T = Vec3::Zero();
    for (std::int32_t i : B.members) {
      const Vec3 f = mass * Vec3(p.ax[i], p.ay[i], p.az[i]);
      F += f;
      T += (R * Vec3(p.bx[i], p.by[i], p.bz[i])).cross(f);
    }
    B.hydro_force = F;
    B.hydro_torque = T;
  }
}

}  // namespace magchain::sph
