// `magchain live STREAM [--frame K] [--fps F] [--paused] [--lossless] [--no-panel] [view
// options]`: a
// recorded state stream played back in a web browser (app/live/playback_session), with the
// playback panel (app/live/playback_panel): play / pause, a seek slider over the frames,
// one frame back and forward, the speed and the look. The frames are the ones
// `play --out` renders (the stream's [render] section, then --set render.*, then the view
// options). No engine runs and nothing is written. A stream still being written is
// followed. Ctrl-C (SIGINT) or SIGTERM ends it (exit 0); a stream the reader refuses, or a
// frame of a closed stream that does not read back, is bad input (exit 2), named as
// `play` names it.
#include <fmt/core.h>

#include <atomic>
#include <cstdio>
#include <functional>

#include "app/commands/commands.hpp"
#include "app/live/live_page.hpp"
#include "app/live/live_routes.hpp"
#include "app/live/live_serving.hpp"
#include "app/live/live_session.hpp"
#include "app/live/playback_session.hpp"
#include "app/play/stream_view.hpp"
#include "app/resume/checkpoint_file.hpp"
#include "app/resume/simulation_source.hpp"
#include "app/serve/guarded_http_server.hpp"
#include "engine/io/stream_format.hpp"

namespace magchain {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

bool is_stream_source(const std::string& path) {
  if (ends_with(path, ".mcs")) return true;  // a damaged one gets the reader's message
  return !is_checkpoint_file(path) && starts_as_stream(path);
}

int cmd_live_playback(const LiveOptions& o) {
  // What a playback has no use for is refused rather than ignored.
  if (!o.out.empty()) {
    fmt::print(stderr,
               "error: --out: a playback of {} writes nothing (--continue continues its run into "
               "a folder)\n",
               o.source);
    return kExitBadInput;
  }
  if (o.frame_steps > 0) {
    fmt::print(stderr, "error: --frame-steps: a playback runs no engine (--continue does)\n");
    return kExitBadInput;
  }
  const std::atomic<bool> never{false};
  std::unique_ptr<stream::StateStreamReader> reader;
  try {
    reader = open_stream(o.source, false, 0, never);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  stream::StateStreamReader& r = *reader;
  for (const auto& w : r.warnings()) fmt::print(stderr, "warning: {}: {}\n", o.source, w);
  Scenario sc;
  if (!stream_render_scenario_or_say(r.header(), o.source, o, o.overrides, sc))
    return kExitBadInput;
  if (r.frames() == 0 && (r.indexed() || !r.writer_alive())) {
    fmt::print(stderr, "error: {}: no frame to play\n", o.source);
    return kExitBadInput;
  }
  if (o.start_frame > 0 && (r.indexed() || !r.writer_alive()) &&
      o.start_frame >= static_cast<std::int64_t>(r.frames())) {
    fmt::print(stderr, "error: --frame {}: the stream has {} frames (0..{})\n", o.start_frame,
               r.frames(), r.frames() - 1);
    return kExitBadInput;
  }
  GuardedHttpServer server;
  const int port = server.bind_and_listen_or_say(o.host, o.port);
  if (port <= 0) return kExitBadInput;
  LiveFrames frames;
  LiveInputQueue input;
  LiveSeat seat;
  Doorbell bell;
  const RenderSettings& look = sc.render;
  LiveEndpoints endpoints{frames,
                          input,
                          seat,
                          bell,
                          look.width,
                          look.height,
                          live_page(sc.params.name + " (playback)")};
  endpoints.lossless = o.lossless;
  add_live_routes(server, endpoints);

  return serve_live_session(
      server, frames, [&](const std::atomic<bool>& stop, const std::function<void()>& listen) {
        PlaybackSession session(
            r, sc.render, stream_frame_info(r.header()), frames, input, bell,
            PlaybackConfig{o.source, o.playback_fps > 0 ? o.playback_fps : 10.0, o.paused,
                           !o.no_panel, o.lossless, o.jpeg_quality, o.start_frame});
        listen();
        fmt::print("live: http://{}:{}/ plays back {} ({} frames{}, {} x {} px); Ctrl-C ends it\n",
                   o.host, port, o.source, r.frames(), r.indexed() ? "" : " so far", look.width,
                   look.height);
        std::fflush(stdout);
        return session.run(stop);
      });
}

}  // namespace magchain
