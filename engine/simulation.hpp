// What every fluid model offers the outside world: the simulation interface and
// its state. The `stokes` bead-level model implements it now; the `sph` model
// (fluid particles + rigid beads) plugs in behind the same interface: it adds its
// particles to the snapshot, the bead part stays as it is.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/bead_pairs.hpp"
#include "engine/field.hpp"
#include "engine/params.hpp"
#include "engine/snapshot.hpp"

namespace magchain {

class CheckpointWriter;
class CheckpointReader;

// Everything fixed once a parameter set is resolved for a run.
struct RunSetup {
  double omega = 0;               // field angular frequency (absolute)
  double omega_c_eq27 = 0;        // Eq. 27 at N and the equilibrium gap (NaN if undefined)
  double equilibrium_gap = 0;     // pair gap where repulsion balances attraction (NaN if undefined)
  double dt = 0;                  // base time step
  double t_end = 0;               // run length
  std::int64_t steps = 0;         // base steps to t_end
  std::int64_t sample_every = 1;  // base steps between rows of the series
  bool dt_auto = true;
};

struct StepStats {
  std::int64_t substeps = 0;     // substeps taken in all
  int max_substeps = 1;          // most substeps of one base step
  std::int64_t sweeps = 0;       // lubrication pair sweeps (inertial dynamics)
  std::int64_t unconverged = 0;  // dissipative steps whose sweeps hit max_sweeps

  // Warnings as state: base steps in which a clamp acted that would otherwise be silent.
  // They count the steps this process took (counted_steps): they are not in checkpoints
  // or streams, so a resumed run counts from its checkpoint's step. No physics reads them.
  std::int64_t overlap_steps = 0;    // steps that ended with two beads overlapping
                                     // (centre distance below 2a)
  std::int64_t clamp_steps = 0;      // repulsion taken at its clamped gap (1e-6 ranges) for a
                                     // pair at or inside contact
  std::int64_t min_gap_steps = 0;    // a lubricated pair's gap below lubrication.min_gap
  std::int64_t limiter_steps = 0;    // sph: the no-slip stability limiter scaled a fluid
                                     // particle's extrapolation (fluid.no_slip_stiffness_max)
  std::int64_t limited_rows = 0;     // sph: fluid particles it scaled, summed over evaluations
  std::int64_t split_steps = 0;      // steps split into substeps by the pairs' stiffness
  std::int64_t forced_substeps = 0;  // substeps those splits added (beyond one per step)
  std::int64_t counted_steps = 0;    // the base steps the warnings above count over
};

// Scalar state of the fluid of particle models, for the series of a run.
struct FluidSummary {
  std::int64_t particles = 0;
  double kinetic_energy = 0;  // sum m v^2 / 2
  double max_speed = 0;
  double density_error_max = 0;  // max |rho/rho0 - 1|
  double density_error_rms = 0;
  Vec3 momentum = Vec3::Zero();  // sum m v
  std::string simd;              // SIMD target of the pair passes (fluid.simd resolved)
};

// A blow-up (non-finite state, stability limit beyond max_substeps, a fluid at half the
// speed of sound). The stokes model leaves its state at the last good step; the run
// stops either way.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  Simulation(Params params, RunSetup setup, SimState initial);
  virtual ~Simulation() = default;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  virtual const char* model_name() const = 0;
  // Largest step the current state allows (the integrator splits steps beyond it).
  virtual double stable_dt() const = 0;
  // The automatic base step (time.dt = 0), before rounding to the run length.
  virtual double auto_dt() const { return 0.5 * stable_dt(); }
  // How many substeps a step may be split into (1: no splitting; dt must be stable).
  virtual int substep_allowance() const { return params_.time.max_substeps; }
  // A line for the log about model specifics (particles, time-step limits); may be empty.
  virtual std::string describe() const { return ""; }
  // Fluid state of particle models; nullopt for bead-level models.
  virtual std::optional<FluidSummary> fluid_summary() const { return std::nullopt; }

  // One base step of setup().dt; throws SimulationError on a blow-up.
  void step();

  const Params& params() const { return params_; }
  const RunSetup& setup() const { return setup_; }
  const SimState& state() const { return state_; }
  const StepStats& stats() const { return stats_; }
  double omega() const { return omega_; }
  // Changes the field frequency from the next step on; the field angle stays continuous.
  void set_omega(double omega) { omega_ = omega; }
  Vec3 field_dir() const { return field_direction(state_.field_phase); }
  virtual Snapshot snapshot() const;
  // Only for make_simulation, which fixes the automatic time step once the model exists.
  RunSetup& setup_for_init() { return setup_; }

  // Exact checkpoint (engine/checkpoint.hpp is the entry point): write_state writes
  // everything that influences later steps (the common state, then the model's own);
  // read_state reads all of it into a simulation made from the same parameters, checks
  // it fits (counts, time step) before changing anything, and throws CheckpointError
  // naming the byte offset otherwise.
  virtual void write_state(CheckpointWriter& out) const = 0;
  virtual void read_state(CheckpointReader& in) = 0;

 protected:
  // The part of the checkpoint every model shares: SimState, StepStats and omega.
  struct CommonState {
    SimState state;
    StepStats stats;
    double omega = 0;
  };
  void write_common(CheckpointWriter& out) const;
  CommonState read_common(CheckpointReader& in) const;  // changes nothing
  void apply_common(CommonState common);
  // Substeps of a step dt that keep each under the stability limit; throws SimulationError
  // when that needs more than time.max_substeps.
  int substeps_within(double dt, double limit) const;
  // A bead model's checkpoint: the common state and nothing else.
  void read_common_only(CheckpointReader& in);
  // Throws SimulationError naming the step and the bead when a bead's position or velocity
  // (and, with spin, its angular velocity) is not finite.
  void check_beads_finite(bool spin) const;
  bool beads_overlap() const;  // two bead centres closer than 2a
  // A bead model's advance(): dt in the substeps that keep each under `limit`, each
  // made by substep(t0, h) with t0 from the step's start; the beads are put back as they
  // were when the result is not finite (check_beads_finite(spin) throws). The number of
  // substeps.
  int advance_beads(double dt, double limit, bool spin,
                    const std::function<void(double t0, double h)>& substep);

  // What the current step's clamps did: the pair evaluators set pair_clamps_, the sph
  // no-slip pass adds to no_slip_limited_; step() turns them into StepStats counters.
  mutable PairClamps pair_clamps_;
  std::int64_t no_slip_limited_ = 0;
  // r_ij = x_i - x_j of bead centres i and j (the minimum image in a periodic model).
  virtual Vec3 bead_pair_separation(std::size_t i, std::size_t j) const {
    return state_.beads.x[i] - state_.beads.x[j];
  }

  // Advances the beads by dt from state_.t; the field angle at time t + tau is
  // psi(tau). Returns the number of substeps used; may add to stats_.
  virtual int advance(double dt) = 0;
  double psi(double tau) const { return state_.field_phase + omega_ * tau; }

  Params params_;
  RunSetup setup_;
  SimState state_;
  StepStats stats_;
  double omega_ = 0;
};

// The most base steps a run (or one `step`/`run-to` command) may take: more is taken for
// a mistake in the parameters (days for the fastest model), not run.
double max_run_steps();
// The largest field rotation per step, 2 pi/20 rad: a faster field is not followed.
double max_rotation_per_step();
// "" when omega*dt is within max_rotation_per_step(), else the reason (for the key's
// message): "too large to follow the field: omega*dt = ... rad per step, at most ...".
std::string check_rotation_per_step(double omega, double dt);

// Resolves the parameters (omega from omega_ratio, equilibrium gap, run length,
// time step), builds the initial state and the model. Throws ParamException naming
// the key when the set cannot be run.
std::unique_ptr<Simulation> make_simulation(const Params& params);

// Field frequency, gap and run length of a parameter set, without building a model.
RunSetup resolve_run(const Params& params);

}  // namespace magchain
