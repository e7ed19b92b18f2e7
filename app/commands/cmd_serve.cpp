// `magchain serve STREAM [--host 127.0.0.1] [--port 8080]`: a live view of a run in a web
// browser, for a machine without a display (reach it through an SSH tunnel). It follows
// the state stream as `play --follow` does and renders its newest frame, with the same
// look options as `play`; an HTTP server (cpp-httplib) answers
//   /             a page showing the newest frame, refreshed as new ones arrive
//   /frame.png    the newest frame
//   /status.json  which frame that is, the stream's frame count, whether the run is done
// until Ctrl-C (SIGINT) or SIGTERM, which end it normally (exit 0).
#include <fmt/core.h>
#include <httplib.h>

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
#include "engine/io/state_stream_reader.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace magchain {

namespace {

std::atomic<bool> g_serve_stop{false};
extern "C" void on_serve_signal(int) { g_serve_stop = true; }

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string page(const std::string& stream) {
  return "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>magchain: " +
         html_escape(stream) +
         "</title>\n<style>body{background:#111;color:#ddd;font:14px sans-serif;margin:1em}"
         "img{max-width:100%;display:block;margin-top:.5em}</style></head>\n<body><div "
         "id=\"s\">waiting for the "
         "first frame</div><img id=\"f\" alt=\"the newest frame\">\n<script>\nlet shown = -1;\n"
         "async function poll() {\n  try {\n    const s = await (await fetch('status.json', "
         "{cache: 'no-store'})).json();\n"
         "    document.getElementById('s').textContent = s.frame < 0 ? 'waiting for the first "
         "frame' :\n"
         "      `${s.stream}: frame ${s.frame} of ${s.frames}, t = ${s.t}, step ${s.step}` +\n"
         "      (s.indexed ? ' (the run is done)' : s.writer_gone ? ' (its writer is gone)' : "
         "'');\n"
         "    if (s.frame >= 0 && s.frame !== shown) { shown = s.frame; "
         "document.getElementById('f').src = 'frame.png?k=' + s.frame; }\n"
         "  } catch (e) { document.getElementById('s').textContent = 'magchain serve does not "
         "answer'; }\n"
         "  setTimeout(poll, 500);\n}\npoll();\n</script></body></html>\n";
}

// The newest rendered frame, shared with the server's threads.
struct Newest {
  std::mutex m;
  std::string png;  // bytes
  nlohmann::json status;
};

// The server's three answers: the page, the newest frame, its status.
void add_routes(httplib::Server& server, Newest& newest, const std::string& html) {
  server.Get("/", [html](const httplib::Request&, httplib::Response& res) {
    res.set_content(html, "text/html; charset=utf-8");
  });
  server.Get("/frame.png", [&newest](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(newest.m);
    res.set_header("Cache-Control", "no-store");
    if (newest.png.empty()) {
      res.status = 503;
      res.set_content("no frame yet\n", "text/plain");
      return;
    }
    res.set_content(newest.png, "image/png");
  });
  server.Get("/status.json", [&newest](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(newest.m);
    res.set_header("Cache-Control", "no-store");
    res.set_content(newest.status.dump(), "application/json");
  });
}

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
  httplib::Server server;
  // cpp-httplib's default also sets SO_REUSEPORT, with which a second server on a taken
  // port would share it silently; SO_REUSEADDR alone lets a restart reuse the port.
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  add_routes(server, newest, page(o.stream));
  const int port = o.port == 0 ? server.bind_to_any_port(o.host)
                               : (server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port <= 0) {
    fmt::print(stderr,
               "error: --host {} --port {}: cannot listen there (in use, or not an address of this "
               "machine)\n",
               o.host, o.port);
    return kExitBadInput;
  }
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
