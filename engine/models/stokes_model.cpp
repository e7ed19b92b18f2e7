#include "engine/models/stokes_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/bead_pairs.hpp"
#include "engine/checkpoint_codec.hpp"
#include "engine/magnetic_dipole.hpp"

namespace magchain {

StokesModel::StokesModel(const Params& p, const RunSetup& setup, SimState initial)
    : Simulation(p, setup, std::move(initial)),
      inertial_(p.fluid.dynamics == "inertial"),
      zeta_(6 * M_PI * p.fluid.viscosity * p.beads.radius),                   // Eq. 14
      zeta_rot_(8 * M_PI * p.fluid.viscosity * std::pow(p.beads.radius, 3)),  // Eq. 15
      rep_{p.repulsion.F, p.repulsion.range, p.repulsion.cutoff_ranges, p.repulsion.shifted},
      lub_{p.fluid.viscosity, p.lubrication.cutoff, p.lubrication.min_gap, p.lubrication.shifted} {}

Vec3s StokesModel::conservative_forces(const Vec3s& x, double psi) const {
  Vec3s f(x.size(), Vec3::Zero());
  const double a = state_.beads.radius;
  if (params_.magnetic.enabled)
    add_dipole_forces(x, field_direction(psi), params_.magnetic.F0, a, f);
  if (params_.repulsion.enabled) add_repulsion_forces(x, a, rep_, f, &pair_clamps_);
  return f;
}

Vec3s StokesModel::forces(const Vec3s& x, const Vec3s& v, double psi, ForceTerms t) const {
  Vec3s f(x.size(), Vec3::Zero());
  const double a = state_.beads.radius;
  if (t.magnetic && params_.magnetic.enabled)
    add_dipole_forces(x, field_direction(psi), params_.magnetic.F0, a, f);
  if (t.repulsion && params_.repulsion.enabled) add_repulsion_forces(x, a, rep_, f, &pair_clamps_);
  if (t.lubrication && params_.lubrication.enabled)
    add_lubrication_forces(x, v, a, lub_, f, &pair_clamps_);
  if (t.drag)
    for (std::size_t i = 0; i < x.size(); ++i) f[i] -= zeta_ * v[i];
  return f;
}

std::vector<LubricatedPair> StokesModel::lubricated_pairs(const Vec3s& x) const {
  std::vector<LubricatedPair> pairs;
  if (!params_.lubrication.enabled) return pairs;
  const double a = state_.beads.radius;
  for_each_bead_pair(
      x.size(), FreeSeparation{x}, [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
        if (!LubricationEvaluator::in_range(lub_, a, R)) return;
        const auto res = LubricationEvaluator::resistance(lub_, a, R, &pair_clamps_);
        pairs.push_back(
            {static_cast<int>(i), static_cast<int>(j), r / R, res.normal, res.tangential});
      });
  return pairs;
}

Vec3s StokesModel::overdamped_velocities(const Vec3s& x, double psi) const {
  const Vec3s f = conservative_forces(x, psi);
  const auto pairs = lubricated_pairs(x);
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  Vec3s v(x.size());
  if (pairs.empty()) {
    for (std::size_t i = 0; i < x.size(); ++i) v[i] = f[i] / zeta_;
    return v;
  }
  // Resistance matrix: zeta on the diagonal; each lubricated pair adds the block
  // P = A ee + B (1 - ee) to (a,a), (b,b) and -P to (a,b), (b,a).
  Eigen::MatrixXd& R = resistance_;
  R.setZero(3 * n, 3 * n);
  R.diagonal().setConstant(zeta_);
  for (const auto& p : pairs) {
    const Mat3 ee = p.e * p.e.transpose();
    const Mat3 P = p.normal * ee + p.tangential * (Mat3::Identity() - ee);
    R.block<3, 3>(3 * p.a, 3 * p.a) += P;
    R.block<3, 3>(3 * p.b, 3 * p.b) += P;
    R.block<3, 3>(3 * p.a, 3 * p.b) -= P;
    R.block<3, 3>(3 * p.b, 3 * p.a) -= P;
  }
  rhs_.resize(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) rhs_.segment<3>(3 * i) = f[i];
  llt_.compute(R);
  sol_ = llt_.solve(rhs_);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = sol_.segment<3>(3 * i);
  return v;
}

// Largest relaxation rate (overdamped) or angular frequency (inertial) of the
// pair springs, summed per bead (a Gershgorin-type bound over its neighbours).
// The spring constant of a pair is |dF_rep/ds| + 4 |F_dip|/R.
double StokesModel::max_rate(const Vec3s& x) const {
  const double a = state_.beads.radius;
  const double m = state_.beads.mass;
  std::vector<double> rate(x.size(), 0.0);
  const double reach = 2 * a + std::max(rep_.cutoff(), params_.lubrication.cutoff) + 2 * a;
  const Vec3 mhat = field_dir();
  for_each_bead_pair(x.size(), FreeSeparation{x},
                     [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
                       if (R >= reach) return;
                       const double s = std::max(R - 2 * a, RepulsionEvaluator::clamp_gap(rep_));
                       double k = 0;
                       if (params_.repulsion.enabled) k += std::abs(rep_.stiffness(s));
                       if (params_.magnetic.enabled)
                         k += 4 * dipole_pair_force(r, mhat, params_.magnetic.F0, a).norm() / R;
                       double rij;
                       if (inertial_) {
                         rij = 2 * k / m;  // omega^2 of the pair (reduced mass m/2)
                       } else {
                         double A = 0;
                         if (params_.lubrication.enabled)
                           A = lub_.resistance(R - 2 * a, a, a).normal;
                         rij = 2 * k / (zeta_ + 2 * A);
                       }
                       rate[i] += rij;
                       rate[j] += rij;
                     });
  double worst = 0;
  for (double r : rate) worst = std::max(worst, r);
  return inertial_ ? std::sqrt(worst) : worst;
}

double StokesModel::stable_dt() const {
  const double r = max_rate(state_.beads.x);
  return r > 0 ? 1.0 / r : std::numeric_limits<double>::infinity();
}

int StokesModel::advance(double dt) {
  return advance_beads(dt, stable_dt(), false, [this](double t0, double h) {
    if (inertial_)
      substep_inertial(t0, h);
    else
      substep_overdamped(t0, h);
  });
}

void StokesModel::substep_overdamped(double t0, double h) {
  BeadState& b = state_.beads;
  // Explicit midpoint rule on dx/dt = V(x, t).
  const Vec3s v1 = overdamped_velocities(b.x, psi(t0));
  Vec3s xm(b.x.size());
  for (std::size_t i = 0; i < b.x.size(); ++i) xm[i] = b.x[i] + 0.5 * h * v1[i];
  b.v = overdamped_velocities(xm, psi(t0 + 0.5 * h));
  for (std::size_t i = 0; i < b.x.size(); ++i) b.x[i] += h * b.v[i];
  // No torques act: Omega = T / (8 pi eta a^3) = 0 (Eq. 15).
  for (auto& w : b.w) w.setZero();
}

void StokesModel::substep_inertial(double t0, double h) {
  BeadState& b = state_.beads;
  const std::size_t n = b.x.size();
  const Vec3s f = conservative_forces(b.x, psi(t0));
  for (std::size_t i = 0; i < n; ++i) b.v[i] += (h / b.mass) * f[i];
  const std::vector<double> mass(n, b.mass);
  const auto pairs = lubricated_pairs(b.x);
  if (params_.lubrication.solver == "direct") {
    implicit_dissipation_direct(pairs, mass, zeta_, h, b.v);
  } else {
    const SweepStats st = lubrication_pair_sweep(
        pairs, mass, zeta_, h, params_.lubrication.max_sweeps, params_.lubrication.tolerance, b.v);
    stats_.sweeps += st.sweeps;
    if (!st.converged) ++stats_.unconverged;
  }
  for (std::size_t i = 0; i < n; ++i) b.x[i] += h * b.v[i];
  // Rotation: rotational drag only (Eq. 15), exact decay; orientation follows Omega.
  const double rot_decay = std::exp(-zeta_rot_ * h / b.inertia);
  for (std::size_t i = 0; i < n; ++i) {
    b.w[i] *= rot_decay;
    b.q[i] = rotate(b.q[i], b.w[i], h);
  }
}

void StokesModel::write_state(CheckpointWriter& out) const { write_common(out); }

void StokesModel::read_state(CheckpointReader& in) { read_common_only(in); }

}  // namespace magchain
