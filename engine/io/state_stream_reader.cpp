#define ZSTD_STATIC_LINKING_ONLY  // ZSTD_getFrameHeader
#include "engine/io/state_stream_reader.hpp"

#include <sys/file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>

#include "engine/io/byte_buffer.hpp"

namespace magchain::stream {

namespace {

constexpr std::uint64_t kMaxPayload = std::uint64_t(4) << 30;  // refuse larger claimed frame contents

std::uint32_t crc(const std::uint8_t* p, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), p, static_cast<uInt>(n)));
}

std::uint32_t le32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

bool is_skippable(std::uint32_t magic) { return (magic & 0xFFFFFFF0u) == 0x184D2A50u; }

std::string hex4(std::uint32_t m) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", m);
  return b;
}

}  // namespace

StateStreamReader::StateStreamReader(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open: " + std::strerror(errno));
  dctx_ = ZSTD_createDCtx();
  if (!dctx_) throw std::runtime_error("zstd: cannot create a decompression context");
  try {
    stat_size();
    if (file_size_ < 4) throw StreamError(0, "not a magchain state stream: the file has only " + std::to_string(file_size_) + " bytes");
    const auto first = read_bytes(0, 4);
    if (le32(first.data()) != kZstdMagic)
      throw StreamError(0, "not a magchain state stream: it does not start with a zstd frame (magic " + hex4(le32(first.data())) + ")");
    const Extent e = extent_at(0);
    if (e.kind == Extent::Truncated) throw StreamError(0, "the header frame is cut off: " + e.why);
    if (e.kind != Extent::Data)
      throw StreamError(0, "not a magchain state stream, or its header frame is corrupt: " + e.why);
    std::vector<std::uint8_t> payload;
    try {
      payload = decompress(0, read_bytes(0, e.size));
    } catch (const StreamError& err) {
      throw StreamError(0, std::string("the header frame is corrupt: ") + err.what());
    }
    try {
      header_ = decode_header(payload.data(), payload.size());
    } catch (const PayloadError& err) {
      throw StreamError(0, "header (payload byte " + std::to_string(err.position()) + "): " + err.what());
    }
    header_end_ = scan_end_ = e.size;
    if (!load_index()) scan();
  } catch (...) {
    ::close(fd_);
    ZSTD_freeDCtx(dctx_);
    throw;
  }
}

StateStreamReader::~StateStreamReader() {
  if (fd_ >= 0) ::close(fd_);
  if (dctx_) ZSTD_freeDCtx(dctx_);
}

bool StateStreamReader::writer_alive() const {
  if (::flock(fd_, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd_, LOCK_UN);
    return false;
  }
  return errno == EWOULDBLOCK;
}

void StateStreamReader::stat_size() {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw std::runtime_error(path_ + ": cannot stat: " + std::strerror(errno));
  file_size_ = static_cast<std::uint64_t>(st.st_size);
}

std::vector<std::uint8_t> StateStreamReader::read_bytes(std::uint64_t off, std::uint64_t n) const {
  std::vector<std::uint8_t> b(n);
  std::uint64_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, b.data() + got, n - got, static_cast<off_t>(off + got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw StreamError(off + got, std::string("read error: ") + std::strerror(errno));
    if (r == 0) break;
    got += static_cast<std::uint64_t>(r);
  }
  b.resize(got);
  return b;
}

// Where the frame at off ends, from its header and block headers (nothing decoded).
StateStreamReader::Extent StateStreamReader::extent_at(std::uint64_t off) const {
  Extent e{Extent::Corrupt, 0, 0, ""};
  const auto head = read_bytes(off, ZSTD_FRAMEHEADERSIZE_MAX);
  if (head.size() < 4) {
    e.kind = Extent::Truncated;
    e.why = std::to_string(head.size()) + " bytes of a frame";
    return e;
  }
  e.magic = le32(head.data());
  if (is_skippable(e.magic)) {
    if (head.size() < 8) {
      e.kind = Extent::Truncated;
      e.why = "a skippable frame's header is cut off";
      return e;
    }
    e.size = 8 + static_cast<std::uint64_t>(le32(head.data() + 4));
    e.kind = off + e.size <= file_size_ ? Extent::Skippable : Extent::Truncated;
    if (e.kind == Extent::Truncated) e.why = "a skippable frame of " + std::to_string(e.size) + " bytes is cut off";
    return e;
  }
  if (e.magic != kZstdMagic) {
    e.why = "no zstd frame starts here (magic " + hex4(e.magic) + ")";
    return e;
  }
  ZSTD_frameHeader fh;
  const std::size_t hr = ZSTD_getFrameHeader(&fh, head.data(), head.size());
  if (ZSTD_isError(hr)) {
    e.why = std::string("zstd frame header: ") + ZSTD_getErrorName(hr);
    return e;
  }
  if (hr != 0) {
    e.kind = Extent::Truncated;
    e.why = "the frame header is cut off";
    return e;
  }
  if (!fh.checksumFlag) {
    e.why = "the zstd frame has no content checksum (every frame of a magchain stream has one)";
    return e;
  }
  std::uint64_t pos = off + fh.headerSize;
  for (;;) {
    const auto bh = read_bytes(pos, 3);
    if (bh.size() < 3) {
      e.kind = Extent::Truncated;
      e.why = "the stream ends inside a frame";
      return e;
    }
    const std::uint32_t h = bh[0] | (bh[1] << 8) | (static_cast<std::uint32_t>(bh[2]) << 16);
    const bool last = h & 1;
    const std::uint32_t type = (h >> 1) & 3, size = h >> 3;
    if (type == 3 || size > ZSTD_BLOCKSIZE_MAX) {
      e.why = "corrupt zstd block header at byte " + std::to_string(pos);
      return e;
    }
    pos += 3 + (type == 1 ? 1 : size);
    if (last) break;
    if (pos >= file_size_) {
      e.kind = Extent::Truncated;
      e.why = "the stream ends inside a frame";
      return e;
    }
  }
  pos += 4;  // content checksum
  e.size = pos - off;
  if (pos > file_size_) {
    e.kind = Extent::Truncated;
    e.why = "the stream ends inside a frame";
    return e;
  }
  e.kind = Extent::Data;
  return e;
}

std::vector<std::uint8_t> StateStreamReader::decompress(std::uint64_t off, const std::vector<std::uint8_t>& frame) const {
  const unsigned long long n = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (n == ZSTD_CONTENTSIZE_ERROR || n == ZSTD_CONTENTSIZE_UNKNOWN)
    throw StreamError(off, "the zstd frame does not state its content size");
  if (n > kMaxPayload) throw StreamError(off, "the zstd frame claims " + std::to_string(n) + " bytes of content");
  // The buffer grows with what actually decodes, so a damaged content size does not
  // make us allocate it; zstd checks the size and the checksum at the frame's end.
  std::vector<std::uint8_t> out(static_cast<std::size_t>(std::min<unsigned long long>(n, 4 * frame.size() + 65536)));
  ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
  ZSTD_inBuffer in{frame.data(), frame.size(), 0};
  ZSTD_outBuffer ob{out.data(), out.size(), 0};
  for (;;) {
    const std::size_t in_before = in.pos, out_before = ob.pos;
    const std::size_t r = ZSTD_decompressStream(dctx_, &ob, &in);
    if (ZSTD_isError(r)) {
      ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
      throw StreamError(off, std::string("zstd: ") + ZSTD_getErrorName(r));
    }
    if (r == 0) break;  // the frame is complete and its checksum matched
    if (ob.pos == ob.size) {
      if (out.size() >= n) {
        if (in.pos > in_before || ob.pos > out_before) continue;  // e.g. the checksum is still to read
        ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
        throw StreamError(off, "the zstd frame holds more than the " + std::to_string(n) + " bytes it says");
      }
      out.resize(static_cast<std::size_t>(std::min<unsigned long long>(n, 2 * out.size())));
      ob.dst = out.data();
      ob.size = out.size();
    } else if (in.pos == in.size) {
      ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
      throw StreamError(off, "the zstd frame is cut off");
    }
  }
  if (in.pos != in.size) throw StreamError(off, "bytes after the end of the zstd frame");
  if (ob.pos != n) throw StreamError(off, "the zstd frame's content is shorter than it says");
  out.resize(ob.pos);
  return out;
}

bool StateStreamReader::load_index() {
  if (file_size_ < header_end_ + kFooterSize) return false;
  const std::uint64_t foot_off = file_size_ - kFooterSize;
  const auto f = read_bytes(foot_off, kFooterSize);
  if (f.size() != kFooterSize || le32(f.data()) != kSkippableFooterMagic || le32(f.data() + 4) != kFooterPayloadSize ||
      std::memcmp(f.data() + 28, kFooterTag, 4) != 0)
    return false;  // no footer: a stream not closed (still written, or cut off)
  auto damaged = [&](std::uint64_t at, const std::string& why) {
    warnings_.push_back("byte " + std::to_string(at) + ": the seek index is damaged (" + why + "); the frames were scanned instead");
    return false;
  };
  if (crc(f.data() + 8, 16) != le32(f.data() + 24)) return damaged(foot_off, "footer checksum mismatch");
  const std::uint64_t index_off = le64(f.data() + 8), count = le64(f.data() + 16);
  if (index_off < header_end_ || index_off + 8 > foot_off) return damaged(foot_off, "footer points outside the file");
  if (count > (foot_off - index_off) / kIndexEntrySize) return damaged(foot_off, "impossible frame count " + std::to_string(count));
  const auto ih = read_bytes(index_off, 8);
  if (le32(ih.data()) != kSkippableIndexMagic) return damaged(index_off, "no index frame where the footer points");
  const std::uint64_t psize = le32(ih.data() + 4);
  if (index_off + 8 + psize != foot_off || psize != 16 + count * kIndexEntrySize + 4)
    return damaged(index_off, "index size does not match its " + std::to_string(count) + " entries");
  const auto p = read_bytes(index_off + 8, psize);
  if (crc(p.data(), psize - 4) != le32(p.data() + psize - 4)) return damaged(index_off, "index checksum mismatch");
  if (std::memcmp(p.data(), kIndexTag, 4) != 0 || le64(p.data() + 8) != count) return damaged(index_off, "index tag or count");
  if (le32(p.data() + 4) != header_.version) return damaged(index_off, "index version differs from the header's");
  std::vector<FrameEntry> entries(count);
  std::uint64_t expect = header_end_;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint8_t* q = p.data() + 16 + i * kIndexEntrySize;
    FrameEntry& e = entries[i];
    e.offset = le64(q);
    e.size = le64(q + 8);
    std::memcpy(&e.t, q + 16, 8);
    std::memcpy(&e.step, q + 24, 8);
    e.flags = le32(q + 32);
    if (e.offset != expect || e.size == 0) return damaged(index_off, "entry " + std::to_string(i) + " does not follow the previous frame");
    if (!std::isfinite(e.t) || e.step < 0 || (i && !(e.t >= entries[i - 1].t)))
      return damaged(index_off + 8 + 16 + i * kIndexEntrySize,
                     "entry " + std::to_string(i) + " has an impossible time or step");
    expect = e.offset + e.size;
  }
  if (expect != index_off) return damaged(index_off, "the frames do not end where the index starts");
  entries_ = std::move(entries);
  indexed_ = true;
  scan_end_ = index_off;
  return true;
}

void StateStreamReader::warn_unread_index(std::uint64_t off, const Extent& e) {
  const std::uint64_t after = off + e.size;
  std::string why;
  if (e.magic == kSkippableFooterMagic) {
    why = "a footer with no index before it";
  } else if (after == file_size_) {
    why = "the index has no footer after it";
  } else {
    const Extent f = extent_at(after);
    if (f.kind == Extent::Skippable && f.magic == kSkippableFooterMagic && f.size == kFooterSize &&
        after + f.size < file_size_) {
      // Said even when load_index() has warned: the file's last bytes, which it read as
      // a footer, are not this stream's (for example a second stream appended).
      const std::uint64_t extra = file_size_ - (after + f.size);
      warnings_.push_back("byte " + std::to_string(after + f.size) + ": " + std::to_string(extra) +
                          (extra == 1 ? " byte follows" : " bytes follow") + " the footer at byte " +
                          std::to_string(after) + "; they are not part of the stream");
      return;
    }
    why = "the footer at byte " + std::to_string(after) + " is damaged or cut off";
  }
  if (warnings_.empty())
    warnings_.push_back("byte " + std::to_string(off) + ": the stream's index was not read (" + why +
                        "); the frames were scanned instead");
}

void StateStreamReader::scan() {
  while (scan_end_ < file_size_) {
    const std::uint64_t off = scan_end_;
    const Extent e = extent_at(off);
    const std::string where = "byte " + std::to_string(off) + ": ";
    const std::string kept = "; playing the " + std::to_string(entries_.size()) + " frames before it";
    if (e.kind == Extent::Truncated) {
      warnings_.push_back(where + "frame " + std::to_string(entries_.size()) + " is incomplete (" + e.why +
                          ", the file has " + std::to_string(file_size_) + " bytes): the stream was not closed" + kept);
      return;
    }
    if (e.kind == Extent::Corrupt) {
      warnings_.push_back(where + "frame " + std::to_string(entries_.size()) + " is corrupt (" + e.why + ")" + kept);
      return;
    }
    if (e.kind == Extent::Skippable) {
      // The index (or footer) of a stream: the end of its frames. When load_index() did
      // not take it, the index is damaged (load_index() said so), or the footer is, or
      // bytes follow the footer (said here), or the stream is being closed right now.
      if (e.magic == kSkippableIndexMagic || e.magic == kSkippableFooterMagic) {
        warn_unread_index(off, e);
        return;
      }
      scan_end_ = off + e.size;  // a skippable frame of someone else's: skip it
      continue;
    }
    FrameEntry entry;
    try {
      const auto payload = decompress(off, read_bytes(off, e.size));
      entry = peek_snapshot(payload.data(), payload.size());
      decode_snapshot(header_, payload.data(), payload.size());
    } catch (const StreamError& err) {
      warnings_.push_back(where + "frame " + std::to_string(entries_.size()) + " is corrupt (" + err.what() + ")" + kept);
      return;
    } catch (const PayloadError& err) {
      warnings_.push_back(where + "frame " + std::to_string(entries_.size()) + " is corrupt (payload byte " +
                          std::to_string(err.position()) + ": " + err.what() + ")" + kept);
      return;
    }
    entry.offset = off;
    entry.size = e.size;
    entries_.push_back(entry);
    scan_end_ = off + e.size;
  }
}

std::size_t StateStreamReader::refresh() {
  if (indexed_) return 0;
  const std::size_t before = entries_.size();
  stat_size();
  warnings_.clear();
  // Closed since? Then the footer is there and the index holds every frame.
  std::vector<FrameEntry> kept = entries_;
  if (load_index()) {
    if (entries_.size() < kept.size()) entries_ = kept;  // cannot shrink
    return entries_.size() - before;
  }
  warnings_.clear();
  scan();
  return entries_.size() - before;
}

StreamFrame StateStreamReader::read(std::size_t k) {
  if (k >= entries_.size()) throw std::out_of_range("frame " + std::to_string(k) + " of " + std::to_string(entries_.size()));
  const FrameEntry& e = entries_[k];
  const auto bytes = read_bytes(e.offset, e.size);
  if (bytes.size() != e.size) throw StreamError(e.offset, "frame " + std::to_string(k) + " is cut off");
  std::vector<std::uint8_t> payload;
  try {
    payload = decompress(e.offset, bytes);
    StreamFrame f = decode_snapshot(header_, payload.data(), payload.size());
    if (f.index != k) throw PayloadError(4, "frame number " + std::to_string(f.index) + " where frame " + std::to_string(k) + " belongs");
    return f;
  } catch (const StreamError& err) {
    throw StreamError(e.offset, "frame " + std::to_string(k) + " is corrupt: " + err.what());
  } catch (const PayloadError& err) {
    throw StreamError(e.offset, "frame " + std::to_string(k) + " is corrupt (payload byte " + std::to_string(err.position()) + "): " + err.what());
  }
}

StreamFrame StateStreamReader::read_beads(std::size_t k) {
  if (k >= entries_.size()) throw std::out_of_range("frame " + std::to_string(k) + " of " + std::to_string(entries_.size()));
  const FrameEntry& e = entries_[k];
  const auto bytes = read_bytes(e.offset, e.size);
  const std::size_t want = snapshot_bead_prefix_size(header_.bead_count);
  std::vector<std::uint8_t> out(want);
  ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
  ZSTD_inBuffer in{bytes.data(), bytes.size(), 0};
  ZSTD_outBuffer ob{out.data(), out.size(), 0};
  while (ob.pos < ob.size) {
    const std::size_t r = ZSTD_decompressStream(dctx_, &ob, &in);
    if (ZSTD_isError(r)) throw StreamError(e.offset, "frame " + std::to_string(k) + " is corrupt: zstd: " + ZSTD_getErrorName(r));
    if (r == 0 || (in.pos == in.size && ob.pos < ob.size)) break;
  }
  ZSTD_DCtx_reset(dctx_, ZSTD_reset_session_only);
  if (ob.pos < want) throw StreamError(e.offset, "frame " + std::to_string(k) + " is shorter than its bead state");
  try {
    return decode_snapshot(header_, out.data(), out.size(), true);
  } catch (const PayloadError& err) {
    throw StreamError(e.offset, "frame " + std::to_string(k) + " is corrupt (payload byte " + std::to_string(err.position()) + "): " + err.what());
  }
}

std::optional<std::size_t> StateStreamReader::frame_at_time(double time) const {
  if (entries_.empty() || !std::isfinite(time)) return std::nullopt;
  const double tol = 1e-9 * std::max(1.0, std::fabs(time));
  std::size_t lo = 0, hi = entries_.size();  // first entry with t > time + tol
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (entries_[mid].t > time + tol)
      hi = mid;
    else
      lo = mid + 1;
  }
  if (lo == 0) return std::nullopt;
  return lo - 1;
}

}  // namespace magchain::stream
