#include "engine/models/rpy_model.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "engine/bead_pairs.hpp"
#include "engine/checkpoint_codec.hpp"
#include "engine/hydro/rpy_mobility.hpp"
#include "engine/magnetic_dipole.hpp"

namespace magchain {

namespace {

// Eigen parallelises its matrix products with OpenMP. For the rpy model's small dense
// systems that costs far more than it gains (bench_bead_models, N = 20: 3.9 ms of CPU a step with
// two threads on a loaded machine, 0.43 ms with one), and sweeps already run trials side
// by side. While a step or a resistance runs, this thread's OpenMP team size is 1; it is
// restored after (the setting is per thread: other threads are not touched).
class SerialEigen {
 public:
  SerialEigen() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialEigen() { omp_set_num_threads(saved_); }
  SerialEigen(const SerialEigen&) = delete;
  SerialEigen& operator=(const SerialEigen&) = delete;

 private:
  int saved_;
};

}  // namespace

RpyModel::RpyModel(const Params& p, const RunSetup& setup, SimState initial)
    : Simulation(p, setup, std::move(initial)),
      a_(p.beads.radius),
      eta_(p.fluid.viscosity),
      zeta_(6 * M_PI * p.fluid.viscosity * p.beads.radius),  // Eq. 14
      rep_{p.repulsion.F, p.repulsion.range, p.repulsion.cutoff_ranges, p.repulsion.shifted},
      near_{{p.fluid.viscosity, p.lubrication.cutoff, p.lubrication.min_gap, p.lubrication.shifted},
            p.lubrication.near_field == "exact",
            p.beads.radius} {
  if (p.fluid.rpy_box == "periodic")
    box_.emplace(p.beads.radius, p.fluid.viscosity, Vec3(p.box.lx, p.box.ly, p.box.lz));
}

void RpyModel::build_mobility(const Vec3s& x) const {
  if (box_)
    box_->grand_mobility(x, M_);
  else
    hydro::rpy_grand_mobility(x, a_, eta_, M_);
}

Vec3 RpyModel::bead_pair_separation(std::size_t i, std::size_t j) const {
  return separation(state_.beads.x)(i, j);
}

std::string RpyModel::describe() const {
  std::ostringstream os;
  os << "RPY far field";
  if (box_)
    os << " in the periodic box " << params_.box.lx << " x " << params_.box.ly << " x "
       << params_.box.lz << " (Ewald)";
  if (params_.lubrication.enabled)
    os << "; near field below a gap of " << params_.lubrication.cutoff << " a: "
       << (near_.exact ? "the exact squeeze minus its RPY part, Eq. 31's g on the sliding"
                       : "Eqs. 30-31 (f, g) on the relative translation");
  return os.str();
}

Eigen::MatrixXd RpyModel::mobility(const Vec3s& x) const {
  build_mobility(x);
  return M_;
}

std::vector<hydro::NearFieldPair> RpyModel::near_field_pairs(const Vec3s& x) const {
  std::vector<hydro::NearFieldPair> pairs;
  if (!params_.lubrication.enabled) return pairs;
  for_each_bead_pair(x.size(), separation(x),
                     [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
                       const double s = R - 2 * a_;
                       if (!(s < near_.lub.reach())) return;
                       if (s < near_.lub.min_gap) pair_clamps_.lubrication_min_gap = true;
                       const auto res = near_.resistance(s);
                       if (res.normal == 0 && res.tangential == 0) return;
                       pairs.push_back({static_cast<int>(i), static_cast<int>(j), r / R, res.normal,
                                        res.tangential, near_.lever(R)});
                     });
  return pairs;
}

// Each pair adds J^T P J to the blocks of its beads' (U, W): J = [I, S, -I, S] over
// (U_a, W_a, U_b, W_b), S = l [e]x.
void RpyModel::add_near_field(const Vec3s& x, Eigen::MatrixXd& R) const {
  for (const auto& p : near_field_pairs(x)) {
    const Mat3 P = p.P(), S = p.spin_block();
    const Eigen::Index ia = 6 * p.a, ib = 6 * p.b;
    const Mat3 blocks[4] = {Mat3::Identity(), S, -Mat3::Identity(), S};
    const Eigen::Index at[4] = {ia, ia + 3, ib, ib + 3};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        R.block<3, 3>(at[r], at[c]) += blocks[r].transpose() * P * blocks[c];
  }
}

Eigen::MatrixXd RpyModel::resistance(const Vec3s& x, RpyTerms t) const {
  const SerialEigen serial;
  const auto n = static_cast<Eigen::Index>(6 * x.size());
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  if (t.far_field) {
    build_mobility(x);
    llt_.compute(M_);
    R = llt_.solve(Eigen::MatrixXd::Identity(n, n));
    R = 0.5 * (R + R.transpose()).eval();
  }
  if (t.near_field) add_near_field(x, R);
  return R;
}

Eigen::VectorXd RpyModel::conservative(const Vec3s& x, double psi, RpyTerms t) const {
  Vec3s f(x.size(), Vec3::Zero());
  const bool mag = t.magnetic && params_.magnetic.enabled;
  const bool rep = t.repulsion && params_.repulsion.enabled;
  if (box_) {  // each pair at its nearest image, as in an SPH box
    const DipoleEvaluator dipole{field_direction(psi), params_.magnetic.F0, a_};
    const RepulsionEvaluator repulsion{rep_, a_, &pair_clamps_};
    if (mag) add_summed_pair_forces(x.size(), separation(x), f, dipole);
    if (rep) add_summed_pair_forces(x.size(), separation(x), f, repulsion);
  } else {
    if (mag) add_dipole_forces(x, field_direction(psi), params_.magnetic.F0, a_, f);
    if (rep) add_repulsion_forces(x, a_, rep_, f, &pair_clamps_);
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(6 * x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    out.segment<3>(static_cast<Eigen::Index>(6 * i)) = f[i];
  return out;
}

Eigen::VectorXd RpyModel::forces(const Vec3s& x, const Eigen::VectorXd& uw, double psi,
                                 RpyTerms t) const {
  RpyTerms hydro_terms{false, false, t.near_field, t.far_field};
  return conservative(x, psi, t) - resistance(x, hydro_terms) * uw;
}

// With C = J^T P J the near field's resistance (add_near_field; J stacks the pairs' J_k,
// P their P_k), the velocities solve (M^-1 + J^T P J) q = F. By the Woodbury identity
//   q = u - (M J^T) z,   (I + P G) z = P J u,   u = M F,  G = J M J^T,
// a dense solve of 3 x (pairs) unknowns (LU with partial pivoting; the eigenvalues of
// P G are those of the positive semi-definite P^1/2 G P^1/2, so I + P G is well
// conditioned) instead of 6N: the same solution as the resistance form of resistance(),
// without inverting M.
Eigen::VectorXd RpyModel::velocities(const Vec3s& x, double psi, RpyTerms t) const {
  const Eigen::VectorXd f = conservative(x, psi, t);
  build_mobility(x);
  const Eigen::VectorXd u = M_ * f;
  const auto pairs = near_field_pairs(x);
  if (pairs.empty()) return u;
  const auto n = M_.rows();
  const auto m = static_cast<Eigen::Index>(3 * pairs.size());
  // MJt = M J^T, column block k: M_:Ua - M_:Ub + (M_:Wa + M_:Wb) S_k^T.
  MJt_.resize(n, m);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    const Eigen::Index ia = 6 * p.a, ib = 6 * p.b, col = 3 * static_cast<Eigen::Index>(k);
    MJt_.middleCols<3>(col) = M_.middleCols<3>(ia) - M_.middleCols<3>(ib);
    if (p.lever != 0)
      MJt_.middleCols<3>(col) +=
          (M_.middleCols<3>(ia + 3) + M_.middleCols<3>(ib + 3)) * p.spin_block().transpose();
  }
  // J applied to the rows of a matrix or vector: row block k = rows Ua - Ub + S_k (Wa + Wb).
  const auto apply_J = [&](const auto& X, auto& out) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& p = pairs[k];
      const Eigen::Index ia = 6 * p.a, ib = 6 * p.b, row = 3 * static_cast<Eigen::Index>(k);
      out.template middleRows<3>(row) = X.template middleRows<3>(ia) - X.template middleRows<3>(ib);
      if (p.lever != 0)
        out.template middleRows<3>(row) +=
            p.spin_block() * (X.template middleRows<3>(ia + 3) + X.template middleRows<3>(ib + 3));
    }
  };
  G_.resize(m, m);
  apply_J(MJt_, G_);
  Eigen::VectorXd v(m);
  apply_J(u, v);
  // I + P G and P v, P block diagonal.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(k);
    const Mat3 P = pairs[k].P();
    G_.middleRows<3>(row) = (P * G_.middleRows<3>(row)).eval();
    v.segment<3>(row) = (P * v.segment<3>(row)).eval();
  }
  G_.diagonal().array() += 1;
  lu_.compute(G_);
  return u - MJt_ * lu_.solve(v);
}

// Largest relaxation rate of the pair springs, summed per bead (as the stokes model's):
// the repulsion spring |dF_rep/ds| relaxes through the pair's squeeze resistance
// (zeta/2) (lambda_rpy + 2A/zeta), the dipole spring 4|F_dip|/R through at most twice a
// lone bead's mobility per bead (a safe bound for the RPY pair's relative mobility).
double RpyModel::max_rate(const Vec3s& x) const {
  std::vector<double> rate(x.size(), 0.0);
  const double reach = 2 * a_ + std::max(rep_.cutoff(), params_.lubrication.cutoff) + 2 * a_;
  const Vec3 mhat = field_dir();
  for_each_bead_pair(
      x.size(), separation(x), [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
        if (R >= reach) return;
        const double s = std::max(R - 2 * a_, RepulsionEvaluator::clamp_gap(rep_));
        double rij = 0;
        if (params_.repulsion.enabled) {
          double A = 0;
          if (params_.lubrication.enabled) A = near_.resistance(s).normal;
          const double squeeze = 0.5 * zeta_ * hydro::squeeze_lambda_rpy(s / a_) + A;
          rij += std::abs(rep_.stiffness(s)) / squeeze;
        }
        if (params_.magnetic.enabled)
          rij += 4 * (4 * dipole_pair_force(r, mhat, params_.magnetic.F0, a_).norm() / R) / zeta_;
        rate[i] += rij;
        rate[j] += rij;
      });
  double worst = 0;
  for (double r : rate) worst = std::max(worst, r);
  return worst;
}

double RpyModel::stable_dt() const {
  const double r = max_rate(state_.beads.x);
  return r > 0 ? 1.0 / r : std::numeric_limits<double>::infinity();
}

int RpyModel::advance(double dt) {
  const SerialEigen serial;
  return advance_beads(dt, stable_dt(), true, [this](double t0, double h) { substep(t0, h); });
}

void RpyModel::substep(double t0, double h) {
  BeadState& b = state_.beads;
  const std::size_t n = b.x.size();
  // Explicit midpoint rule on dx/dt = U(x, t).
  const Eigen::VectorXd uw1 = velocities(b.x, psi(t0));
  Vec3s xm(n);
  for (std::size_t i = 0; i < n; ++i)
    xm[i] = b.x[i] + 0.5 * h * Vec3(uw1.segment<3>(static_cast<Eigen::Index>(6 * i)));
  const Eigen::VectorXd uw = velocities(xm, psi(t0 + 0.5 * h));
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(6 * i);
    b.v[i] = uw.segment<3>(k);
    b.w[i] = uw.segment<3>(k + 3);
    b.x[i] += h * b.v[i];
    b.q[i] = rotate(b.q[i], b.w[i], h);
  }
}

void RpyModel::write_state(CheckpointWriter& out) const { write_common(out); }

void RpyModel::read_state(CheckpointReader& in) { read_common_only(in); }

}  // namespace magchain
