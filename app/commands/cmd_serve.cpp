// `magchain serve STREAM [--host 127.0.0.1] [--port 8080]`: a live view of a run in a web
// browser, for a machine without a display (reach it through an SSH tunnel). It follows
// the state stream as `play --follow` does and renders its newest frame, with the same
// look options as `play`; an HTTP server (app/serve/: cpp-httplib behind a guarded
// connection loop) answers the page, /frame.png and /status.json (live_view_routes.hpp)
// until Ctrl-C (SIGINT) or SIGTERM, which end it normally (exit 0).
#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/play/stream_view.hpp"
#include "app/serve/guarded_http_server.hpp"
#include "app/serve/live_view_routes.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace magchain {

namespace {

std::atomic<bool> g_serve_stop{false};
extern "C" void on_serve_signal(int) { g_serve_stop = true; }

// Renders the newest frame of the stream when it has grown; the theta(t) plot gets every
// frame before it (their bead part only), as in `play`.
struct FrameServer {
  stream::StateStreamReader& r;
  Renderer& renderer;
  const FrameInfo& base;
  Newest& newest;
  const std::string& stream;
  std::size_t history_next = 0, rendered = 0;
  std::int64_t shown = -1;
  bool reported_error = false;

  void show_newest() {
    if (!r.indexed()) r.refresh();
    const std::int64_t k = static_cast<std::int64_t>(r.frames()) - 1;
    if (k <= shown) {
      std::lock_guard<std::mutex> lock(newest.m);
      newest.status["indexed"] = r.indexed();
      newest.status["writer_gone"] = !r.indexed() && !r.writer_alive();
      return;
    }
    try {
      render(k);
    } catch (const std::exception& e) {
      if (!reported_error)
        fmt::print(stderr, "warning: {}: frame {}: {}; showing the frame before it\n", stream, k,
                   e.what());
      reported_error = true;
      shown = k;  // not tried again; a later frame is
    }
  }

  void render(std::int64_t k) {
    for (; history_next < static_cast<std::size_t>(k); ++history_next) {
      const Snapshot bs = r.read_beads(history_next).snapshot;
      renderer.add_history(bs.t, frame_geometry(bs, base).central_angle);
    }
    const stream::StreamFrame f = r.read(static_cast<std::size_t>(k));
    const ChainGeometry g = frame_geometry(f.snapshot, base);
    renderer.add_history(f.snapshot.t, g.central_angle);
    history_next = static_cast<std::size_t>(k) + 1;
    FrameInfo info = base;
    info.central_angle = g.central_angle;
    info.fragments = g.fragments;
    const std::vector<std::uint8_t> png = encode_png(renderer.render(f.snapshot, info));
    std::lock_guard<std::mutex> lock(newest.m);
    newest.png.assign(png.begin(), png.end());
    newest.status = {{"stream", stream},
                     {"frame", k},
                     {"frames", r.frames()},
                     {"t", f.snapshot.t},
                     {"step", f.snapshot.step},
                     {"indexed", r.indexed()},
                     {"writer_gone", !r.indexed() && !r.writer_alive()}};
    shown = k;
    ++rendered;
  }
};

}  // namespace

int cmd_serve(const ServeOptions& o) {
  g_serve_stop = false;
  auto previous_int = std::signal(SIGINT, on_serve_signal);
  auto previous_term = std::signal(SIGTERM, on_serve_signal);
  struct Restore {
    void (*i)(int);
    void (*t)(int);
    ~Restore() {
      std::signal(SIGINT, i);
      std::signal(SIGTERM, t);
    }
  } restore{previous_int, previous_term};

  // The stream, waited for as `play --follow` does (the run may not have started it yet).
  std::unique_ptr<stream::StateStreamReader> reader;
  try {
    reader = open_stream(o.stream, true, o.timeout, g_serve_stop);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  stream::StateStreamReader& r = *reader;
  for (const auto& w : r.warnings()) fmt::print(stderr, "warning: {}: {}\n", o.stream, w);
  Scenario sc;
  if (!stream_render_scenario_or_say(r.header(), o.stream, o, o.overrides, sc)) return kExitBadInput;
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = std::make_unique<Renderer>(sc.render);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: the renderer does not start: {}\n", e.what());
    return kExitFailure;
  }
  const FrameInfo base = stream_frame_info(r.header());

  Newest newest;
  newest.status = {
      {"stream", o.stream}, {"frame", -1}, {"frames", r.frames()}, {"indexed", r.indexed()}};
  // (slow, idle and malformed clients: app/serve/guarded_http_server.hpp)
  GuardedHttpServer server;
  add_live_view_routes(server, newest, live_view_page(o.stream));
  const int port = server.bind_and_listen_or_say(o.host, o.port);
  if (port <= 0) return kExitBadInput;
  fmt::print("serve: http://{}:{}/ shows the newest frame of {} (Ctrl-C stops)\n", o.host, port,
             o.stream);
  std::fflush(stdout);
  std::thread http([&] { server.listen_after_bind(); });

  // Render the newest frame whenever the stream has grown.
  FrameServer frames{r, *renderer, base, newest, o.stream};
  while (!g_serve_stop) {
    frames.show_newest();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  server.stop();
  http.join();
  fmt::print("serve: stopped; {} frame{} rendered\n", frames.rendered,
             frames.rendered == 1 ? "" : "s");
  return kExitOk;
}

}  // namespace magchain
