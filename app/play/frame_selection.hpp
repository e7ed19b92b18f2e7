// Which frames `magchain play` reads: --frame, --time, or a range (--from/--to,
// --from-time/--to-time), and the checks of the options that go with them.
#pragma once
#include <cstdint>
#include <limits>
#include <string>

#include "app/commands/commands.hpp"
#include "engine/io/state_stream_reader.hpp"

namespace magchain {

// A predicate on (frame, t) plus where to stop.
struct Selection {
  std::int64_t first = 0, last = std::numeric_limits<std::int64_t>::max();
  double t_first = -std::numeric_limits<double>::infinity(),
         t_last = std::numeric_limits<double>::infinity();
  bool wants(std::int64_t k, double t) const {
    return k >= first && k <= last && t >= t_first && t <= t_last;
  }
  bool past(std::int64_t k, double t) const { return k > last || t > t_last; }
};

// Whether the options select one frame or a range.
bool selects_frames(const PlayOptions& o);

// The options that contradict each other or would be ignored, before the stream is
// opened: the error message, or "" when they go together.
std::string play_option_error(const PlayOptions& o);

// The selection the options make of the stream; kExitOk, or kExitBadInput with the
// error printed (a frame or time outside the stream, an empty range).
int select_frames(const PlayOptions& o, const stream::StateStreamReader& r, Selection& sel);

}  // namespace magchain
