// Reads a state stream (docs/formats.md). Opening reads and checks the
// header (a foreign, wrong-version or corrupt header is refused with StreamError
// naming the byte offset), then takes the frame table from the trailing index when
// the footer and index are intact, or else scans the frames forward, checking each
// frame's checksum, and stops at the last whole, intact frame (a warning names the
// offset where it stopped: a cut-off tail, a corrupt frame). refresh() continues the
// scan over bytes appended since (a stream still being written) until the index
// appears.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/stream_format.hpp"
#include "engine/io/stream_record.hpp"

struct ZSTD_DCtx_s;

namespace magchain::stream {

class StateStreamReader {
 public:
  explicit StateStreamReader(std::string path);
  ~StateStreamReader();
  StateStreamReader(const StateStreamReader&) = delete;
  StateStreamReader& operator=(const StateStreamReader&) = delete;

  const std::string& path() const { return path_; }
  const StreamHeader& header() const { return header_; }
  std::uint64_t header_size() const { return header_end_; }  // bytes of the header frame
  std::size_t frames() const { return entries_.size(); }
  const std::vector<FrameEntry>& entries() const { return entries_; }
  // True when the frame table came from the file's index (the writer closed it).
  bool indexed() const { return indexed_; }
  // Whether a StateStreamWriter (of any process) has the file open: it holds an
  // advisory lock until it closes or its process ends.
  bool writer_alive() const;
  // Why the frame table ends where it does, when not at a clean end (cut-off tail,
  // corrupt frame, damaged index), each naming a byte offset.
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::uint64_t file_size() const { return file_size_; }

  // Frame k, checked (checksum, layout). Throws StreamError at the frame's offset.
  StreamFrame read(std::size_t k);
  // The bead part of frame k only (decompresses just that prefix; no checksum check).
  StreamFrame read_beads(std::size_t k);
  // Scans what was appended since the last look (no-op once indexed). Returns the
  // number of new frames.
  std::size_t refresh();

  // The last frame with t <= time (within 1e-9 of a frame's t counts as at it);
  // nullopt when time is before the first frame or there is no frame.
  std::optional<std::size_t> frame_at_time(double time) const;

 private:
  struct Extent {
    enum Kind { Data, Skippable, Truncated, Corrupt } kind;
    std::uint64_t size = 0;
    std::uint32_t magic = 0;
    std::string why;
  };
  Extent extent_at(std::uint64_t off) const;
  std::vector<std::uint8_t> read_bytes(std::uint64_t off, std::uint64_t n) const;
  std::vector<std::uint8_t> decompress(std::uint64_t off,
                                       const std::vector<std::uint8_t>& frame) const;
  bool load_index();
  void scan();
  // A warning for an index (or footer) frame at off that load_index() did not take.
  void warn_unread_index(std::uint64_t off, const Extent& e);
  void stat_size();

  std::string path_;
  int fd_ = -1;
  ZSTD_DCtx_s* dctx_ = nullptr;
  std::uint64_t file_size_ = 0, header_end_ = 0, scan_end_ = 0;
  StreamHeader header_;
  std::vector<FrameEntry> entries_;
  bool indexed_ = false;
  std::vector<std::string> warnings_;
};

}  // namespace magchain::stream
