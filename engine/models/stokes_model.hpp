// The `stokes` bead-level model (docs/physics.md): each bead feels Stokes drag -6 pi eta a V
// (Eq. 14) and rotational drag -8 pi eta a^3 Omega (Eq. 15), plus the bead-bead terms
// of paper Sec. II: induced dipole forces between all pairs (Eq. 4), repulsion (Eq. 32)
// and lubrication (Eqs. 30-31, unshifted by default). No far-field hydrodynamic
// interaction.
//
// Variants (fluid.dynamics):
// - overdamped: the force balance  R(x) V = F_dip(x) + F_rep(x)  is solved for the bead
//   velocities at each stage, with R the resistance matrix of drag plus lubrication
//   (lubrication is treated implicitly: exact for the velocities, however stiff);
//   positions advance with the explicit midpoint rule (RK2).
// - inertial: m dV/dt = F_dip + F_rep + drag + lubrication, integrated semi-implicitly
//   (first order): an explicit kick with the dipole and repulsion forces, then the
//   backward-Euler step of drag and lubrication by the Bian-Ellero pair sweep
//   (engine/pair_sweep.hpp; or its direct reference solve), then the drift
//   x += h V with the new velocities.
// In both, a step is split into equal substeps when the stiffness of the current
// configuration (repulsion and dipole springs between close pairs) needs it.
// No term exerts a torque on a bead (m is parallel to B; the lubrication of Eq. 30
// acts on the translational relative velocity only, as in the authors' code), so
// angular velocities only decay under rotational drag.
#pragma once
#include <Eigen/Cholesky>
#include <vector>

#include "engine/lubrication.hpp"
#include "engine/pair_sweep.hpp"
#include "engine/repulsion.hpp"
#include "engine/simulation.hpp"

namespace magchain {

// Which terms enter a force evaluation (for superposition tests and diagnostics).
struct ForceTerms {
  bool magnetic = true;
  bool repulsion = true;
  bool lubrication = true;
  bool drag = true;
};

class StokesModel final : public Simulation {
 public:
  StokesModel(const Params& params, const RunSetup& setup, SimState initial);
  const char* model_name() const override { return "stokes"; }
  double stable_dt() const override;

  // Forces on the beads for positions x, velocities v and field angle psi, with the
  // selected terms (an explicit evaluation; integration treats drag and lubrication
  // implicitly).
  Vec3s forces(const Vec3s& x, const Vec3s& v, double psi, ForceTerms terms) const;

  // Overdamped velocities: solves R(x) V = F_conservative(x, psi).
  Vec3s overdamped_velocities(const Vec3s& x, double psi) const;

  double drag_coefficient() const { return zeta_; }

  // The stokes model carries nothing between steps beyond the common state (its
  // resistance matrix and Cholesky factor are rebuilt at every solve).
  void write_state(CheckpointWriter& out) const override;
  void read_state(CheckpointReader& in) override;

 protected:
  int advance(double dt) override;

 private:
  Vec3s conservative_forces(const Vec3s& x, double psi) const;
  std::vector<LubricatedPair> lubricated_pairs(const Vec3s& x) const;
  double max_rate(const Vec3s& x) const;
  void substep_overdamped(double t0, double h);
  void substep_inertial(double t0, double h);

  bool inertial_;
  double zeta_, zeta_rot_;
  // Workspace of the overdamped solve, reused between calls (no allocation per step).
  mutable Eigen::MatrixXd resistance_;
  mutable Eigen::LLT<Eigen::MatrixXd> llt_;
  mutable Eigen::VectorXd rhs_, sol_;
  RepulsionLaw rep_;
  LubricationLaw lub_;
};

}  // namespace magchain
