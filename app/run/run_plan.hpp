// Where a run starts and where it writes: the scenario (from its file, or from a saved
// state with --resume), the simulation, the output folder (made, checked writable and
// locked), whether a resume continues the interrupted run's outputs in place (and that
// they allow it), and the stream's header. Everything here is checked before anything
// runs or is written, so that bad input leaves the folder as it was.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/commands/commands.hpp"
#include "app/resume/simulation_source.hpp"
#include "app/run/output_folder.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/io/stream_format.hpp"
#include "engine/simulation.hpp"

namespace magchain {

struct RunPlan {
  Scenario sc;  // effective: the overrides and the rendering options applied
  std::unique_ptr<Simulation> sim;
  ChainProgress progress;             // run --resume: the restored chain bookkeeping
  std::unique_ptr<SavedState> saved;  // run --resume: what it continues
  std::string dir;                    // the output folder
  FolderLock lock;                    // held until the run's outputs are complete
  // Continue the stream and series of the interrupted run in its folder.
  bool in_place = false;
  std::string history_csv;  // resumed from a stream: the series beside it (the theta(t) plot)
  stream::StreamHeader stream_header;  // output.stream: the header the stream starts with
  std::int64_t resumed_at_step = 0;    // the step the run starts at (0 for a new run)
  std::int64_t samples_done = 0;       // samples taken before it (the checkpoint's own included)

  bool fluid_only() const { return sc.params.beads.count == 0; }
  // Samples, frames of every `every`-th sample, taken before the resume point.
  std::int64_t taken(std::int64_t every) const {
    return samples_done > 0 ? (samples_done - 1) / every + 1 : 0;
  }
};

// Fills `plan` (its scenario first, so that a caller can name the scenario's file in an
// error). Throws ScenarioError, ParamException or std::runtime_error: all bad input.
void plan_run(const RunOptions& options, RunPlan& plan);

// The rendering options of `run`, as overrides of render.* keys (after the user's
// --set, so an option wins), so that they are checked like the scenario's keys.
std::vector<std::string> render_overrides(const RunOptions& options);

}  // namespace magchain
