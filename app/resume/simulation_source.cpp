#include "app/resume/simulation_source.hpp"

#include <fmt/core.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "app/resume/checkpoint_file.hpp"
#include "engine/checkpoint.hpp"
#include "engine/io/state_stream_reader.hpp"

namespace magchain {

bool starts_as_stream(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint8_t head[4] = {};
  in.read(reinterpret_cast<char*>(head), 4);
  std::uint32_t magic = 0;
  std::memcpy(&magic, head, 4);
  return in.gcount() == 4 && magic == stream::kZstdMagic;
}

bool override_allowed_on_resume(const std::string& kv) {
  const std::string key = override_key(kv);
  return key.rfind("render.", 0) == 0 || key == "time.rotations" || key == "time.duration";
}

bool is_saved_state(const std::string& path) { return is_checkpoint_file(path) || starts_as_stream(path); }

SavedState read_saved_state(const std::string& path) {
  SavedState s;
  s.path = path;
  if (is_checkpoint_file(path)) {
    CheckpointFile f = read_checkpoint_file(path);
    s.kind = SavedState::CheckpointFile;
    s.scenario = std::move(f.scenario);
    s.blob = std::move(f.blob);
    return s;
  }
  stream::StateStreamReader r(path);
  s.kind = SavedState::Stream;
  s.header = r.header();
  s.scenario = r.header().scenario;
  s.warnings = r.warnings();
  const auto& e = r.entries();
  std::size_t k = e.size();
  while (k > 0 && !(e[k - 1].flags & stream::kHasCheckpoint)) --k;
  if (k == 0 && e.empty())
    throw std::runtime_error(path + ": the stream has no whole frame after its header (the run stopped "
                             "before its first sample was written): nothing to resume from");
  if (k == 0)
    throw std::runtime_error(path + ": none of its " + std::to_string(e.size()) +
                             " frames holds a checkpoint (output.checkpoint_every was 0 when it was written)");
  try {
    s.blob = r.read(k - 1).checkpoint;
  } catch (const stream::StreamError& err) {
    throw std::runtime_error(path + ": " + err.what());
  }
  s.frames.assign(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(k));
  return s;
}

SimulationStart start_simulation(const std::string& source, const std::vector<std::string>& overrides) {
  SimulationStart s;
  if (is_saved_state(source)) {
    for (const auto& kv : overrides)
      if (!override_allowed_on_resume(kv))
        throw std::runtime_error("--set " + override_key(kv) +
                                 ": cannot be changed when starting from a saved state (" + source +
                                 "); only render.*, time.rotations and time.duration can");
    SavedState saved;
    try {
      saved = read_saved_state(source);
    } catch (const stream::StreamError& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    // What the reader noticed (a cut-off tail, a damaged index, bytes after the footer):
    // the run goes on from the last checkpoint before it.
    for (const auto& w : saved.warnings) fmt::print(stderr, "warning: {}: {}\n", source, w);
    s.scenario = parse_scenario(saved.scenario, source + " (its scenario)", overrides);
    // Since the effective text names every key, only a state saved by an earlier
    // magchain lacks some; it goes on with this build's defaults for them, which may
    // not be what it started with.
    if (!s.scenario.defaulted.empty()) {
      std::string keys;
      for (const auto& kv : s.scenario.defaulted) keys += (keys.empty() ? "" : ", ") + kv;
      fmt::print(stderr,
                 "note: {}: saved by an earlier magchain, its scenario does not name {} key(s); "
                 "they take this build's defaults, which may differ from the ones it started "
                 "with: {}\n",
                 source, s.scenario.defaulted.size(), keys);
    }
    s.sim = make_simulation(s.scenario.params);
    try {
      restore_checkpoint(*s.sim, saved.blob.data(), saved.blob.size(), &s.progress);
    } catch (const CheckpointError& e) {
      const std::string where = saved.kind == SavedState::Stream
                                    ? "the checkpoint of stream frame " + std::to_string(saved.frames.size() - 1)
                                    : "the saved state (from byte " + std::to_string(32 + saved.scenario.size()) +
                                          " of the file)";
      throw std::runtime_error(source + ": " + where + ": " + e.what());
    }
    s.origin = saved.kind == SavedState::Stream ? "stream" : "checkpoint";
    s.saved = std::make_unique<SavedState>(std::move(saved));
    return s;
  }
  // A damaged saved state would otherwise be read as a scenario, and refused for what
  // TOML or the scenario keys make of its bytes.
  const std::string ext = std::filesystem::path(source).extension().string();
  if (ext == ".mcs" || ext == ".ckpt")
    throw std::runtime_error(source + ": byte 0: not a state stream nor a checkpoint file (neither's magic "
                             "number; the file is empty or damaged), and not a scenario");
  s.scenario = load_scenario(resolve_scenario_path(source), overrides);
  s.sim = make_simulation(s.scenario.params);
  s.origin = "scenario";
  return s;
}

}  // namespace magchain
