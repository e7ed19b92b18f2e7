// The `sph` fluid model (paper Sec. III A, docs/physics.md): weakly compressible SPH in a
// periodic box, Eq. 28 exactly, quintic kernel with cut-off 3 dx, number density with the
// self term, P = p0 ((rho/rho0)^gamma - 1) + pb. Fluid particles start on a cubic lattice
// at (i + 1/2) dx. Beads are rigid sets of frozen particles (by default a pattern of
// lattice sites offset from the bead's centre, engine/sph/rigid_beads.hpp) with the
// no-slip rule of engine/sph/no_slip_forces.hpp; bead centres are given relative to the
// box centre (the straight chain is centred in the box). Between beads act the dipole
// forces (Eq. 4), the repulsion (Eq. 32) and the lubrication correction (Eqs. 30-31), its
// normal part below lubrication.sph_cutoff (by default 0.625 dx: the authors use 0.5 a at
// every resolution, which at dx = a/3 counts the squeeze force the particles resolve
// twice; param_schema.hpp) and its tangential part below
// lubrication.sph_cutoff_tangential (0.125 a, the authors' h_n/4), each shifted to vanish
// there, with the gap clamped at lubrication.min_gap; integrated by the Bian-Ellero pair
// sweep (backward Euler, engine/pair_sweep.hpp) after each step.
//
// The step, velocity Verlet with a predicted velocity for the viscous term
// (Groot & Warren 1997, lambda = 1/2; second order for the conservative part):
//   1. v += dt/2 a;  x += dt v  (wrapped)
//   2. rebuild the neighbour list if a particle moved more than skin/2 since the last
//      build (and every reorder_every-th rebuild, reorder the particles along the cells)
//   3. density d_i, pressure P_i
//   4. a = Eq. 28 / m + body force, the viscous term with the half-step velocity
//   5. v += dt/2 a
// Beads take the same two half kicks with their force and torque (Eq. 29 + bead-bead
// forces at the sphere centres, evaluated at the field angle of the step's end), drift
// rigidly between them, and then get the lubrication correction's implicit step.
// The time step is min(dt_acoustic h/cs, dt_viscous rho0 h^2/eta0, dt_force sqrt(h/|g|))
// with h = fluid.h_over_dx * dx (the authors use h = dx, docs/physics.md).
#pragma once
#include <memory>

#include "engine/lubrication.hpp"
#include "engine/repulsion.hpp"
#include "engine/simulation.hpp"
#include "engine/sph/density_eos.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "engine/sph/neighbour_list.hpp"
#include "engine/sph/no_slip_forces.hpp"
#include "engine/sph/particles.hpp"
#include "engine/sph/pass_buffers.hpp"
#include "engine/sph/rigid_beads.hpp"

namespace magchain {

class SphModel final : public Simulation {
 public:
  SphModel(const Params& params, const RunSetup& setup, SimState initial);
  const char* model_name() const override { return "sph"; }
  double stable_dt() const override { return dt_limit_; }
  double auto_dt() const override { return dt_limit_; }
  int substep_allowance() const override { return 1; }
  std::optional<FluidSummary> fluid_summary() const override;
  std::string describe() const override;
  Snapshot snapshot() const override;

  const sph::Particles& particles() const { return particles_; }
  const sph::NeighbourList& neighbour_list() const { return *list_; }
  double particle_mass() const { return mass_; }
  std::int64_t list_builds() const { return builds_; }
  // The three limits of the time step, for the log.
  double dt_acoustic() const { return dt_acoustic_; }
  double dt_viscous() const { return dt_viscous_; }
  double dt_force() const { return dt_force_; }
  int threads() const { return threads_; }
  sph::SimdTarget simd() const { return simd_; }
  // Wall time spent in each phase of the steps so far (s), for benchmarks.
  struct Timings {
    double total = 0, list = 0, density = 0, forces = 0, no_slip = 0, beads = 0;
  };
  const Timings& timings() const { return timings_; }

  // Beads.
  const std::vector<sph::RigidBead>& beads() const { return beads_; }
  // Gives bead b the velocity v (of its centre of mass) and angular velocity omega from
  // now on, instead of integrating its motion (resistance measurements). With
  // hold_position the bead does not move either (a frozen geometry).
  void prescribe_bead(int b, const Vec3& v, const Vec3& omega, bool hold_position);
  // Momentum of the fluid particles plus the beads (M V).
  Vec3 total_momentum() const;
  std::size_t no_slip_row_count() const { return rows_.size(); }
  // The lubrication correction's resistances for the pair (a, b) at its current gap.
  LubricationLaw::Resistance lubrication_resistance(int a, int b) const;
  const LubricationLaw& lubrication_law() const { return lub_; }
  Vec3 bead_separation(int a, int b) const;  // minimum image of X_a - X_b
  // Fluid particles the no-slip stability limiter scaled in the latest force evaluation.
  std::int64_t last_no_slip_limited() const { return last_no_slip_limited_; }

  // Exact checkpoint (engine/models/sph_checkpoint.cpp): the particle arrays in their
  // current order, the displacements since the last list build, the positions of that
  // build (the list is rebuilt from them on restore: same entries, same order), the
  // build counter (the next rebuild and reorder happen at the same step), the beads'
  // rigid-body state.
  void write_state(CheckpointWriter& out) const override;
  void read_state(CheckpointReader& in) override;

 protected:
  int advance(double dt) override;
  Vec3 bead_pair_separation(std::size_t i, std::size_t j) const override {
    return bead_separation(static_cast<int>(i), static_cast<int>(j));
  }

 private:
  // The beads' separations for for_each_bead_pair: the minimum image of the box.
  struct ImageSeparation {
    const SphModel& model;
    Vec3 operator()(std::size_t i, std::size_t j) const {
      return model.bead_separation(static_cast<int>(i), static_cast<int>(j));
    }
  };

  void rebuild_list();
  void compute_forces();  // density, pressure, accelerations (+ body force) at the current v
  // Throws naming the first fluid particle with a non-finite velocity or density (when
  // scan_particles: a step's own pass found one) or the first non-finite bead.
  void check_finite(bool scan_particles) const;
  void bead_forces(double psi);  // bead-bead terms + Eq. 29 into each bead's force/torque
  void kick_beads(double half);
  void lubricate_beads(double dt);
  void mirror_bead_state();

  sph::PeriodicBox box_;
  sph::QuinticKernel kernel_;
  sph::EquationOfState eos_;
  sph::Particles particles_;
  std::unique_ptr<sph::NeighbourList> list_;
  std::vector<double> dispx_, dispy_, dispz_;  // displacement since the last build
  double mass_;
  double dt_limit_, dt_acoustic_, dt_viscous_, dt_force_;
  double body_k_ = 0;
  std::vector<sph::RigidBead> beads_;
  std::vector<std::uint8_t> row_mask_;  // 1: a no-slip row
  std::vector<std::int32_t> rows_;
  sph::PassBuffers buffers_;  // the passes' arrays, kept from step to step
  sph::NoSlipSettings no_slip_settings_;
  int threads_;
  sph::SimdTarget simd_;
  sph::ViscousOperator viscous_;
  RepulsionLaw rep_;
  LubricationLaw lub_;
  std::int64_t builds_ = 0;
  std::int64_t last_no_slip_limited_ = 0;
  Timings timings_;
};

}  // namespace magchain
