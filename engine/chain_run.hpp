// Runs a chain simulation to its end, tracking breakup at every step and handing
// a sample to the caller every setup().sample_every steps. Shared by `run` and
// `sweep` (and by tests), so they measure the same thing.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "engine/chain_diagnostics.hpp"
#include "engine/simulation.hpp"

namespace magchain {

struct ChainSample {
  double t;
  std::int64_t step;
  double field_angle;  // psi, continuous
  ChainGeometry geometry;
  int breakups, reattachments;
};

struct ChainRunOptions {
  bool stop_at_breakup = false;  // end the run at the first breakup (sweeps)
  // Steady state: over the last `steady_window` rotations, the chain lag must vary by
  // less than `steady_tolerance` rad. A run shorter than the window has no steady
  // state (a chain given no time to lag would otherwise read as steady at lag 0).
  double steady_window = 1.0;
  double steady_tolerance = 0.02;
};

struct ChainRunResult {
  bool completed = false;  // reached t_end (or stopped at breakup when asked)
  std::string error;       // the SimulationError, when it did not complete
  std::int64_t steps = 0;
  double t = 0;
  bool broke = false;
  double first_breakup_time = std::numeric_limits<double>::quiet_NaN();
  int first_breakup_bond = 0;
  std::array<int, 2> first_breakup_beads{-1, -1};
  int breakups = 0, reattachments = 0;
  std::vector<ChainEvent> events;
  double steady_phase_lag = std::numeric_limits<double>::quiet_NaN();
  double steady_central_angle = std::numeric_limits<double>::quiet_NaN();
  double threshold = 0;  // breakup gap used
  bool window_covered = false;  // the run lasted at least the steady window
};

// What a chain run carries from step to step besides the simulation: the breakup
// tracker (updated at every step) and the steady-state window (chain lags and central
// angles of the intact samples of the last rotation). Saved with exact checkpoints
// (engine/checkpoint.hpp), so a resumed run reports the same events and summary.
struct ChainProgress {
  bool started = false;  // the initial state was observed (a resumed run does not redo it)
  BreakupTracker tracker;
  std::vector<std::pair<double, double>> lags;  // (t, chain lag)
  std::vector<double> central;
};

// Observes the simulation's current state into progress: the geometry, a tracker
// update, and (when `sample`) the steady-state window. What run_chain does after each
// step; also for sessions that step a simulation themselves (app/pipeline/engine_session).
ChainGeometry observe_chain(const Simulation& sim, const ChainRunOptions& options,
                            ChainProgress& progress, bool sample);
// Whether the state just reached is a row of the series (every sample_every steps and
// the last step of the run).
bool is_sample_step(const Simulation& sim);

// on_sample returns false to stop the run early (for example on an interrupt).
using SampleCallback = std::function<bool(const Simulation&, const ChainSample&)>;

// progress: where a resumed run stands (from a checkpoint), updated as the run goes;
// null: a fresh run from the simulation's current state.
ChainRunResult run_chain(Simulation& sim, const ChainRunOptions& options,
                         const SampleCallback& on_sample = nullptr,
                         ChainProgress* progress = nullptr);

// The result of a chain run that has reached the simulation's current state with this
// bookkeeping (what run_chain returns; also for runs stepped by an engine session).
ChainRunResult chain_run_result(const Simulation& sim, const ChainRunOptions& options,
                                const ChainProgress& progress, bool completed, std::string error);

// Surface gap at which a bond counts as broken for this run.
double breakup_threshold(const Simulation& sim);

}  // namespace magchain
