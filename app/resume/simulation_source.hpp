// Where a session or a resumed run starts from: a scenario (file or name), a
// checkpoint file (app/resume/checkpoint_file.hpp: the scenario it was made from plus the
// exact state), or a state stream (engine/io: its scenario and its last frame that
// holds a checkpoint), told apart by the file's first bytes. Overrides (--set
// key=value) apply to the scenario; when starting from a saved state only keys that
// cannot change the physics of the continuation are accepted (render.*, time.rotations,
// time.duration; the run length may change an automatic time step, which the restore
// then refuses).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/io/stream_format.hpp"
#include "engine/simulation.hpp"

namespace magchain {

// A saved state read from a file.
struct SavedState {
  enum Kind { CheckpointFile, Stream } kind = CheckpointFile;
  std::string path;
  std::string scenario;             // TOML text
  std::vector<std::uint8_t> blob;   // engine checkpoint (engine/checkpoint.hpp)
  // Stream: its header, its frames up to and including the checkpoint frame, and
  // the reader's warnings (a cut-off tail after a crash).
  stream::StreamHeader header;
  std::vector<stream::FrameEntry> frames;
  std::vector<std::string> warnings;
};

// Whether the file is a checkpoint file or a state stream (by its first bytes).
bool is_saved_state(const std::string& path);
// Whether the file starts as a state stream does (a zstd frame's magic number).
bool starts_as_stream(const std::string& path);
// Throws std::runtime_error / stream::StreamError naming the path and byte offset.
SavedState read_saved_state(const std::string& path);

struct SimulationStart {
  Scenario scenario;  // effective: overrides applied
  std::unique_ptr<Simulation> sim;
  ChainProgress progress;  // restored bookkeeping, or fresh
  std::string origin;      // "scenario", "checkpoint" or "stream"
  std::unique_ptr<SavedState> saved;  // when started from a saved state
};

// Throws ScenarioError, ParamException or std::runtime_error, each naming the file,
// key or byte offset: all bad input (exit 2).
SimulationStart start_simulation(const std::string& source, const std::vector<std::string>& overrides);

// Whether `--set key=value` may be applied when resuming from a saved state.
bool override_allowed_on_resume(const std::string& override_text);

}  // namespace magchain
