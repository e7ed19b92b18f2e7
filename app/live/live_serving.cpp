#include "app/live/live_serving.hpp"

#include <fmt/core.h>

#include <csignal>
#include <exception>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/live/live_frames.hpp"
#include "app/serve/guarded_http_server.hpp"

namespace magchain {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }
}  // namespace

int serve_live_session(GuardedHttpServer& server, LiveFrames& frames,
                       const ServedSession& session) {
  g_stop = false;
  auto previous_int = std::signal(SIGINT, on_stop_signal);
  auto previous_term = std::signal(SIGTERM, on_stop_signal);
  int code = kExitOk;
  std::thread http;
  try {
    code = session(g_stop, [&] { http = std::thread([&] { server.listen_after_bind(); }); });
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    code = kExitFailure;
  }
  frames.close();
  server.stop();
  if (http.joinable()) http.join();
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  return code;
}

}  // namespace magchain
