// `magchain live STREAM`: a recorded stream played back, driven over HTTP as the page
// drives it (input batches aimed at the rectangles /ui.json takes from ImGui). Pause (the
// button or the space key) holds the frame, one frame forward and back move exactly one frame, the
// seek slider shows the frame under it (its index, t and step those of the stream's index), Play
// advances; with
// --no-panel and --lossless the PNG the page gets is the frame `play --out --frame K`
// renders, bit for bit; a stream still being written grows on the slider; --continue
// still continues the run; a damaged stream is exit 2 named as `play` names it. (The same
// in the browser: tests/browser/test_live_browser.py, the playback checks.)
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "engine/io/state_stream_reader.hpp"
#include "engine/io/state_stream_writer.hpp"
#include "render/image.hpp"
#include "tests/support/files.hpp"
#include "tests/support/live_client.hpp"
#include "tests/support/served_program.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using magchain::test::slurp;

std::string magchain_frame(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.png", k);
  return name;
}

class LivePlayback : public magchain::test::ServedProgram {
 protected:
  LivePlayback() : ServedProgram("live") {}
  // A short quick run's stream (run/run.mcs) and its frame table.
  void record(const std::string& extra = "") {
    ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1 " + extra), 0)
        << slurp(dir_ / "err.txt");
    magchain::stream::StateStreamReader r((dir_ / "run/run.mcs").string());
    entries_ = r.entries();
    ASSERT_GE(entries_.size(), 8u);
  }
  std::vector<magchain::stream::FrameEntry> entries_;
};

namespace {

std::string g_token;

json get_json(httplib::Client& c, const std::string& path) {
  auto r = c.Get(path.c_str());
  if (!r || r->status != 200) return json();
  return json::parse(r->body, nullptr, false);
}

json ui_when(httplib::Client& c, const std::function<bool(const json&)>& ok, double seconds = 20) {
  json ui;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    ui = get_json(c, "/ui.json?token=" + g_token);
    if (ui.is_object() && ui.contains("widgets") && ok(ui)) return ui;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  ADD_FAILURE() << "waited " << seconds << " s; /ui.json: " << ui.dump().substr(0, 1500);
  return ui;
}

using magchain::live_client::pointer;
using magchain::live_client::widget;

int send(httplib::Client& c, const std::string& batch) {
  return magchain::live_client::send(c, g_token, batch);
}

// Press and release at (x, y), as the page sends a click.
int press(httplib::Client& c, double x, double y) {
  return send(c, std::string(R"([{"t":"move","x":)") + std::to_string(x) + R"(,"y":)" +
                     std::to_string(y) + "}," + pointer("down", x, y) + "," + pointer("up", x, y) +
                     "]");
}

int click(httplib::Client& c, const json& w) {
  return press(c, 0.5 * (w["x0"].get<double>() + w["x1"].get<double>()),
               0.5 * (w["y0"].get<double>() + w["y1"].get<double>()));
}

std::int64_t frame_of(const json& ui) { return ui["frame"].get<std::int64_t>(); }

// The frame shown stays k for a while (nothing moves it on).
void expect_stays(httplib::Client& c, std::int64_t k) {
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(frame_of(get_json(c, "/ui.json")), k);
}

}  // namespace

TEST_F(LivePlayback, PauseHoldsStepsMoveOneFrameTheSeekSliderShowsItsFrameAndPlayAdvances) {
  record();
  const auto n = static_cast<std::int64_t>(entries_.size());
  const int port = start("run/run.mcs --paused --fps 4 --size 480x270");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  const json hello = get_json(c, "/hello");
  ASSERT_TRUE(hello["control"].get<bool>());
  g_token = hello["token"];
  json ui = ui_when(c, [](const json& u) { return !widget(u, "forward").is_null(); });
  EXPECT_EQ(ui["mode"], "playback");
  EXPECT_EQ(frame_of(ui), 0);
  EXPECT_EQ(ui["frames"].get<std::int64_t>(), n);
  EXPECT_FALSE(ui["playing"].get<bool>());
  EXPECT_EQ(widget(ui, "play")["label"], "Play");
  expect_stays(c, 0);  // paused
  // One frame forward, twice; one back.
  ASSERT_EQ(click(c, widget(ui, "forward")), 200);
  ui = ui_when(c, [](const json& u) { return frame_of(u) != 0; });
  EXPECT_EQ(frame_of(ui), 1);
  expect_stays(c, 1);
  ASSERT_EQ(click(c, widget(ui, "forward")), 200);
  ui = ui_when(c, [](const json& u) { return frame_of(u) != 1; });
  EXPECT_EQ(frame_of(ui), 2);
  ASSERT_EQ(click(c, widget(ui, "back")), 200);
  ui = ui_when(c, [](const json& u) { return frame_of(u) != 2; });
  EXPECT_EQ(frame_of(ui), 1);
  expect_stays(c, 1);
  EXPECT_EQ(ui["step"].get<std::int64_t>(), entries_[1].step);
  EXPECT_EQ(ui["t"].get<double>(), entries_[1].t);
  // The seek slider: pressed at 0.7 of its track and released there.
  const json s = widget(ui, "seek");
  EXPECT_EQ(s["max"].get<double>(), static_cast<double>(n - 1));
  const double x =
      s["x0"].get<double>() + 0.7 * (s["frame_x1"].get<double>() - s["x0"].get<double>());
  const double y = 0.5 * (s["y0"].get<double>() + s["y1"].get<double>());
  ASSERT_EQ(press(c, x, y), 200);
  ui = ui_when(c, [](const json& u) {
    return frame_of(u) != 1 && widget(u, "seek")["value"].get<double>() == u["frame"].get<double>();
  });
  const std::int64_t k = frame_of(ui);
  EXPECT_GT(k, n / 2);
  EXPECT_LT(k, n - 1);
  EXPECT_EQ(ui["step"].get<std::int64_t>(), entries_[static_cast<std::size_t>(k)].step);
  EXPECT_EQ(ui["t"].get<double>(), entries_[static_cast<std::size_t>(k)].t);
  expect_stays(c, k);
  // Back from there: one frame.
  ASSERT_EQ(click(c, widget(ui, "back")), 200);
  ui = ui_when(c, [&](const json& u) { return frame_of(u) != k; });
  EXPECT_EQ(frame_of(ui), k - 1);
  // Play: the frame advances; Pause: it stops.
  ASSERT_EQ(click(c, widget(ui, "play")), 200);
  ui = ui_when(c, [&](const json& u) { return u["playing"].get<bool>() && frame_of(u) > k; });
  EXPECT_EQ(widget(ui_when(c, [](const json& u) { return widget(u, "play")["label"] == "Pause"; }),
                   "play")["label"],
            "Pause");
  // At the end of a closed stream, playing stops there; Play starts it from frame 0.
  ui = ui_when(c, [&](const json& u) { return !u["playing"].get<bool>(); });
  EXPECT_EQ(frame_of(ui), n - 1);
  ui = ui_when(c, [](const json& u) { return widget(u, "play")["label"] == "Play"; });
  ASSERT_EQ(click(c, widget(ui, "play")), 200);
  ui = ui_when(c, [&](const json& u) { return u["playing"].get<bool>() && frame_of(u) < n - 1; });
  ui = ui_when(c, [](const json& u) { return widget(u, "play")["label"] == "Pause"; });
  ASSERT_EQ(click(c, widget(ui, "play")), 200);
  ui = ui_when(c, [](const json& u) { return !u["playing"].get<bool>(); });
  expect_stays(c, frame_of(ui));
  // The space key plays and pauses too.
  const std::string space = R"([{"t":"key","k":" ","down":true},{"t":"key","k":" ","down":false}])";
  ASSERT_EQ(send(c, space), 200);
  ui = ui_when(c, [](const json& u) { return u["playing"].get<bool>(); });
  ASSERT_EQ(send(c, space), 200);
  ui = ui_when(c, [](const json& u) { return !u["playing"].get<bool>(); });
  expect_stays(c, frame_of(ui));
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
}

namespace {

// The newest lossless frame once it is newer than `after` and shows stream step `step`.
magchain::Image png_frame(httplib::Client& c, const fs::path& dir, std::int64_t step) {
  for (int i = 0; i < 100; ++i) {
    auto r = c.Get("/frame.png?after=0");
    if (r && r->status == 200 && r->get_header_value("X-Step") == std::to_string(step)) {
      std::ofstream(dir / "got.png", std::ios::binary) << r->body;
      return magchain::read_png((dir / "got.png").string());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "no lossless frame of step " << step;
  return magchain::Image();
}

}  // namespace

// --lossless --no-panel --frame K: the PNG the page fetches is the image
// `play --out DIR --frame K` writes for that frame, bit for bit, in both views.
TEST_F(LivePlayback, TheLosslessFrameWithoutThePanelIsTheFramePlayOutRenders) {
  record();
  for (const std::string view : {"fig2", "fig4"}) {
    SCOPED_TRACE(view);
    const std::size_t k = view == "fig2" ? 6 : 3;
    const std::string look = " --size 400x300 --view " + view;
    ASSERT_EQ(
        magchain("play run/run.mcs --out play_" + view + " --frame " + std::to_string(k) + look), 0)
        << slurp(dir_ / "err.txt");
    const magchain::Image want =
        magchain::read_png((dir_ / ("play_" + view) / magchain_frame(k)).string());
    fs::remove(dir_ / "live.out");  // (the last session's address is not this one's)
    const int port =
        start("run/run.mcs --paused --lossless --no-panel --frame " + std::to_string(k) + look);
    ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
    httplib::Client c("127.0.0.1", port);
    const json hello = get_json(c, "/hello");
    EXPECT_TRUE(hello["lossless"].get<bool>());
    g_token = hello["token"];
    const json ui = ui_when(c, [](const json& u) { return u.contains("seq"); });
    EXPECT_TRUE(ui["widgets"].empty());  // no panel
    EXPECT_EQ(frame_of(ui), static_cast<std::int64_t>(k));
    EXPECT_EQ(ui["view"], view);
    // Lossless: no JPEG is made.
    auto j = c.Get("/frame.jpg?after=0");
    ASSERT_TRUE(j);
    EXPECT_EQ(j->status, 204);
    const magchain::Image got = png_frame(c, dir_, entries_[k].step);
    ASSERT_EQ(got.width, 400);
    ASSERT_EQ(got.height, 300);
    EXPECT_TRUE(got.rgba == want.rgba) << "the lossless frame differs from play --out's";
    EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
  }
}

// The engine's own session (not a playback), --lossless --no-panel: the frame of sample S
// is play --out's frame of S from the session's stream, bit for bit, with the overlay's
// steps/s off on both sides (a wall-clock figure of the running engine; play shows "--").
// The theta(t) plot agrees: the session plots every sample, and the quick scenario streams
// every sample (output.stream_every = 1), which play plots.
TEST_F(LivePlayback, TheEngineSessionsLosslessFrameOfASampleIsPlayOutsWithoutStepsPerSecond) {
  const int port = start(
      "quick --lossless --no-panel --size 400x300 --max-fps 5 --out out "
      "--set render.overlay.speed=false --set time.rotations=100");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  std::string body, step;
  for (int seq = 0; seq < 6;) {  // a few frames on, the engine well past its start
    auto r = c.Get(("/frame.png?after=" + std::to_string(seq)).c_str());
    ASSERT_TRUE(r);
    if (r->status != 200) continue;
    seq = std::stoi(r->get_header_value("X-Frame"));
    body = r->body;
    step = r->get_header_value("X-Step");
  }
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
  ASSERT_GT(std::stoll(step), 0);
  std::ofstream(dir_ / "got.png", std::ios::binary) << body;
  magchain::stream::StateStreamReader r((dir_ / "out/run.mcs").string());
  std::size_t k = r.frames();
  for (std::size_t i = 0; i < r.frames(); ++i)
    if (std::to_string(r.entries()[i].step) == step) k = i;
  ASSERT_LT(k, r.frames()) << "no stream frame of step " << step;
  ASSERT_EQ(magchain("play out/run.mcs --out play --size 400x300 --set render.overlay.speed=false "
                     "--frame " +
                     std::to_string(k)),
            0)
      << slurp(dir_ / "err.txt");
  const magchain::Image got = magchain::read_png((dir_ / "got.png").string());
  const magchain::Image want = magchain::read_png((dir_ / "play" / magchain_frame(k)).string());
  ASSERT_EQ(got.width, want.width);
  if (got.rgba != want.rgba) {
    // What differs, and the two images with the session's outputs kept for a look (this
    // test failed once in many runs under a loaded ctest -j2, not reproduced since).
    const magchain::ImageDiff d = magchain::compare_images(got, want, 0);
    const fs::path keep = fs::temp_directory_path() / ("magchain-live-frame-failure-" + step);
    fs::remove_all(keep);
    fs::create_directories(keep);
    fs::copy(dir_, keep, fs::copy_options::recursive);
    ADD_FAILURE() << "step " << step << " (stream frame " << k
                  << "): the session's frame differs in " << d.differing
                  << " pixels (largest channel difference " << d.max_channel_diff << "); kept in "
                  << keep;
  }
}

// With the panel: the frame the seek slider shows is play --out's outside the panel's window.
TEST_F(LivePlayback, TheSeekedFrameIsPlayOutsOutsideThePanel) {
  record();
  const int port = start("run/run.mcs --paused --lossless --size 640x360");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  g_token = get_json(c, "/hello")["token"];
  json ui = ui_when(c, [](const json& u) { return !widget(u, "seek").is_null(); });
  const json s = widget(ui, "seek");
  const double x =
      s["x0"].get<double>() + 0.4 * (s["frame_x1"].get<double>() - s["x0"].get<double>());
  const double y = 0.5 * (s["y0"].get<double>() + s["y1"].get<double>());
  ASSERT_EQ(press(c, x, y), 200);
  ui = ui_when(c, [](const json& u) {
    return frame_of(u) != 0 && widget(u, "seek")["value"].get<double>() == u["frame"].get<double>();
  });
  const auto k = static_cast<std::size_t>(frame_of(ui));
  ASSERT_EQ(magchain("play run/run.mcs --out play --size 640x360 --frame " + std::to_string(k)), 0)
      << slurp(dir_ / "err.txt");
  const magchain::Image want = magchain::read_png((dir_ / "play" / magchain_frame(k)).string());
  const magchain::Image got = png_frame(c, dir_, entries_[k].step);
  ui = get_json(c, "/ui.json");
  const json& p = ui["panel_rect"];
  const int px0 = static_cast<int>(p["x0"].get<double>()),
            py1 = static_cast<int>(p["y1"].get<double>()) + 1;
  ASSERT_GT(px0, 100);
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  std::int64_t outside = 0, differ = 0;
  for (int yy = 0; yy < got.height; ++yy)
    for (int xx = 0; xx < got.width; ++xx) {
      if (xx >= px0 && yy <= py1) continue;  // under the panel's window
      ++outside;
      const std::uint8_t *a = got.rgba.data() + 4 * (yy * got.width + xx),
                         *b = want.rgba.data() + 4 * (yy * want.width + xx);
      if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2] || a[3] != b[3]) ++differ;
    }
  EXPECT_GT(outside, got.width * got.height / 2);
  EXPECT_EQ(differ, 0) << "of " << outside << " pixels outside the panel";
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
}

// A stream still being written (here by the test, as another process's run writes it): its
// new frames become reachable as they are appended; once it is closed, it is whole.
TEST_F(LivePlayback, AStreamStillBeingWrittenGrowsOnTheSlider) {
  record();
  magchain::stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  magchain::stream::StateStreamWriter w((dir_ / "grow.mcs").string(), r.header(),
                                        magchain::stream::StreamOptions{1});
  auto append = [&](std::size_t k) {
    const magchain::stream::StreamFrame f = r.read(k);
    w.append(f.snapshot, f.checkpoint);
  };
  for (std::size_t k = 0; k < 3; ++k) append(k);
  const int port = start("grow.mcs --paused --size 320x180");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  g_token = get_json(c, "/hello")["token"];
  json ui = ui_when(c, [](const json& u) { return u.contains("frames"); });
  EXPECT_EQ(ui["frames"], 3);
  EXPECT_TRUE(ui["growing"].get<bool>());
  for (std::size_t k = 3; k < 6; ++k) append(k);
  ui = ui_when(c, [](const json& u) {
    return u["frames"] == 6 && widget(u, "seek")["max"].get<double>() == 5.0;
  });
  EXPECT_TRUE(ui["growing"].get<bool>());
  // The new frames are shown: one forward at a time up to the newest.
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(click(c, widget(ui, "forward")), 200);
    ui = ui_when(c, [&](const json& u) { return frame_of(u) == k; });
  }
  EXPECT_EQ(ui["step"].get<std::int64_t>(), entries_[5].step);
  w.close();
  ui = ui_when(c, [](const json& u) { return !u["growing"].get<bool>(); });
  EXPECT_EQ(ui["frames"], 6);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
}

TEST_F(LivePlayback, ContinueStillResumesTheRunFromTheStreamsLastCheckpoint) {
  record();
  std::int64_t last_checkpoint = -1;
  for (const auto& e : entries_)
    if (e.flags & magchain::stream::kHasCheckpoint) last_checkpoint = e.step;
  ASSERT_GT(last_checkpoint, 0);
  const int port = start("run/run.mcs --continue --paused --size 320x180 --out cont");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  httplib::Client c("127.0.0.1", port);
  g_token = get_json(c, "/hello")["token"];
  const json ui = ui_when(c, [](const json& u) { return u.contains("engine"); });
  EXPECT_FALSE(ui.contains("mode"));
  EXPECT_EQ(ui["engine"]["step"].get<std::int64_t>(), last_checkpoint);
  EXPECT_EQ(stop(), 0) << slurp(dir_ / "live.err");
  EXPECT_TRUE(fs::exists(dir_ / "cont/final.mcp"));
  EXPECT_TRUE(fs::exists(dir_ / "cont/commands.txt"));
}

TEST_F(LivePlayback, ADamagedStreamIsExit2NamedAsPlayNamesIt) {
  record();
  const std::string good = slurp(dir_ / "run/run.mcs");
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  };
  std::string magic = good;
  magic[1] ^= 0x55;
  write("magic.mcs", magic);
  EXPECT_EQ(magchain("live magic.mcs --port 0"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("magic.mcs: byte 0: not a magchain state stream"),
            std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_EQ(magchain("live nothing.mcs --port 0"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("nothing.mcs: cannot open"), std::string::npos)
      << slurp(dir_ / "err.txt");
  // A frame the closed stream lists that does not read back: shown first, exit 2 at once.
  std::string flip = good;
  flip[entries_[2].offset] ^= 0x5a;
  write("flip.mcs", flip);
  const int port = start("flip.mcs --frame 2 --size 160x120");
  ASSERT_GT(port, 0) << slurp(dir_ / "live.err");
  EXPECT_EQ(stop(), 2);
  EXPECT_NE(slurp(dir_ / "live.err")
                .find("error: flip.mcs: byte " + std::to_string(entries_[2].offset) +
                      ": frame 2 is corrupt"),
            std::string::npos)
      << slurp(dir_ / "live.err");
  // Options a playback has no use for are refused, not ignored.
  EXPECT_EQ(magchain("live run/run.mcs --out somewhere --port 0"), 2);
  EXPECT_EQ(magchain("live run/run.mcs --frame 100000 --port 0"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("--frame 100000: the stream has"), std::string::npos);
  EXPECT_EQ(magchain("live quick --frame 3 --port 0"), 2);
  EXPECT_EQ(magchain("live quick --fps 3 --port 0"), 2);
  EXPECT_EQ(magchain("live quick --continue --port 0"), 2);
}
