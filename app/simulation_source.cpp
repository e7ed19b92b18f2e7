#include "app/simulation_source.hpp"

#include "app/checkpoint_file.hpp"
#include "engine/checkpoint.hpp"

namespace magchain {

bool override_allowed_on_resume(const std::string& kv) {
  const std::string key = kv.substr(0, kv.find('='));
  auto trimmed = key;
  while (!trimmed.empty() && trimmed.back() == ' ') trimmed.pop_back();
  return trimmed.rfind("render.", 0) == 0 || trimmed == "time.rotations" || trimmed == "time.duration";
}

SimulationStart start_simulation(const std::string& source, const std::vector<std::string>& overrides) {
  SimulationStart s;
  if (is_checkpoint_file(source)) {
    for (const auto& kv : overrides)
      if (!override_allowed_on_resume(kv))
        throw std::runtime_error("--set " + kv.substr(0, kv.find('=')) +
                                 ": cannot be changed when starting from a saved state (" + source +
                                 "); only render.*, time.rotations and time.duration can");
    CheckpointFile f = read_checkpoint_file(source);
    s.scenario = parse_scenario(f.scenario, source + " (its scenario)", overrides);
    s.sim = make_simulation(s.scenario.params);
    try {
      restore_checkpoint(*s.sim, f.blob.data(), f.blob.size(), &s.progress);
    } catch (const CheckpointError& e) {
      // Offsets inside the blob, which starts after the file's header and scenario.
      throw std::runtime_error(source + ": the saved state (at byte " +
                               std::to_string(32 + f.scenario.size()) + " of the file): " + e.what());
    }
    s.origin = "checkpoint";
    return s;
  }
  s.scenario = load_scenario(resolve_scenario_path(source), overrides);
  s.sim = make_simulation(s.scenario.params);
  s.origin = "scenario";
  return s;
}

}  // namespace magchain
