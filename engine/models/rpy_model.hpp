// The `rpy` bead-level model (docs/physics.md, *The rpy model*): overdamped beads with
// hydrodynamic interactions. The beads' velocities and angular velocities follow from
// the force balance
//   R(x) (U, W) = (F, 0),   R = M_RPY(x)^-1 + sum over close pairs of the near field,
// with M_RPY the 6N x 6N Rotne-Prager-Yamakawa grand mobility in unbounded fluid
// (engine/hydro/rpy_mobility.hpp) or, with fluid.rpy_box = "periodic", Ewald-summed in
// the box (engine/hydro/periodic_rpy.hpp; every bead pair then at its nearest image), the near field the exact squeeze minus its RPY part
// and Eq. 31's tangential term on the surfaces' sliding (engine/hydro/near_field.hpp),
// and F the stokes model's forces: the induced dipoles (Eq. 4), repulsion (Eq. 32). No
// torque acts (m is parallel to B); the beads spin in each other's flow (W from the
// rotation-translation coupling). A lone bead has the stokes model's drag (Eqs. 14-15).
//
// Integration as the stokes model's overdamped variant: the explicit midpoint rule on
// dx/dt = U(x, t), orientations turned by W over each substep, steps split by the pairs'
// stiffness. Each velocity evaluation builds the 6N x 6N mobility and solves a dense
// system of 3 unknowns per near-field pair (velocities() says how): O(N^2) + O((3P)^3)
// for P close pairs, meant for N up to about 50.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <optional>
#include <vector>

#include "engine/hydro/near_field.hpp"
#include "engine/hydro/periodic_rpy.hpp"
#include "engine/pair_sweep.hpp"
#include "engine/repulsion.hpp"
#include "engine/simulation.hpp"

namespace magchain {

// Which terms enter an rpy force or velocity evaluation (superposition tests).
struct RpyTerms {
  bool magnetic = true;
  bool repulsion = true;
  bool near_field = true;  // the pairwise near-field resistance
  bool far_field = true;   // the RPY far-field resistance M^-1
};

class RpyModel final : public Simulation {
 public:
  RpyModel(const Params& params, const RunSetup& setup, SimState initial);
  const char* model_name() const override { return "rpy"; }
  double stable_dt() const override;
  // The automatic step is the stability limit itself: 1/rate, rate a bound from above of
  // the stiffest pair mode's relaxation rate lambda (max_rate), so h lambda <= 1, where
  // the explicit midpoint rule is stable and does not oscillate up to h lambda = 2 (its
  // factor 1 - z + z^2/2 stays in (0, 1) for 0 < z < 2). Steps are split beyond it as
  // in the stokes model. (The stokes model's automatic step is half its limit.)
  double auto_dt() const override { return stable_dt(); }
  std::string describe() const override;

  // The grand mobility, the near-field pairs and the resistance at positions x.
  Eigen::MatrixXd mobility(const Vec3s& x) const;
  std::vector<hydro::NearFieldPair> near_field_pairs(const Vec3s& x) const;
  Eigen::MatrixXd resistance(const Vec3s& x, RpyTerms terms = {}) const;

  // Forces and torques (F_1, T_1, F_2, T_2, ...) on the beads at positions x, velocities
  // and angular velocities uw (same order) and field angle psi: the selected conservative
  // terms and the hydrodynamic ones, -R uw (explicit evaluation; they sum to zero at the
  // velocities of the force balance).
  Eigen::VectorXd forces(const Vec3s& x, const Eigen::VectorXd& uw, double psi,
                         RpyTerms terms) const;
  // (U, W) of the force balance with the selected conservative terms (the hydrodynamic
  // ones are always both in).
  Eigen::VectorXd velocities(const Vec3s& x, double psi, RpyTerms terms = {}) const;

  // Nothing beyond the common state is carried between steps.
  void write_state(CheckpointWriter& out) const override;
  void read_state(CheckpointReader& in) override;

 protected:
  int advance(double dt) override;
  Vec3 bead_pair_separation(std::size_t i, std::size_t j) const override;

 private:
  Eigen::VectorXd conservative(const Vec3s& x, double psi, RpyTerms terms) const;
  // The grand mobility at x into M_.
  void build_mobility(const Vec3s& x) const;
  // r_ij at positions x: the nearest image in the periodic box.
  struct Separation {
    const Vec3s& x;
    const hydro::PeriodicRpy* box;
    Vec3 operator()(std::size_t i, std::size_t j) const {
      return box ? box->nearest_image(x[i] - x[j]) : Vec3(x[i] - x[j]);
    }
  };
  Separation separation(const Vec3s& x) const { return {x, box_ ? &*box_ : nullptr}; }
  void add_near_field(const Vec3s& x, Eigen::MatrixXd& R) const;
  double max_rate(const Vec3s& x) const;
  void substep(double t0, double h);

  double a_, eta_, zeta_;
  RepulsionLaw rep_;
  hydro::NearFieldLaw near_;
  std::optional<hydro::PeriodicRpy> box_;  // fluid.rpy_box = "periodic"
  // Workspace of the solve, reused between calls.
  mutable Eigen::MatrixXd M_, MJt_, G_;
  mutable Eigen::LLT<Eigen::MatrixXd> llt_;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace magchain
