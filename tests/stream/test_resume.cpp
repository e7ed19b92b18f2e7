// Exact resume of `magchain run` from its state stream, through real child processes:
// a run killed with SIGKILL mid-run leaves a stream that plays back to its last whole
// frame; `run --resume DIR/run.mcs` continues it in place from its last checkpoint
// frame, and the finished folder holds the same stream, series and bonds, byte for
// byte, as a run that was never interrupted (field phase, breakups and the summary
// included); the same for an SPH run whose stream was cut in the middle of a frame.
// A resumed run's PNG frames are the uninterrupted run's (the theta(t) plot included).
// Also: resuming from a checkpoint file of `magchain step` into a new folder, a step
// session started from a stream, and refusals (no checkpoint in the stream, physics
// overrides, a scenario and --resume together, a missing file).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/resume/checkpoint_file.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "tests/support/files.hpp"
#include "tests/support/program.hpp"

extern char** environ;

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using magchain::test::slurp;

const auto run_shell = magchain::test::shell_exit_code;

class Resume : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("magchain_resume_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // magchain ARGS in dir_, stderr to dir_/err.txt; the exit code.
  int magchain(const std::string& args) {
    return run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " >/dev/null 2>'" +
                     (dir_ / "err.txt").string() + "'");
  }
  std::string err() const { return slurp(dir_ / "err.txt"); }

  fs::path dir_;
};

// The run of these tests: the quick chain (breaks and re-attaches) for 40 rotations,
// about 280 000 steps and 4 000 stream frames, a checkpoint every 25 frames.
const char* const kRun = "quick --no-frames -q --set time.rotations=40 --set output.checkpoint_every=25";

json summary_without_timing(const fs::path& p) {
  json j = json::parse(slurp(p));
  for (const char* k : {"wall_seconds", "steps_per_second", "resumed"}) j.erase(k);
  if (j.contains("stream")) {
    j["stream"].erase("engine_wait_seconds");
    j["stream"].erase("path");  // another folder
  }
  return j;
}

}  // namespace

TEST_F(Resume, AKilledRunResumesFromItsStreamToTheSameBits) {
  ASSERT_EQ(magchain(std::string("run ") + kRun + " --out ref"), 0) << err();
  const std::uintmax_t full = fs::file_size(dir_ / "ref" / "run.mcs");

  // The same run in a child process, killed with SIGKILL once its stream is about a
  // third written.
  std::vector<std::string> args = {MAGCHAIN_BIN, "run", "quick", "--no-frames", "-q", "--set", "time.rotations=40",
                                   "--set", "output.checkpoint_every=25", "--out", (dir_ / "victim").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, MAGCHAIN_BIN, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  const fs::path victim = dir_ / "victim" / "run.mcs";
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  auto size_now = [&] {
    const std::uintmax_t n = fs::file_size(victim, ec);
    return ec ? std::uintmax_t{0} : n;
  };
  while (size_now() < full / 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run ended before it was killed";
  const std::uintmax_t cut = fs::file_size(victim);
  ASSERT_LT(cut, full);

  // The cut stream plays back to its last whole frame: no index, every frame intact.
  std::size_t frames = 0;
  {
    magchain::stream::StateStreamReader r(victim.string());
    EXPECT_FALSE(r.indexed());
    frames = r.frames();
    ASSERT_GT(frames, 25u) << "no checkpoint frame yet";
    for (std::size_t k = 0; k < frames; ++k) EXPECT_NO_THROW(r.read(k)) << "frame " << k;
    magchain::stream::StateStreamReader ref((dir_ / "ref" / "run.mcs").string());
    ASSERT_GT(ref.frames(), frames);
    EXPECT_EQ(r.read(frames - 1).snapshot.beads.x, ref.read(frames - 1).snapshot.beads.x);
  }
  EXPECT_EQ(magchain("play victim/run.mcs --info"), 0) << err();

  // Resume in place: the folder ends as the uninterrupted run's, byte for byte.
  ASSERT_EQ(magchain("run --resume victim/run.mcs -q --no-frames"), 0) << err();
  EXPECT_TRUE(slurp(dir_ / "victim" / "run.mcs") == slurp(dir_ / "ref" / "run.mcs")) << "the streams differ";
  EXPECT_EQ(slurp(dir_ / "victim" / "series.csv"), slurp(dir_ / "ref" / "series.csv"));
  EXPECT_EQ(slurp(dir_ / "victim" / "bonds.csv"), slurp(dir_ / "ref" / "bonds.csv"));
  const json a = summary_without_timing(dir_ / "ref" / "summary.json");
  const json b = summary_without_timing(dir_ / "victim" / "summary.json");
  EXPECT_TRUE(a == b) << json::diff(a, b).dump();
  EXPECT_GT(a["breakups"].get<int>(), 10);
  const json resumed = json::parse(slurp(dir_ / "victim" / "summary.json"))["resumed"];
  EXPECT_TRUE(resumed["in_place"].get<bool>());
  EXPECT_GT(resumed["at_step"].get<int>(), 0);
}

TEST_F(Resume, AnSphRunCutMidFrameResumesToTheSameBits) {
  // Two beads in an SPH box (1 728 particles, dipole forces, repulsion, lubrication,
  // neighbour-list rebuilds and reorderings along the way). The interrupted run is
  // its finished folder with the stream cut in the middle of a frame, as a crash
  // leaves it; resumed in place, stream, series and bonds come out the same bytes.
  std::ofstream(dir_ / "pair.toml") << R"(name = "pair"
[beads]
count = 3
layout = "positions"
positions = [[-2.1, 0, 0], [0, 0.03, 0], [2.1, 0, -0.02]]
[fluid]
model = "sph"
dx = 0.5
threads = 1  # (ThreadSanitizer: OpenMP's runtime is not instrumented)
reorder_every = 2
[box]
lx = 8
ly = 6
lz = 6
[field]
omega = 0.05
[time]
duration = 12.5
samples_per_rotation = 400
[output]
checkpoint_every = 3
stream_fluid = "all"
)";
  ASSERT_EQ(magchain("run pair.toml --out ref -q"), 0) << err();
  magchain::stream::StateStreamReader ref((dir_ / "ref" / "run.mcs").string());
  ASSERT_GE(ref.frames(), 12u);
  fs::create_directories(dir_ / "cut");
  for (const char* f : {"series.csv", "bonds.csv", "scenario.toml"}) fs::copy_file(dir_ / "ref" / f, dir_ / "cut" / f);
  const auto& e = ref.entries()[10];
  const std::string bytes = slurp(dir_ / "ref" / "run.mcs");
  std::ofstream(dir_ / "cut" / "run.mcs", std::ios::binary) << bytes.substr(0, e.offset + e.size / 2);
  ASSERT_EQ(magchain("run --resume cut/run.mcs -q"), 0) << err();
  // The reader's finding is passed on, naming the cut frame's offset.
  EXPECT_NE(err().find("warning: cut/run.mcs: byte " + std::to_string(e.offset) + ": frame 10 is incomplete"),
            std::string::npos) << err();
  EXPECT_TRUE(slurp(dir_ / "cut" / "run.mcs") == bytes) << "the streams differ";
  EXPECT_EQ(slurp(dir_ / "cut" / "series.csv"), slurp(dir_ / "ref" / "series.csv"));
  EXPECT_EQ(slurp(dir_ / "cut" / "bonds.csv"), slurp(dir_ / "ref" / "bonds.csv"));
  const json resumed = json::parse(slurp(dir_ / "cut" / "summary.json"))["resumed"];
  EXPECT_EQ(resumed["at_step"], ref.entries()[9].step) << "the last checkpoint frame before the cut (every 3rd)";
}

TEST_F(Resume, AResumedRunsFramesPlotTheWholeThetaHistory) {
  // A short quick run with a PNG per sample (without the measured steps/s, the one thing
  // that differs between runs); its stream cut in the middle of frame 12, as a crash
  // leaves it. Its renderer had lagged behind: of the frames up to checkpoint frame 10,
  // 5 is cut short, 6 is missing and 7 left a half-written .part. Resumed in place, the
  // folder ends with every frame of the uninterrupted run, byte for byte: the missing ones
  // are rendered again from the stream, and the overlay's theta(t) plot holds the samples
  // before the checkpoint in all of them.
  const std::string view =
      " -q --frames --frame-every 1 --size 160x120 --set render.overlay.speed=false "
      "--set render.movie=false";
  ASSERT_EQ(magchain("run quick --out ref --set time.rotations=0.12 --set output.checkpoint_every=5" + view), 0)
      << err();
  magchain::stream::StateStreamReader ref((dir_ / "ref" / "run.mcs").string());
  const std::size_t rows = ref.frames();
  ASSERT_GE(rows, 20u);
  fs::create_directories(dir_ / "cut" / "frames");
  for (const char* f : {"series.csv", "bonds.csv", "scenario.toml"}) fs::copy_file(dir_ / "ref" / f, dir_ / "cut" / f);
  auto name = [](std::size_t k) {
    char n[32];
    std::snprintf(n, sizeof n, "frame_%06zu.png", k);
    return std::string(n);
  };
  for (std::size_t k : {0, 1, 2, 3, 4, 7, 8, 9, 10})
    fs::copy_file(dir_ / "ref" / "frames" / name(k), dir_ / "cut" / "frames" / name(k));
  const std::string five = slurp(dir_ / "ref" / "frames" / name(5));
  std::ofstream(dir_ / "cut" / "frames" / name(5), std::ios::binary) << five.substr(0, five.size() / 2);
  std::ofstream(dir_ / "cut" / "frames" / (name(7) + ".part"), std::ios::binary) << five.substr(0, 100);
  const auto& e = ref.entries()[12];
  const std::string bytes = slurp(dir_ / "ref" / "run.mcs");
  std::ofstream(dir_ / "cut" / "run.mcs", std::ios::binary) << bytes.substr(0, e.offset + e.size / 2);
  ASSERT_EQ(magchain("run --resume cut/run.mcs" + view), 0) << err();
  EXPECT_EQ(err().find("theta(t) plot starts at the resume point"), std::string::npos) << err();
  EXPECT_EQ(slurp(dir_ / "cut" / "series.csv"), slurp(dir_ / "ref" / "series.csv"));
  std::size_t compared = 0;
  for (std::size_t k = 0; k < rows; ++k) {
    const fs::path mine = dir_ / "cut" / "frames" / name(k);
    ASSERT_TRUE(fs::exists(mine)) << name(k);
    EXPECT_TRUE(slurp(mine) == slurp(dir_ / "ref" / "frames" / name(k))) << name(k) << " differs from the uninterrupted run's";
    ++compared;
  }
  EXPECT_EQ(compared, rows);
  EXPECT_FALSE(fs::exists(dir_ / "cut" / "frames" / (name(7) + ".part")));
  EXPECT_EQ(json::parse(slurp(dir_ / "cut" / "summary.json"))["render"]["frames"], rows);
}

// With output.stream_every = 2 the stream holds every other sample: a missing frame of an
// odd sample cannot be made again. The resume says so and goes on; the frames after the
// checkpoint are all there (an earlier version deleted the last of them, counting the lost
// frame twice). A resume in place that would change the frames' cadence is refused.
TEST_F(Resume, FramesTheStreamCannotRenderAgainAreNamedAndTheRestKept) {
  const std::string view =
      " --frames --frame-every 1 --size 160x120 --set render.overlay.speed=false --set render.movie=false";
  ASSERT_EQ(magchain("run quick -q --out ref --set time.rotations=0.25 --set output.checkpoint_every=5 "
                     "--set output.stream_every=2" + view), 0)
      << err();
  magchain::stream::StateStreamReader ref((dir_ / "ref" / "run.mcs").string());
  const std::size_t pngs = static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir_ / "ref" / "frames"), fs::directory_iterator{}));
  ASSERT_GE(ref.frames(), 14u);
  ASSERT_GE(pngs, 2 * ref.frames() - 2);
  auto name = [](std::size_t k) {
    char n[32];
    std::snprintf(n, sizeof n, "frame_%06zu.png", k);
    return std::string(n);
  };
  fs::create_directories(dir_ / "cut" / "frames");
  for (const char* f : {"series.csv", "bonds.csv", "scenario.toml"}) fs::copy_file(dir_ / "ref" / f, dir_ / "cut" / f);
  for (std::size_t k = 0; k <= 20; ++k)  // stream frame 10 (sample 20) is the last checkpoint kept
    if (k != 5 && k != 6) fs::copy_file(dir_ / "ref" / "frames" / name(k), dir_ / "cut" / "frames" / name(k));
  const auto& e = ref.entries()[12];
  const std::string bytes = slurp(dir_ / "ref" / "run.mcs");
  std::ofstream(dir_ / "cut" / "run.mcs", std::ios::binary) << bytes.substr(0, e.offset + e.size / 2);
  EXPECT_EQ(magchain("run --resume cut/run.mcs -q --frame-every 2 --size 160x120"), 2);
  EXPECT_NE(err().find("keep the run's render.frame_every = 1"), std::string::npos) << err();
  EXPECT_TRUE(slurp(dir_ / "cut" / "run.mcs") == bytes.substr(0, e.offset + e.size / 2)) << "a refused resume cut";
  ASSERT_EQ(magchain("run --resume cut/run.mcs" + view), 0) << err();
  EXPECT_NE(err().find("1 missing frames (the first frame_000005.png) cannot be rendered"), std::string::npos) << err();
  EXPECT_NE(err().find("output.stream_every"), std::string::npos) << err();
  for (std::size_t k = 0; k < pngs; ++k) {
    const fs::path mine = dir_ / "cut" / "frames" / name(k);
    if (k == 5) {
      EXPECT_FALSE(fs::exists(mine));
      continue;
    }
    ASSERT_TRUE(fs::exists(mine)) << name(k);
    EXPECT_TRUE(slurp(mine) == slurp(dir_ / "ref" / "frames" / name(k))) << name(k);
  }
  EXPECT_FALSE(fs::exists(dir_ / "cut" / "frames" / name(pngs)));
  EXPECT_EQ(json::parse(slurp(dir_ / "cut" / "summary.json"))["render"]["frames"], pngs - 1);
}

TEST_F(Resume, FromACheckpointFileOfAStepSessionIntoANewFolder) {
  // A step session saves at step 5007 (after a frequency change at 5000), then steps on
  // to the end of the run. run --resume of the saved file into a new folder carries the
  // run to its end at the new frequency: its last stream frame is the session's state.
  auto session = [&](const std::string& script) {
    std::ofstream(dir_ / "script.txt") << script;
    EXPECT_EQ(run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' step quick -q <script.txt >replies.txt"), 0);
    std::vector<json> replies;
    std::istringstream in(slurp(dir_ / "replies.txt"));
    std::string line;
    while (std::getline(in, line)) replies.push_back(json::parse(line));
    return replies;
  };
  const std::int64_t total = session("status\n").at(0)["run_steps"];
  const auto replies = session("step 5000\nset omega_ratio 1.9\nstep 7\nsave s.ckpt\nstep " +
                               std::to_string(total - 5007) + "\nframe\n");
  ASSERT_EQ(replies.size(), 6u);
  ASSERT_TRUE(replies[3]["ok"].get<bool>()) << replies[3];
  const json& end = replies[5];
  ASSERT_EQ(end["step"], total);

  ASSERT_EQ(magchain("run --resume s.ckpt --out r -q --no-frames"), 0) << err();
  magchain::stream::StateStreamReader r((dir_ / "r" / "run.mcs").string());
  ASSERT_TRUE(r.indexed());
  ASSERT_GT(r.frames(), 0u);
  EXPECT_GT(r.entries().front().step, 5007) << "the new stream starts after the checkpoint";
  const auto last = r.read(r.frames() - 1).snapshot;
  EXPECT_EQ(last.step, total);
  EXPECT_EQ(last.t, end["t"].get<double>());
  EXPECT_EQ(last.field_phase, end["field_phase"].get<double>());
  EXPECT_EQ(last.omega, end["omega"].get<double>());
  ASSERT_EQ(last.beads.size(), end["beads"]["x"].size());
  for (std::size_t i = 0; i < last.beads.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(last.beads.x[i][k], end["beads"]["x"][i][k].get<double>()) << "bead " << i;
      EXPECT_EQ(last.beads.v[i][k], end["beads"]["v"][i][k].get<double>()) << "bead " << i;
    }
  const json sum = json::parse(slurp(dir_ / "r" / "summary.json"));
  EXPECT_EQ(sum["resumed"]["at_step"], 5007);
  EXPECT_FALSE(sum["resumed"]["in_place"].get<bool>());
  EXPECT_EQ(err().find("earlier magchain"), std::string::npos) << err();  // it names every key
}

TEST_F(Resume, AStateSavedWithoutSomeKeysSaysWhichDefaultsItTakes) {
  // A checkpoint file as an earlier magchain wrote it: its scenario names only the keys
  // it was given, so a key whose default has changed since would silently take the new
  // one. The resume says which keys take this build's defaults, and at what values.
  std::ofstream(dir_ / "script.txt") << "step 100\nsave s.ckpt\n";
  ASSERT_EQ(run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' step quick -q <script.txt >replies.txt"), 0);
  magchain::CheckpointFile f = magchain::read_checkpoint_file((dir_ / "s.ckpt").string());
  std::istringstream in(f.scenario);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind("no_slip_", 0) != 0 && line.rfind("sph_cutoff", 0) != 0) kept += line + "\n";
  ASSERT_LT(kept.size(), f.scenario.size());
  f.scenario = kept;
  magchain::write_checkpoint_file((dir_ / "old.ckpt").string(), f);
  ASSERT_EQ(magchain("run --resume old.ckpt --out r -q --no-frames"), 0) << err();
  const std::string e = err();
  EXPECT_NE(e.find("old.ckpt: saved by an earlier magchain, its scenario does not name 7 key(s)"),
            std::string::npos) << e;
  for (const char* kv : {"fluid.no_slip_beta_max = 10", "fluid.no_slip_min_distance = 0.25",
                         "fluid.no_slip_stiffness_max = 1.75", "fluid.no_slip_curvature = true",
                         "fluid.no_slip_reference = \"rigid\"", "lubrication.sph_cutoff = 0.2083",
                         "lubrication.sph_cutoff_tangential = 0.125"})
    EXPECT_NE(e.find(kv), std::string::npos) << kv << "\n" << e;
}

TEST_F(Resume, AStepSessionStartsFromTheStreamsLastCheckpoint) {
  ASSERT_EQ(magchain("run quick --no-frames -q --set output.checkpoint_every=7 --out a"), 0) << err();
  magchain::stream::StateStreamReader r((dir_ / "a" / "run.mcs").string());
  std::size_t last = 0;
  for (std::size_t k = 0; k < r.frames(); ++k)
    if (r.entries()[k].flags & magchain::stream::kHasCheckpoint) last = k;
  ASSERT_GT(last, 0u);
  const auto frame = r.read(last).snapshot;
  std::ofstream(dir_ / "script.txt") << "status\nframe\n";
  ASSERT_EQ(run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' step a/run.mcs -q <script.txt >replies.txt"), 0);
  std::istringstream in(slurp(dir_ / "replies.txt"));
  std::string status_line, frame_line;
  std::getline(in, status_line);
  std::getline(in, frame_line);
  const json st = json::parse(status_line), f = json::parse(frame_line);
  EXPECT_EQ(st["started_from"], "stream");
  EXPECT_EQ(st["step"], frame.step);
  EXPECT_EQ(f["t"].get<double>(), frame.t);
  EXPECT_EQ(f["field_phase"].get<double>(), frame.field_phase);
  for (std::size_t i = 0; i < frame.beads.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(f["beads"]["x"][i][k].get<double>(), frame.beads.x[i][k]);
}

TEST_F(Resume, AStreamWithoutCheckpointsOrWithPhysicsOverridesIsRefused) {
  ASSERT_EQ(magchain("run quick --no-frames -q --set output.checkpoint_every=0 --out a"), 0) << err();
  EXPECT_EQ(magchain("run --resume a/run.mcs -q"), 2);
  EXPECT_NE(err().find("holds a checkpoint"), std::string::npos) << err();
  ASSERT_EQ(magchain("run quick --no-frames -q --out b"), 0) << err();
  EXPECT_EQ(magchain("run --resume b/run.mcs -q --set magnetic.F0=2"), 2);
  EXPECT_NE(err().find("magnetic.F0: cannot be changed"), std::string::npos) << err();
  EXPECT_EQ(magchain("run quick --resume b/run.mcs -q"), 2);
  EXPECT_EQ(magchain("run --resume no-such-file -q"), 2);
  // Only the header (the run was killed before its first frame): said so.
  std::size_t header = 0;
  {
    magchain::stream::StateStreamReader r((dir_ / "b/run.mcs").string());
    header = r.header_size();
  }
  fs::create_directories(dir_ / "c");
  {
    std::ofstream(dir_ / "c/run.mcs", std::ios::binary) << slurp(dir_ / "b/run.mcs").substr(0, header);
  }
  EXPECT_EQ(magchain("run --resume c/run.mcs -q"), 2);
  EXPECT_NE(err().find("no whole frame after its header"), std::string::npos) << err();
}
