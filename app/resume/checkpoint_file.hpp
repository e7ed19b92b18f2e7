// Checkpoint files (`magchain step`'s `save PATH`; read by `magchain step FILE` and
// `magchain run --resume FILE`): the scenario as run and an engine checkpoint blob
// (engine/checkpoint.hpp), with a CRC-32 over everything.
//
// Layout (version 1, little-endian):
//   offset  0  8 bytes  magic "MGCHSAVE"
//           8  u32      container version (1)
//          12  u32      reserved, 0
//          16  u64      S: length of the scenario text
//          24  u64      B: length of the checkpoint blob
//          32  S bytes  the scenario (TOML, overrides applied: Scenario::effective)
//        32+S  B bytes  the checkpoint blob (its own header: magic "MGCHKPT1", version...)
//      32+S+B  u32      CRC-32 (zlib) of bytes [0, 32 + S + B)
// Written to PATH.tmp and renamed, so a crash never leaves a half-written file at PATH.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace magchain {

struct CheckpointFile {
  std::string scenario;             // TOML text
  std::vector<std::uint8_t> blob;   // engine checkpoint
};

// Throws std::runtime_error naming the path (cannot write).
void write_checkpoint_file(const std::string& path, const CheckpointFile& file);
// Throws std::runtime_error naming the path and the byte offset of what is wrong.
CheckpointFile read_checkpoint_file(const std::string& path);
// Whether the file starts with the container's magic.
bool is_checkpoint_file(const std::string& path);

}  // namespace magchain
