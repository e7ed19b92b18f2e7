// libFuzzer harness: the state stream reader (engine/io/state_stream_reader.cpp) on any
// bytes as a stream file: its header, the index and footer (or the scan of a stream cut
// short), a seek by time, and the decoding of frames (whole and beads only) as `play`
// and `serve` do. The bytes are written to a file of this process (the reader reads a
// path, as the program does). A refusal (std::runtime_error naming a byte offset) is the
// expected answer; anything else (another exception, a crash, a sanitizer report, an
// allocation beyond libFuzzer's limit) is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "engine/io/state_stream_reader.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace {

void exercise(const std::string& path) {
  magchain::stream::StateStreamReader r(path);
  const std::size_t n = r.frames();
  // The first frames, the last, and the one nearest the middle of the times.
  for (std::size_t k = 0; k < n && k < 3; ++k) {
    (void)r.read(k);
    (void)r.read_beads(k);
  }
  if (n > 3) (void)r.read(n - 1);
  if (n > 0) {
    const double t = r.entries().front().t;
    if (std::isfinite(t))
      if (const auto k = r.frame_at_time(t + 0.5)) (void)r.read_beads(*k);
  }
  (void)r.refresh();
  (void)r.writer_alive();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = magchain::fuzz::write_scratch("stream", ".mcs", data, size);
  if (path.empty()) return 0;
  try {
    exercise(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
