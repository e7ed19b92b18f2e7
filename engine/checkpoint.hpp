// Exact checkpoints: the whole state of a simulation as bytes, such that restoring it
// into a simulation made from the same parameters and stepping on gives the same bits
// as never having stopped (field phase, frequency changes by set_omega, integrator
// state, SPH particle order and neighbour list included). Optionally the chain-run
// bookkeeping (breakup tracker, steady-state window) goes along, so a resumed run
// reports the same breakups and summary.
//
// Blob layout (version 1; all values little-endian, doubles as IEEE-754 bits):
//   offset  0  8 bytes  magic "MGCHKPT1"
//           8  u32      format version (1)
//          12  u32      flags: bit 0 = a chain-run section precedes the state
//          16  u64      size of the whole blob in bytes
//          24  u32 + n  model name ("stokes", "sph")
//          ..           chain-run section when flagged (chain_run.hpp ChainProgress)
//          ..           common state: t, step, field_phase, omega, dt (checked), StepStats,
//                       beads (radius, mass, inertia, x, v, w, q)
//          ..           model state (stokes: nothing more; sph: see sph_checkpoint.cpp),
//                       up to the end of the blob
// Any mismatch throws CheckpointError naming the byte offset: bad magic, unsupported
// version, model name, sizes, counts that differ from the simulation's, truncation,
// trailing bytes. The blob carries no checksum of its own: the containers that hold it
// (checkpoint files, stream frames) checksum it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/checkpoint_codec.hpp"
#include "engine/simulation.hpp"

namespace magchain {

struct ChainProgress;

constexpr std::uint32_t kCheckpointVersion = 1;

std::vector<std::uint8_t> save_checkpoint(const Simulation& sim);
// With the chain-run bookkeeping of a run or session.
std::vector<std::uint8_t> save_checkpoint(const Simulation& sim, const ChainProgress& chain);

// Restores into sim (made from the same parameters). Nothing changes when it throws.
void restore_checkpoint(Simulation& sim, const std::uint8_t* data, std::size_t size);
// Also restores the chain-run section into *chain when the blob has one (returns
// whether it had); chain may be null.
bool restore_checkpoint(Simulation& sim, const std::uint8_t* data, std::size_t size,
                        ChainProgress* chain);

// The header fields, checked (magic, version, size), without a simulation.
struct CheckpointHeader {
  std::uint32_t version = 0;
  bool has_chain = false;
  std::uint64_t size = 0;
  std::string model;
};
CheckpointHeader read_checkpoint_header(const std::uint8_t* data, std::size_t size);

}  // namespace magchain
