// libFuzzer harness: the input path of `magchain live` (app/live/). The input is the value
// of e in one GET /input?token=T&e=BATCH request, raw: percent escapes and all, only the
// bytes that would end the request line (space, CR, LF) escaped by the harness. The request
// goes through the guarded server's HTTP handling (GuardedHttpServer::answer: request line,
// query split and URL-decoding), the /input route (answer_live_input: the seat's token
// check, then the batch's JSON parse and checks in LiveInputQueue) and the events it
// accepted go to the control panel (LivePanel::queue), fed to Dear ImGui over the frames
// they take (feed, NewFrame, the panel's widgets, Render). ImGui needs no renderer for
// this: a context with a built font atlas and a display size makes its draw lists. An input
// starting with '!' carries another client's token (the route refuses it). Besides a
// crash, a sanitizer report or a hang, a finding is an accepted event outside the checks
// (app/live/live_input.hpp), a queue over its bound, input that does not drain in two
// frames per event, or a panel action outside its widget's range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

// The panel (and through its render settings, Eigen) before cpp-httplib: clang 14 misreads
// Eigen's product kernels when httplib.h comes first.
// clang-format off
#include "app/live/live_panel.hpp"
#include <imgui.h>
#include "app/live/live_input_route.hpp"
#include "app/serve/guarded_http_server.hpp"
// clang-format on

namespace {

constexpr int kWidth = 800, kHeight = 600;
constexpr float kW = kWidth, kH = kHeight;

// The session's objects that outlive one input: the seat (its controller's token stays
// valid: a hold of 1e9 s), the server and the built font atlas. The queue and the panel
// are new for every input, so that each replays alone.
struct Fixture {
  magchain::LiveSeat seat{1e9, 1};
  std::string token;
  const std::string other = "0123456789abcdef0002";  // a token of the right shape, not it
  magchain::LiveInputQueue* input = nullptr;
  magchain::GuardedHttpServer server;
  ImFontAtlas atlas;

  Fixture() {
    token = seat.claim().token;
    server.Get("/input", [this](const httplib::Request& q, httplib::Response& res) {
      (void)magchain::answer_live_input(*input, seat, kWidth, kHeight, q, res);
    });
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    atlas.GetTexDataAsAlpha8(&pixels, &w, &h);  // builds the default font
  }
};

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_live_input: %s\n", what);
    std::abort();
  }
}

bool valid(const magchain::LiveEvent& e) {
  using T = magchain::LiveEvent::Type;
  switch (e.type) {
    case T::Move:
    case T::Down:
    case T::Up:
      return e.x >= 0 && e.y >= 0 && e.x < kW && e.y < kH && e.button >= 0 && e.button <= 2;
    case T::Wheel:
      return std::abs(e.dx) <= 10 && std::abs(e.dy) <= 10;
    case T::Key:
      return e.key >= 0 && static_cast<std::size_t>(e.key) < magchain::kLiveKeys.size();
    case T::Char:
      return e.codepoint >= 0x20 && e.codepoint < 0x110000;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fx;
  std::string_view batch(reinterpret_cast<const char*>(data), size);
  const bool refused = !batch.empty() && batch.front() == '!';
  if (refused) batch.remove_prefix(1);

  std::string request = "GET /input?token=" + (refused ? fx.other : fx.token) + "&e=";
  for (const char c : batch) {
    if (c == ' ')
      request += "%20";
    else if (c == '\r')
      request += "%0D";
    else if (c == '\n')
      request += "%0A";
    else
      request += c;
  }
  request += " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";

  magchain::LiveInputQueue input;
  fx.input = &input;
  const std::string answer = fx.server.answer(request);
  fx.input = nullptr;

  const magchain::InputCounts counts = input.counts();
  const std::vector<magchain::LiveEvent> events = input.take();
  check(answer.rfind(refused ? "HTTP/1.1 403" : "HTTP/1.1 200", 0) == 0 || events.empty(),
        "events were queued by a request that was not answered as the route answers");
  check(events.size() <= magchain::kQueueCapacity, "the queue holds more than kQueueCapacity");
  check(static_cast<std::int64_t>(events.size()) == counts.accepted,
        "the queue's events are not the accepted count");
  if (refused) check(events.empty(), "another client's token had its events accepted");
  for (const magchain::LiveEvent& e : events) check(valid(e), "an accepted event fails the checks");

  ImGuiContext* ctx = ImGui::CreateContext(&fx.atlas);
  ImGui::SetCurrentContext(ctx);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(kW, kH);
  io.DeltaTime = 1.0f / 30.0f;

  magchain::LivePanel panel(magchain::RenderSettings{}, 4);
  magchain::PanelState state;
  state.t_end = 10;
  state.omega_ratio = 1.2;
  const auto frame = [&] {
    panel.feed(io);
    ImGui::NewFrame();
    panel.build(state);
    ImGui::Render();
    const magchain::PanelActions a = panel.take_actions();
    if (a.omega_ratio)
      check(*a.omega_ratio >= 0 && *a.omega_ratio <= magchain::LivePanel::kMaxRatio,
            "the omega/w_c slider hands back a value outside 0..kMaxRatio");
    if (a.samples_per_frame)
      check(*a.samples_per_frame >= 1 && *a.samples_per_frame <= 50,
            "the samples/frame slider hands back a value outside 1..50");
    if (a.run_to) check(std::isfinite(*a.run_to), "Run to T hands back a time that is not finite");
    if (a.toggle_run) state.paused = !state.paused;
    for (const magchain::WidgetRect& r : panel.widgets())
      check(
          std::isfinite(r.x0) && std::isfinite(r.y0) && std::isfinite(r.x1) && std::isfinite(r.y1),
          "a widget's rectangle is not finite");
  };
  // The session has shown the panel before input comes: ImGui sizes an auto-fitting window
  // in its first frame and finds it under the pointer from the second.
  frame();
  frame();
  panel.queue(events);
  // Every event is taken within two frames (a press at a new place: the move, then the
  // press); one more frame shows the last one's effect.
  const std::size_t max_frames = 2 * events.size() + 1;
  std::size_t frames = 0;
  do {
    frame();
    ++frames;
  } while (panel.input_pending() && frames <= max_frames);
  check(!panel.input_pending(), "the panel's input does not drain in two frames per event");
  ImGui::DestroyContext(ctx);
  return 0;
}
