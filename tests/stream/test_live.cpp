// `magchain live`: a real child process driven over HTTP the way the page drives it (input
// batches in frame pixels, aimed at the rectangles /ui.json takes from ImGui). One
// controller, the others refused; bad events dropped and counted; Step sample advances
// exactly one sample; the command log fed to `magchain step` reproduces the session's last
// state bit for bit; a taken port is exit 2; clients that vanish mid-frame or reconnect a
// hundred times leave it serving; a flood of refused and malformed batches leaves the
// engine stepping and the recording whole. (The browser itself:
// tests/browser/test_live_browser.py.)
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "tests/support/files.hpp"
#include "tests/support/live_client.hpp"
#include "tests/support/program.hpp"
#include "tests/support/served_program.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

// `magchain live` in a folder of its own.
class Live : public magchain::test::ServedProgram {
 protected:
  Live() : ServedProgram("live") {}
};

namespace {

using magchain::test::slurp;

const auto run_shell = magchain::test::shell_exit_code;

json get_json(httplib::Client& c, const std::string& path) {
  auto r = c.Get(path.c_str());
  if (!r || r->status != 200) return json();
  return json::parse(r->body, nullptr, false);
}

// The controller's token: /ui.json asked with it keeps the seat (it is held while seen).
std::string g_token;

// /ui.json once `ok` holds (or the last answer after `seconds`).
json ui_when(httplib::Client& c, const std::function<bool(const json&)>& ok, double seconds = 15) {
  json ui;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    ui = get_json(c, "/ui.json?token=" + g_token);
    if (ui.is_object() && ui.contains("widgets") && ok(ui)) return ui;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ui;
}

using magchain::live_client::pointer;
using magchain::live_client::send;
using magchain::live_client::widget;

// A click at the centre of a widget: move there, press, release (as the page sends them).
int click(httplib::Client& c, const std::string& token, const json& w) {
  const double x = 0.5 * (w["x0"].get<double>() + w["frame_x1"].get<double>());
  const double y = 0.5 * (w["y0"].get<double>() + w["y1"].get<double>());
  return send(c, token,
              "[" + std::string(R"({"t":"move","x":)") + std::to_string(x) + R"(,"y":)" +
                  std::to_string(y) + "}," + pointer("down", x, y) + "," + pointer("up", x, y) +
                  "]");
}

std::int64_t step_of(const json& ui) { return ui["engine"]["step"].get<std::int64_t>(); }

// The first client's /hello: the control token, kept for ui_when.
std::string take_control(httplib::Client& c) {
  g_token = get_json(c, "/hello")["token"];
  return g_token;
}

}  // namespace

TEST_F(Live, OneClientControlsTheOthersAreRefusedAndBadEventsAreCounted) {
  const int port = start("quick --paused --size 640x360 --out out");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  const json a = get_json(c, "/hello"), b = get_json(c, "/hello");
  ASSERT_TRUE(a["control"].get<bool>());
  EXPECT_FALSE(b["control"].get<bool>());
  EXPECT_TRUE(b["token"].is_null());
  const std::string token = a["token"];
  g_token = token;
  EXPECT_EQ(send(c, "", R"([{"t":"move","x":1,"y":1}])"), 403);
  EXPECT_EQ(send(c, "0123456789abcdef0001", R"([{"t":"move","x":1,"y":1}])"), 403);
  EXPECT_EQ(send(c, token, "[{\"t\":\"move\",\"x\":1"), 200);  // malformed
  EXPECT_EQ(send(c, token, R"([{"t":"move","x":640,"y":10},{"t":"move","x":5,"y":-1}])"), 200);
  EXPECT_EQ(send(c, token, R"([{"t":"key","k":"F12","down":true},{"t":"move","x":3,"y":3}])"), 200);
  const json ui = ui_when(c, [](const json& u) { return u["input"]["accepted"] == 1; });
  EXPECT_EQ(ui["input"]["refused"], 2);
  EXPECT_EQ(ui["input"]["malformed"], 1);
  EXPECT_EQ(ui["input"]["out_of_frame"], 2);
  EXPECT_EQ(ui["input"]["unknown_key"], 1);
  EXPECT_EQ(ui["clients"], 2);
  // A flood: 20 batches of 100 events; the batch limit and the queue keep it bounded.
  std::string big = "[";
  for (int i = 0; i < 100; ++i) big += std::string(i ? "," : "") + R"({"t":"move","x":9,"y":9})";
  big += "]";
  for (int i = 0; i < 20; ++i) EXPECT_EQ(send(c, token, big), 200);
  const json after =
      ui_when(c, [](const json& u) { return u["input"]["flood"].get<int>() >= 20 * 36; });
  EXPECT_GE(after["input"]["flood"].get<int>(), 20 * 36);
  // A query beyond cpp-httplib's URI limit (8 kB) is refused before it is parsed.
  EXPECT_EQ(send(c, token, big + big), 414);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
}

TEST_F(Live, StepSampleIsOneSampleAndTheCommandLogReplaysTheSessionBitForBit) {
  const int port = start("quick --paused --size 640x360 --out out --set field.omega_ratio=0.8");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  const std::string token = take_control(c);
  json ui = ui_when(c, [](const json& u) { return !widget(u, "step_sample").is_null(); });
  const std::int64_t every = ui["engine"]["sample_every"], s0 = step_of(ui);
  ASSERT_TRUE(ui["engine"]["paused"].get<bool>());
  const std::int64_t frames0 = ui["frames_rendered"];
  ASSERT_EQ(click(c, token, widget(ui, "step_sample")), 200);
  ui = ui_when(c,
               [&](const json& u) { return step_of(u) != s0 && !u["engine"]["busy"].get<bool>(); });
  EXPECT_EQ(step_of(ui), s0 + every);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // paused: no more steps
  const json idle = get_json(c, "/ui.json");
  EXPECT_EQ(step_of(idle), s0 + every);
  // Paused and idle, frames are made only for input and the engine's step: a handful.
  EXPECT_LT(idle["frames_rendered"].get<std::int64_t>() - frames0, 10);
  // The slider: press at 0.8 of its track, release: omega/w_c becomes the slider's value.
  const json w = widget(ui, "omega_ratio");
  const double x =
      w["x0"].get<double>() + 0.8 * (w["frame_x1"].get<double>() - w["x0"].get<double>());
  const double y = 0.5 * (w["y0"].get<double>() + w["y1"].get<double>());
  ASSERT_EQ(send(c, token, "[" + pointer("move", x, y) + "," + pointer("down", x, y) + "]"), 200);
  ASSERT_EQ(send(c, token, "[" + pointer("up", x, y) + "]"), 200);
  ui = ui_when(c, [](const json& u) { return u["engine"]["omega_ratio"].get<double>() > 1.5; });
  const double ratio = widget(ui, "omega_ratio")["value"];
  EXPECT_GT(ratio, 2.0);
  EXPECT_NEAR(ui["engine"]["omega_ratio"].get<double>(), ratio, 1e-12 * ratio);
  ASSERT_EQ(click(c, token, widget(ui, "step_frame")), 200);
  ui_when(c, [&](const json& u) {
    return step_of(u) == s0 + 2 * every && !u["engine"]["busy"].get<bool>();
  });
  ASSERT_EQ(click(c, token, widget(ui, "save")), 200);
  ui = ui_when(
      c, [](const json& u) { return u["message"].get<std::string>().rfind("saved ", 0) == 0; });
  ASSERT_EQ(step_of(ui), s0 + 2 * every);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");

  // The log, fed to `magchain step` from the same start, ends in the same state.
  const std::string log = slurp(dir_ / "out/commands.txt");
  EXPECT_NE(log.find("step " + std::to_string(every) + "\n"), std::string::npos) << log;
  EXPECT_NE(log.find("set omega_ratio "), std::string::npos) << log;
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(log, r, std::regex("#   (magchain step [^\n]*) < commands.txt"));
    return r;
  }();
  ASSERT_EQ(m.size(), 2u) << log;
  std::string replay = m[1].str();
  replay.replace(0, 8, "'" MAGCHAIN_BIN "'");
  ASSERT_EQ(
      run_shell("cd '" + dir_.string() + "' && (cat out/commands.txt; echo 'save replay.mcp') | " +
                replay + " -q >replay.out 2>replay.err"),
      0)
      << slurp(dir_ / "replay.err");
  const std::string a = slurp(dir_ / "out/final.mcp"), b = slurp(dir_ / "replay.mcp");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "final.mcp and the replay's checkpoint differ";
  // The checkpoint saved from the panel is the state at that step, and a run resumes it.
  EXPECT_TRUE(fs::exists(dir_ / ("out/checkpoint_" +
                                 std::string(9 - std::to_string(s0 + 2 * every).size(), '0') +
                                 std::to_string(s0 + 2 * every) + ".mcp")));
  EXPECT_TRUE(fs::exists(dir_ / "out/run.mcs"));
  EXPECT_TRUE(fs::exists(dir_ / "out/series.csv"));
  const json summary = json::parse(slurp(dir_ / "out/summary.json"), nullptr, false);
  EXPECT_EQ(summary["live"]["events_dropped"]["refused"], 0);
}

TEST_F(Live, ATakenPortIsExit2AndVanishingOrReconnectingClientsLeaveItRunning) {
  const int port = start("quick --size 320x180 --out out --set time.rotations=100");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  expect_the_taken_port_refused(port, "quick --out other");
  EXPECT_FALSE(fs::exists(dir_ / "other/commands.txt"));
  httplib::Client c("127.0.0.1", port);
  const std::int64_t s0 = step_of(ui_when(c, [](const json&) { return true; }));
  // Clients that ask for a frame and close the connection before (or while) it comes.
  for (int i = 0; i < 20; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    const std::string req = "GET /frame.jpg?after=0 HTTP/1.1\r\nHost: x\r\n\r\n";
    ASSERT_EQ(::send(fd, req.data(), req.size(), MSG_NOSIGNAL), static_cast<ssize_t>(req.size()));
    char buf[512];
    if (i % 2) (void)::recv(fd, buf, sizeof buf, 0);  // half of them read a first piece
    ::close(fd);
  }
  // A hundred reconnects in a row, each taking a whole frame.
  for (int i = 0; i < 100; ++i) {
    httplib::Client k("127.0.0.1", port);
    auto r = k.Get("/frame.jpg?after=0");
    ASSERT_TRUE(r) << "reconnect " << i;
    ASSERT_EQ(r->status, 200);
    ASSERT_GT(r->body.size(), 100u);
  }
  const json ui = ui_when(c, [&](const json& u) { return step_of(u) > s0; });
  EXPECT_GT(step_of(ui), s0);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
  EXPECT_TRUE(fs::exists(dir_ / "out/final.mcp"));
}

// The engine keeps its pace under a flood: a viewer sends batches it may not send and the
// controller malformed and oversized ones, without a pause, while the engine's step count
// is watched. Counts, not times: the step count grows three times, each after the flood
// has sent 20 more refused batches; every batch is counted where it belongs; the session
// ends with its recording whole (the stream's index, the final checkpoint, the summary).
TEST_F(Live, AFloodOfRefusedAndMalformedBatchesLeavesTheEngineSteppingAndTheRecordingWhole) {
  const int port = start("quick --size 320x180 --out out --set time.rotations=100");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  const std::string token = take_control(c);
  ASSERT_FALSE(get_json(c, "/hello")["control"].get<bool>());  // the flooding viewer
  std::string big = "[";
  for (int i = 0; i < 100; ++i) big += std::string(i ? "," : "") + R"({"t":"move","x":9,"y":9})";
  big += "]";
  std::atomic<bool> done{false};
  std::atomic<int> refused{0}, malformed{0}, bigs{0}, unexpected{0};
  std::thread flood([&] {
    httplib::Client v("127.0.0.1", port), k("127.0.0.1", port);
    while (!done) {
      ++(send(v, "", R"([{"t":"down","b":0,"x":5,"y":5}])") == 403 ? refused : unexpected);
      ++(send(k, token, R"([{"t":"move","x":)") == 200 ? malformed : unexpected);
      ++(send(k, token, big) == 200 ? bigs : unexpected);
    }
  });
  std::int64_t s = step_of(ui_when(c, [](const json&) { return true; }));
  for (int i = 0; i < 3; ++i) {
    const int r0 = refused;
    for (int w = 0; w < 600 && refused < r0 + 20; ++w)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_GE(refused.load(), r0 + 20) << "the flood stalled";
    const json ui = ui_when(
        c, [&](const json& u) { return step_of(u) > s; }, 30);
    ASSERT_TRUE(ui.is_object());
    EXPECT_GT(step_of(ui), s) << "the engine stopped stepping during the flood (" << i << ")";
    s = step_of(ui);
  }
  done = true;
  flood.join();
  EXPECT_EQ(unexpected.load(), 0);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");

  const json summary = json::parse(slurp(dir_ / "out/summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object());
  const json& live = summary["live"];
  EXPECT_EQ(live["events_dropped"]["refused"].get<int>(), refused.load());
  EXPECT_EQ(live["events_dropped"]["malformed"].get<int>(), malformed.load());
  // Each big batch's 100 valid events: taken, or dropped as flood (past the batch limit,
  // or finding the queue full).
  EXPECT_EQ(live["events_accepted"].get<std::int64_t>() +
                live["events_dropped"]["flood"].get<std::int64_t>(),
            100 * static_cast<std::int64_t>(bigs.load()));
  EXPECT_EQ(live["events_dropped"]["out_of_frame"], 0);
  EXPECT_TRUE(fs::exists(dir_ / "out/final.mcp"));
  ASSERT_EQ(
      run_shell("cd '" + dir_.string() +
                "' && '" MAGCHAIN_BIN "' play out/run.mcs --info --json >info.json 2>info.err"),
      0)
      << slurp(dir_ / "info.err");
  const json info = json::parse(slurp(dir_ / "info.json"), nullptr, false);
  ASSERT_TRUE(info.is_object());
  EXPECT_EQ(info["indexed"], true);
  ASSERT_FALSE(info["frames"].empty());
  for (std::size_t i = 1; i < info["frames"].size(); ++i)
    EXPECT_GT(info["frames"][i]["step"].get<std::int64_t>(),
              info["frames"][i - 1]["step"].get<std::int64_t>());
}
