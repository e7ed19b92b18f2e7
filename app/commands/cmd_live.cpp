// `magchain live SCENARIO|CHECKPOINT|STREAM --continue [--host 127.0.0.1] [--port 8080]
// [--size WxH] [--out DIR]`: the engine runs and a web browser shows its frames with a Dear
// ImGui control panel (app/live/). (A STREAM without --continue is played back:
// cmd_live_playback.cpp.) The run is recorded as `run` records it (app/record/: series, state
// stream with checkpoints), plus DIR/commands.txt (`magchain step`'s language) and DIR/final.mcp.
// Ctrl-C (SIGINT) or SIGTERM ends it normally (exit 0); a port that cannot be listened on
// is bad input (exit 2).
#include <fmt/core.h>
#include <sys/socket.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/live/live_page.hpp"
#include "app/live/live_routes.hpp"
#include "app/live/live_serving.hpp"
#include "app/live/live_session.hpp"
#include "app/record/run_recorder.hpp"
#include "app/resume/simulation_source.hpp"
#include "app/run/run_plan.hpp"
#include "app/scenario/view_overrides.hpp"
#include "app/serve/guarded_http_server.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

// A word of a shell command line, quoted when it needs it.
std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=+,:") == std::string::npos)
    return s;
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

int cmd_live(const LiveOptions& o) {
  // A stream is played back unless --continue asks for its run to go on.
  if (!o.continue_run && is_stream_source(o.source)) return cmd_live_playback(o);
  if (o.continue_run && !is_stream_source(o.source)) {
    fmt::print(stderr,
               "error: --continue: {} is not a state stream (a checkpoint or scenario "
               "continues or starts without it)\n",
               o.source);
    return kExitBadInput;
  }
  if (o.start_frame > 0 || o.playback_fps > 0) {
    fmt::print(stderr, "error: {}: only a STREAM's playback has frames to show\n",
               o.start_frame > 0 ? "--frame" : "--fps");
    return kExitBadInput;
  }
  RunOptions ro;
  static_cast<ViewOptions&>(ro) = o;
  ro.out = o.out;
  ro.overrides = o.overrides;
  ro.no_frames = true;  // the session records its own clip (the panel's checkbox)
  ro.quiet = true;
  ro.drop_frames = true;  // the stream never blocks the engine on a slow disk
  if (is_saved_state(o.source))
    ro.resume = o.source;
  else
    ro.scenario = o.source;
  RunPlan plan;
  try {
    plan_run(ro, plan);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages())
      fmt::print(stderr, "error: {}\n", name_view_option(m, o, o.overrides));
    return kExitBadInput;
  } catch (const ParamException& e) {
    fmt::print(stderr, "error: {}\n", param_error_message(plan.sc.source, o.overrides, e));
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  // The HTTP server first: a port in use is found before anything is written.
  GuardedHttpServer server;
  const int port = server.bind_and_listen_or_say(o.host, o.port);
  if (port <= 0) return kExitBadInput;
  RunRecorder recorder(plan, RecorderOptions{true, true, nullptr, nullptr});
  if (const int code = recorder.open_stream(); code != kExitOk) return code;
  try {
    recorder.open_series();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  // `magchain step` reproduces the session from the same start with the same overrides.
  std::string replay = "magchain step " + shell_word(o.source);
  for (const auto& v : render_overrides(ro)) replay += " --set " + shell_word(v);
  for (const auto& v : o.overrides) replay += " --set " + shell_word(v);

  LiveFrames frames;
  LiveInputQueue input;
  LiveSeat seat;
  Doorbell bell;
  const RenderSettings& look = plan.sc.render;
  LiveEndpoints endpoints{
      frames, input, seat, bell, look.width, look.height, live_page(plan.sc.params.name)};
  endpoints.lossless = o.lossless;
  add_live_routes(server, endpoints);

  const int code = serve_live_session(
      server, frames, [&](const std::atomic<bool>& stop, const std::function<void()>& listen) {
        LiveSession session(
            plan, recorder, frames, input, bell,
            LiveConfig{o.samples_per_frame, o.frame_steps, o.max_fps, o.paused, o.jpeg_quality,
                       replay, !o.no_panel, o.lossless});
        listen();
        fmt::print("live: http://{}:{}/ controls {} ({} x {} px); output in {}; Ctrl-C ends it\n",
                   o.host, port, plan.sc.params.name, look.width, look.height, plan.dir);
        std::fflush(stdout);
        return session.run(stop);
      });
  if (code == kExitOk) fmt::print("live: ended; {}/commands.txt replays it\n", plan.dir);
  return code;
}

}  // namespace magchain
