// Where a session or a resumed run starts from: a scenario (file or name), or a
// checkpoint file (app/checkpoint_file.hpp: the scenario it was made from plus the exact
// state), told apart by the file's first bytes. Overrides (--set key=value) apply to
// the scenario; when starting from a saved state only keys that cannot change the
// physics of the continuation are accepted (render.*, time.rotations, time.duration;
// the run length may change the automatic time step, which the restore then refuses).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"

namespace magchain {

struct SimulationStart {
  Scenario scenario;  // effective: overrides applied
  std::unique_ptr<Simulation> sim;
  ChainProgress progress;  // restored bookkeeping, or fresh
  std::string origin;      // "scenario" or "checkpoint"
};

// Throws ScenarioError, ParamException, CheckpointError or std::runtime_error, each
// naming the file, key or byte offset: all bad input (exit 2).
SimulationStart start_simulation(const std::string& source, const std::vector<std::string>& overrides);

// Whether `--set key=value` may be applied when resuming from a saved state.
bool override_allowed_on_resume(const std::string& override_text);

}  // namespace magchain
