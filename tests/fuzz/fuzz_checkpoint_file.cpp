// libFuzzer harness: a checkpoint file (app/resume/checkpoint_file.cpp: container,
// CRC-32) and what `magchain step FILE` / `run --resume FILE` do with it: its scenario
// parsed, a simulation made from it, the engine blob restored into it
// (engine/checkpoint.cpp). The CRC is checked before anything else, so the harness also
// takes inputs that start with "FIX-CRC" and then fixes up their CRC (the rest of the
// input is the file), letting mutations reach the scenario and the blob. Models are made
// only when small (a stokes chain of at most 64 beads, an SPH box of at most 5000
// particles), to keep each input fast. Refusals (std::runtime_error from the container,
// ScenarioError, ParamException, CheckpointError) are the expected answers.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/resume/checkpoint_file.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/checkpoint.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace {

bool small_enough(const magchain::Params& p) {
  if (p.fluid.model == "stokes") return p.beads.count <= 64;
  return magchain::lattice_particle_memory(p).bytes <= 5000 * 1474.0 + 64 * 4096.0;
}

void exercise(const std::string& path) {
  const magchain::CheckpointFile f = magchain::read_checkpoint_file(path);
  (void)magchain::read_checkpoint_header(f.blob.data(), f.blob.size());
  const magchain::Scenario sc = magchain::parse_scenario(f.scenario, path, {});
  if (!small_enough(sc.params)) return;
  auto sim = magchain::make_simulation(sc.params);
  magchain::ChainProgress progress;
  magchain::restore_checkpoint(*sim, f.blob.data(), f.blob.size(), &progress);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  static const char kFix[] = "FIX-CRC";
  if (size >= 7 + 4 && std::memcmp(data, kFix, 7) == 0) {
    bytes.erase(bytes.begin(), bytes.begin() + 7);
    const std::size_t body = bytes.size() - 4;
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), bytes.data(), static_cast<uInt>(body)));
    std::memcpy(bytes.data() + body, &crc, 4);
  }
  const std::string path =
      magchain::fuzz::write_scratch("checkpoint", ".mcsave", bytes.data(), bytes.size());
  if (path.empty()) return 0;
  try {
    exercise(path);
  } catch (const magchain::ScenarioError&) {
  } catch (const magchain::ParamException&) {
  } catch (const std::runtime_error&) {  // the container's refusals, CheckpointError
  }
  return 0;
}
