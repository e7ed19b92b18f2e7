// `run`'s stream in process (cmd_run with RunOptions): the checkpoint (the engine's, or
// a test hook's) is stored every output.checkpoint_every stream frames;
// output.stream_every thins the frames; --drop-frames counts what it drops and keeps
// the frame files consecutive; the output.* keys are checked strictly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands/commands.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/checkpoint.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "engine/simulation.hpp"

namespace fs = std::filesystem;
using namespace magchain;

namespace {

class RunStream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("magchain_run_stream_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  RunOptions options(const std::vector<std::string>& sets) {
    RunOptions o;
    o.scenario = "quick";
    o.out = (dir_ / "run").string();
    o.quiet = true;
    o.no_frames = true;
    o.overrides = sets;
    o.overrides.push_back("time.rotations=0.1");
    return o;
  }
  nlohmann::json summary() {
    std::ifstream in(dir_ / "run/summary.json");
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
};

// The checkpoint a test hook makes: the step and time, as bytes.
std::vector<std::uint8_t> fake_checkpoint(const Simulation& sim) {
  std::ostringstream os;
  os << "step=" << sim.state().step << " t=" << sim.state().t;
  const std::string s = os.str();
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

}  // namespace

TEST_F(RunStream, TheCheckpointHookIsStoredEveryCheckpointEveryFrames) {
  RunOptions o = options({"output.checkpoint_every=3"});
  int calls = 0;
  o.checkpoint = [&](const Simulation& sim) {
    ++calls;
    return fake_checkpoint(sim);
  };
  ASSERT_EQ(cmd_run(o), kExitOk);
  stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  ASSERT_GT(r.frames(), 6u);
  EXPECT_EQ(static_cast<std::size_t>(calls), (r.frames() + 2) / 3);
  for (std::size_t k = 0; k < r.frames(); ++k) {
    const stream::StreamFrame f = r.read(k);
    if (k % 3 == 0) {
      std::ostringstream os;
      os << "step=" << f.snapshot.step << " t=" << f.snapshot.t;
      EXPECT_EQ(std::string(f.checkpoint.begin(), f.checkpoint.end()), os.str()) << k;
      EXPECT_EQ(r.entries()[k].flags, stream::kHasCheckpoint);
    } else {
      EXPECT_TRUE(f.checkpoint.empty()) << k;
      EXPECT_EQ(r.entries()[k].flags, 0u);
    }
  }
  EXPECT_EQ(summary()["stream"]["checkpoints"].get<std::size_t>(), (r.frames() + 2) / 3);
}

TEST_F(RunStream, WithoutAHookTheFramesCarryTheEngineCheckpoint) {
  // Every second frame holds an exact checkpoint (engine/checkpoint.hpp) of the state it
  // shows: restored into a fresh simulation, it has that frame's step, time and beads.
  ASSERT_EQ(cmd_run(options({"output.checkpoint_every=2"})), kExitOk);
  stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  ASSERT_GT(r.frames(), 4u);
  for (std::size_t k = 0; k < r.frames(); ++k) {
    EXPECT_EQ(r.entries()[k].flags != 0, k % 2 == 0) << k;
    if (k % 2 != 0) continue;
    const stream::StreamFrame f = r.read(k);
    const Scenario sc = parse_scenario(r.header().scenario, "stream");
    auto sim = make_simulation(sc.params);
    ASSERT_NO_THROW(restore_checkpoint(*sim, f.checkpoint.data(), f.checkpoint.size())) << k;
    EXPECT_EQ(sim->state().step, f.snapshot.step);
    EXPECT_EQ(sim->state().t, f.snapshot.t);
    EXPECT_EQ(sim->state().field_phase, f.snapshot.field_phase);
    EXPECT_EQ(sim->state().beads.x, f.snapshot.beads.x);
  }
}

TEST_F(RunStream, OutputCheckpointEveryZeroStoresNone) {
  ASSERT_EQ(cmd_run(options({"output.checkpoint_every=0"})), kExitOk);
  stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  for (const auto& e : r.entries()) EXPECT_EQ(e.flags, 0u);
}

TEST_F(RunStream, StreamEveryThinsTheFramesAndStreamFalseWritesNone) {
  ASSERT_EQ(cmd_run(options({})), kExitOk);
  std::vector<stream::FrameEntry> all;
  {
    stream::StateStreamReader r((dir_ / "run/run.mcs").string());
    all = r.entries();
  }
  ASSERT_EQ(cmd_run(options({"output.stream_every=4"})), kExitOk);
  stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  ASSERT_EQ(r.frames(), (all.size() + 3) / 4);
  for (std::size_t k = 0; k < r.frames(); ++k) EXPECT_EQ(r.entries()[k].step, all[4 * k].step);
  EXPECT_EQ(r.header().setup_value("stream_every", 0), 4.0);
  fs::remove(dir_ / "run/run.mcs");
  ASSERT_EQ(cmd_run(options({"output.stream=false"})), kExitOk);
  EXPECT_FALSE(fs::exists(dir_ / "run/run.mcs"));
  EXPECT_FALSE(summary().contains("stream"));
}

TEST_F(RunStream, OutputKeysAreCheckedStrictly) {
  EXPECT_EQ(cmd_run(options({"output.stream_every=0"})), kExitBadInput);
  EXPECT_EQ(cmd_run(options({"output.stream_fluid=\"some\""})), kExitBadInput);
  EXPECT_EQ(cmd_run(options({"output.stream_level=30"})), kExitBadInput);
  EXPECT_EQ(cmd_run(options({"output.stream_quantum_x=-1"})), kExitBadInput);
  EXPECT_EQ(cmd_run(options({"output.streams=true"})), kExitBadInput);
  EXPECT_FALSE(fs::exists(dir_ / "run/run.mcs"));
}

TEST_F(RunStream, DropFramesCountsWhatItDropsAndKeepsFramesConsecutive) {
  // A renderer-bound run (a PNG per sample) with dropping: the engine never waits for
  // the renderer; frames that found the queue full are counted, the rest are numbered
  // 0, 1, 2, ... without gaps, and frames + dropped = samples.
  RunOptions o = options({"render.frame_every=1", "render.width=640", "render.height=480", "render.movie=false"});
  o.no_frames = false;
  o.frames = true;
  o.drop_frames = true;
  ASSERT_EQ(cmd_run(o), kExitOk);
  const auto s = summary();
  const auto frames = s["render"]["frames"].get<std::int64_t>(), dropped = s["render"]["dropped"].get<std::int64_t>();
  stream::StateStreamReader r((dir_ / "run/run.mcs").string());
  const auto samples = static_cast<std::int64_t>(r.frames()) + s["stream"]["dropped"].get<std::int64_t>();
  EXPECT_EQ(frames + dropped, samples);
  EXPECT_GT(dropped, 0) << "the renderer kept up: the test shows nothing";
  for (std::int64_t k = 0; k < frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(k));
    EXPECT_TRUE(fs::exists(dir_ / "run/frames" / name)) << name;
  }
  char past[32];
  std::snprintf(past, sizeof past, "frame_%06lld.png", static_cast<long long>(frames));
  EXPECT_FALSE(fs::exists(dir_ / "run/frames" / past));
}

TEST_F(RunStream, TwoRunsWriteTheSameBits) {
  ASSERT_EQ(cmd_run(options({})), kExitOk);
  const auto read = [&] {
    std::ifstream in(dir_ / "run/run.mcs", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string first = read();
  ASSERT_GT(first.size(), 1000u);
  ASSERT_EQ(cmd_run(options({})), kExitOk);
  EXPECT_TRUE(first == read()) << "the stream of the same run differs";
}
