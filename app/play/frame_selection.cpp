#include "app/play/frame_selection.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace magchain {

namespace {

bool have_frame(const PlayOptions& o) { return o.frame >= 0; }
bool have_time(const PlayOptions& o) { return !std::isnan(o.time); }
bool have_range(const PlayOptions& o) {
  return o.from >= 0 || o.to >= 0 || !std::isnan(o.from_time) || !std::isnan(o.to_time);
}

}  // namespace

bool selects_frames(const PlayOptions& o) { return have_frame(o) || have_range(o); }

std::string play_option_error(const PlayOptions& o) {
  const bool frame = have_frame(o), time = have_time(o), range = have_range(o);
  if (int(frame) + int(time) + int(range) > 1)
    return "--frame, --time and --from/--to/--from-time/--to-time select frames in different ways: "
           "give one";
  // Options that would be ignored: a selection without anything to do with the frames, a
  // look without frames to render.
  const bool have_look = !o.size.empty() || !o.view.empty() || !o.colormap.empty() ||
                         !std::isnan(o.slab) || !std::isnan(o.color_max) || o.whole_box ||
                         o.no_overlay || !o.overrides.empty();
  if ((frame || time || range) && o.out.empty() && o.vtk.empty() && !o.follow)
    return "--frame, --time and --from/--to select the frames to render (--out DIR) or export "
           "(--vtk DIR); without either, play prints the header and the whole index (--info)";
  if (have_look && o.out.empty())
    return "--size, --view, --colormap, --slab, --color-max, --whole-box, --no-overlay and --set "
           "change how frames are rendered: give --out DIR";
  if (time && o.follow)
    return "--time needs the whole stream; with --follow use --from-time/--to-time";
  return "";
}

int select_frames(const PlayOptions& o, const stream::StateStreamReader& r, Selection& sel) {
  auto frame_range_error = [&](const std::string& what) {
    fmt::print(stderr, "error: {}: the stream has {} frames{}\n", what, r.frames(),
               r.frames() ? fmt::format(" (0..{}, t = {:.6g} .. {:.6g})", r.frames() - 1,
                                        r.entries().front().t, r.entries().back().t)
                          : "");
    return kExitBadInput;
  };
  if (have_frame(o)) {
    if (!o.follow && static_cast<std::size_t>(o.frame) >= r.frames())
      return frame_range_error(fmt::format("--frame {}", o.frame));
    sel.first = sel.last = o.frame;
  } else if (have_time(o)) {
    const auto k = r.frame_at_time(o.time);
    if (!k) return frame_range_error(fmt::format("--time {:g}: before the first frame", o.time));
    sel.first = sel.last = static_cast<std::int64_t>(*k);
  } else if (have_range(o)) {
    if (o.from >= 0) sel.first = o.from;
    if (o.to >= 0) sel.last = o.to;
    if (!std::isnan(o.from_time))
      sel.t_first = o.from_time - 1e-9 * std::max(1.0, std::fabs(o.from_time));
    if (!std::isnan(o.to_time)) sel.t_last = o.to_time + 1e-9 * std::max(1.0, std::fabs(o.to_time));
    if (sel.first > sel.last || sel.t_first > sel.t_last) {
      fmt::print(stderr, "error: --from/--to: an empty range\n");
      return kExitBadInput;
    }
    if (!o.follow && static_cast<std::size_t>(sel.first) >= r.frames())
      return frame_range_error(fmt::format("--from {}", sel.first));
    if (!o.follow && o.to >= 0 && static_cast<std::size_t>(o.to) >= r.frames())
      fmt::print(stderr,
                 "note: --to {} is past the stream's last frame, {}: the range ends there\n", o.to,
                 r.frames() - 1);
  }
  return kExitOk;
}

}  // namespace magchain
