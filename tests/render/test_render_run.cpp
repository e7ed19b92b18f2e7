// The renderer in a run: consecutive frames of a moving chain differ, the overlay's
// switches act, the [render] keys are read strictly, and `magchain run` refuses bad
// render input before anything is written (exit 2, the key named) and writes
// deterministic frames.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tests/render/render_scenes.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using namespace magchain;
namespace rs = magchain::render_scenes;

namespace {

struct Result {
  int code = -1;
  std::string err;
};

using magchain::test::slurp;

Result run_magchain(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" MAGCHAIN_BIN "' " + args + " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

class RenderRun : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("magchain_render_run_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

double differing_fraction(const Image& a, const Image& b) { return compare_images(a, b, 2).differing_fraction; }

}  // namespace

TEST(MovingChain, ConsecutiveFramesDiffer) {
  // The stokes model's N = 7 chain at 1.6 w_c: frames of consecutive samples differ
  // in both views, and every frame is not blank.
  auto sim = make_simulation(scenes::paper_chain(7, 1.6, 0.25));
  for (const std::string view : {"fig2", "fig4"}) {
    RenderSettings s;
    s.width = 160;
    s.height = 120;
    s.view = view;
    Renderer r(s);
    FrameInfo info;
    info.omega_c = sim->setup().omega_c_eq27;
    info.breakup_gap = breakup_threshold(*sim);
    Image previous;
    for (int k = 0; k < 3; ++k) {
      for (std::int64_t i = 0; i < sim->setup().sample_every; ++i) sim->step();
      const Image img = r.render(sim->snapshot(), info);
      if (k > 0) {
        EXPECT_GT(differing_fraction(img, previous), 0.001) << view << " frame " << k;
      }
      previous = img;
    }
  }
}

TEST(Overlay, EachElementCanBeSwitchedOff) {
  const Snapshot snap = rs::s_chain();
  const FrameInfo info = rs::info_for(snap);
  auto render = [&](const std::function<void(OverlaySettings&)>& change) {
    RenderSettings s;
    s.width = 320;
    s.height = 240;
    change(s.overlay);
    Renderer r(s);
    rs::fill_history(r);
    return r.render(snap, info);
  };
  const Image all = render([](OverlaySettings&) {});
  const Image none = render([](OverlaySettings& o) { o.enabled = false; });
  const Image each_off = render([](OverlaySettings& o) {
    o.time = o.omega = o.angle = o.fragments = o.speed = o.plot = o.colorbar = false;
  });
  EXPECT_EQ(each_off.rgba, none.rgba) << "all elements off is no overlay";
  EXPECT_GT(differing_fraction(all, none), 0.05);
  bool OverlaySettings::*elements[] = {&OverlaySettings::time, &OverlaySettings::omega, &OverlaySettings::angle,
                                       &OverlaySettings::fragments, &OverlaySettings::speed, &OverlaySettings::plot,
                                       &OverlaySettings::colorbar};
  for (auto e : elements) {
    const Image without = render([e](OverlaySettings& o) { o.*e = false; });
    EXPECT_GT(differing_fraction(all, without), 0.0005) << "an overlay switch had no effect";
  }
}

TEST(RenderKeys, LoadedStrictlyWithFileLineAndKey) {
  const std::string base = "[field]\nomega_ratio = 1.6\n[time]\nrotations = 1\n";
  const Scenario ok = parse_scenario(base + "[render]\nview = \"fig4\"\nwidth = 320\n[render.overlay]\nplot = false\n", "s.toml");
  EXPECT_EQ(ok.render.view, "fig4");
  EXPECT_EQ(ok.render.width, 320);
  EXPECT_FALSE(ok.render.overlay.plot);
  EXPECT_TRUE(ok.render.overlay.time);
  auto error_of = [&](const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
      parse_scenario(base + text, "s.toml", overrides);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error_of("[render]\nwidht = 320\n"), "s.toml:6:9: render.widht: unknown key (did you mean 'render.width'?)");
  EXPECT_EQ(error_of("[render]\nview = \"fig3\"\n"), "s.toml:6:8: render.view: must be one of \"fig2\" | \"fig4\", got \"fig3\"");
  EXPECT_NE(error_of("[render]\ncolormap = \"rainbow\"\n").find("s.toml:6:12: render.colormap: must be one of"), std::string::npos);
  EXPECT_EQ(error_of("[render]\nwidth = 0\n"), "s.toml:6:9: render.width: must be in [16, 16384], got 0");
  EXPECT_EQ(error_of("", {"render.height=99999"}), "--set render.height: must be in [16, 16384], got 99999");
  EXPECT_NE(error_of("[render]\nwidth = 16384\nheight = 8192\n").find("render.height: image of 16384 x 8192 px is beyond 2^26 pixels"), std::string::npos);
  EXPECT_NE(error_of("[render]\nframe_every = 0\n").find("render.frame_every: must be in"), std::string::npos);
  EXPECT_NE(error_of("[render.overlay]\nclock = true\n").find("render.overlay.clock: unknown key"), std::string::npos);
}

TEST_F(RenderRun, BadRenderInputIsRefusedBeforeAnythingIsWritten) {
  const fs::path out = root_ / "out";
  struct Case {
    std::string args, key;
  };
  const std::vector<Case> cases = {
      // The option typed is named, with the key it sets.
      {"--size 0x240", "--size 0x240: render.width: must be in [16, 16384], got 0"},
      {"--size 320x100000", "--size 320x100000: render.height:"},
      {"--size 99999999999x240", "--size 99999999999x240: render.width:"},
      {"--size 320by240", "--size"},
      {"--view fig9", "--view fig9: render.view:"},
      {"--colormap rainbow", "--colormap rainbow: render.colormap:"},
      {"--set render.colormap=rainbow", "--set render.colormap:"},
      {"--frame-every 0", "--frame-every"},  // the option typed, with its range
      {"--set render.fps=-1", "render.fps"},
  };
  for (const auto& c : cases) {
    const Result r = run_magchain("run quick --out '" + out.string() + "' -q " + c.args, root_);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.args << ": the message does not name " << c.key << ": " << r.err;
    EXPECT_FALSE(fs::exists(out / "series.csv")) << c.args;
  }
  // An unwritable output folder (a file stands where a folder must be made).
  { std::ofstream(root_ / "file") << "x"; }
  Result r = run_magchain("run quick -q --out '" + (root_ / "file" / "sub").string() + "'", root_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  // The frames folder cannot be made: refused naming render.frames; earlier outputs kept.
  const fs::path keep = root_ / "keep";
  ASSERT_EQ(run_magchain("run quick -q --no-frames --set time.rotations=0.2 --out '" + keep.string() + "'", root_).code, 0);
  const std::string series = slurp(keep / "series.csv");
  { std::ofstream(keep / "frames") << "not a folder"; }
  r = run_magchain("run quick -q --set time.rotations=0.2 --out '" + keep.string() + "'", root_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("render.frames"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(keep / "series.csv"), series) << "series.csv of the earlier run changed";
}

TEST_F(RenderRun, FramesAreWrittenAndDeterministic) {
  // No overlay: its steps/s is measured, so it differs between runs.
  const std::string args =
      " -q --set time.rotations=0.25 --set render.movie=false --size 160x120 --frame-every 10 --view fig4 --no-overlay";
  const fs::path a = root_ / "a", b = root_ / "b";
  ASSERT_EQ(run_magchain("run quick --out '" + a.string() + "'" + args, root_).code, 0);
  ASSERT_EQ(run_magchain("run quick --out '" + b.string() + "'" + args, root_).code, 0);
  // 0.25 rotations at 200 samples per rotation: 51 samples, frames 0, 10, ..., 50.
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", i);
    ASSERT_TRUE(fs::exists(a / "frames" / name)) << name;
    const Image img = read_png((a / "frames" / name).string());
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
    EXPECT_EQ(slurp(a / "frames" / name), slurp(b / "frames" / name)) << name << " differs between runs";
  }
  EXPECT_FALSE(fs::exists(a / "frames" / "frame_000006.png"));
  EXPECT_NE(slurp(a / "frames" / "frame_000000.png"), slurp(a / "frames" / "frame_000005.png"));
}
