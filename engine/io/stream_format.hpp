// The state stream's on-disk layout (docs/formats.md): constants and the
// plain structs the writer and the reader exchange. A stream is a sequence of zstd
// frames, so the `zstd` tool lists and decompresses it:
//   [header data frame][snapshot data frame]... [index skippable frame][footer skippable frame]
// Data frames carry zstd's content checksum and content size; the skippable frames
// carry a CRC-32 (zlib) of their payload. All numbers are little-endian.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace magchain::stream {

constexpr std::uint32_t kFormatVersion = 1;
constexpr char kHeaderMagic[8] = {'M', 'A', 'G', 'C', 'H', 'A', 'I', 'N'};  // header payload
constexpr char kSnapshotTag[4] = {'M', 'C', 'S', 'N'};                      // snapshot payload
constexpr char kIndexTag[4] = {'M', 'C', 'S', 'I'};                         // index payload
constexpr char kFooterTag[4] = {'M', 'C', 'S', 'E'};                        // footer payload end
constexpr std::uint32_t kZstdMagic = 0xFD2FB528u;
constexpr std::uint32_t kSkippableIndexMagic = 0x184D2A5Eu;   // skippable frame, variant E
constexpr std::uint32_t kSkippableFooterMagic = 0x184D2A5Fu;  // skippable frame, variant F
constexpr std::size_t kFooterPayloadSize = 24;
constexpr std::size_t kFooterSize = 8 + kFooterPayloadSize;  // the file's last 32 bytes
constexpr std::size_t kIndexEntrySize = 40;

// How the fluid particles of a snapshot are stored.
enum class FluidStorage : std::uint8_t { None = 0, All = 1, Slice = 2 };
const char* fluid_storage_name(FluidStorage s);  // "none", "all", "slice"

// The first frame: what the stream is, once.
struct StreamHeader {
  std::uint32_t version = kFormatVersion;
  std::string model;     // "stokes", "sph"
  std::string scenario;  // the full scenario TOML as run (overrides applied)
  std::int32_t bead_count = 0;
  std::int64_t fluid_particles = 0;  // fluid particles of the model (all of them)
  FluidStorage fluid = FluidStorage::None;
  double slice_thickness = 0;  // Slice: particles with |y - slice_y0| <= thickness / 2
  double slice_y0 = 0;         // Slice: the chain's plane (the box centre)
  // Lossy fluid storage: 0 = float32 as computed; > 0: rounded to multiples of this
  // value and stored as int32 (positions [a], velocities [a / time unit]).
  double quantum_x = 0, quantum_v = 0;
  bool lossy() const { return quantum_x > 0 || quantum_v > 0; }
  // Run facts a reader needs without rebuilding the run (omega, omega_c_eq27,
  // equilibrium_gap, breakup_gap, dt, box.lx/ly/lz, dx), in writing order.
  std::vector<std::pair<std::string, double>> setup;
  // sph: the particles of each bead, as offsets from the sphere centre in the bead's
  // body frame (world offset = q * offset); empty for bead-level models.
  std::vector<std::vector<Eigen::Vector3f>> bead_particles;

  double setup_value(const std::string& key, double fallback) const;
};

// One row of the seek index (also what a forward scan rebuilds).
struct FrameEntry {
  std::uint64_t offset = 0;  // byte offset of the frame's zstd frame in the file
  std::uint64_t size = 0;    // its compressed size in bytes
  double t = 0;
  std::int64_t step = 0;
  std::uint32_t flags = 0;  // kHasCheckpoint
};
constexpr std::uint32_t kHasCheckpoint = 1;

// A corrupt, truncated or foreign stream. offset: the byte of the file at fault.
class StreamError : public std::runtime_error {
 public:
  StreamError(std::uint64_t offset, const std::string& what)
      : std::runtime_error("byte " + std::to_string(offset) + ": " + what), offset_(offset) {}
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

// Writer settings that are not part of the header.
struct StreamOptions {
  int level = 1;  // zstd level (1..19; 1-3 are the useful ones)
};

}  // namespace magchain::stream
