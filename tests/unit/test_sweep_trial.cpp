// A sweep trial cut off and continued from its checkpoint (app/sweep_trial.hpp) ends as
// the trial run in one go, to the bit; a checkpoint that cannot be read is ignored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/resume/checkpoint_file.hpp"
#include "app/sweep/sweep_trial.hpp"
#include "engine/chain_run.hpp"
#include "engine/checkpoint.hpp"
#include "engine/critical_frequency.hpp"
#include "tests/support/scenes.hpp"

namespace magchain {
namespace {

namespace fs = std::filesystem;

// Runs the trial to its `samples`-th sample and saves it where run_trial looks.
void cut_off(const Params& base, int N, double ratio, double rotations, int samples,
             const fs::path& dir) {
  auto sim = make_simulation(trial_params(base, N, ratio, rotations));
  ChainProgress progress;
  ChainRunOptions opt;
  opt.stop_at_breakup = true;
  int seen = 0;
  run_chain(
      *sim, opt, [&](const Simulation&, const ChainSample&) { return ++seen < samples; },
      &progress);
  ASSERT_FALSE(progress.tracker.broke()) << "cut before the breakup";
  ASSERT_GT(sim->state().t, 0);
  fs::create_directories(dir);
  write_checkpoint_file(trial_checkpoint_path(dir.string(), N, ratio),
                        {trial_checkpoint_identity(N, ratio), save_checkpoint(*sim, progress)});
}

TEST(SweepTrial, ContinuesFromItsCheckpointToTheSameBits) {
  const fs::path dir = fs::temp_directory_path() / "magchain_sweep_trial_ckpt";
  fs::remove_all(dir);
  const Params base = scenes::paper_chain(7, 1, 3);
  for (double ratio : {0.6, 1.6}) {  // one follows, one breaks
    const TrialOutcome whole = run_trial(base, 7, ratio, 3);
    ASSERT_FALSE(whole.failed) << whole.error;
    cut_off(base, 7, ratio, 3, 12, dir);
    const std::string path = trial_checkpoint_path(dir.string(), 7, ratio);
    ASSERT_TRUE(fs::exists(path));
    const TrialOutcome resumed = run_trial(base, 7, ratio, 3, {dir.string(), 0});
    ASSERT_FALSE(resumed.failed) << resumed.error;
    EXPECT_GT(resumed.resumed_at, 0) << ratio;
    EXPECT_EQ(resumed.broke, whole.broke) << ratio;
    for (const char* key : {"steps", "t", "breakup_time", "breakup_bond", "steady_phase_lag"})
      EXPECT_EQ(resumed.summary[key], whole.summary[key]) << ratio << " " << key;
    EXPECT_FALSE(fs::exists(path)) << "removed when the trial ends";
  }
  EXPECT_TRUE(run_trial(base, 7, 1.6, 3).broke);
  EXPECT_FALSE(run_trial(base, 7, 0.6, 3).broke);
  fs::remove_all(dir);
}

TEST(SweepTrial, AnUnreadableCheckpointIsIgnored) {
  const fs::path dir = fs::temp_directory_path() / "magchain_sweep_trial_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Params base = scenes::paper_chain(5, 1, 2);
  std::ofstream(trial_checkpoint_path(dir.string(), 5, 1.2)) << "MGCHSAVE but cut";
  const TrialOutcome t = run_trial(base, 5, 1.2, 2, {dir.string(), 0});
  ASSERT_FALSE(t.failed) << t.error;
  EXPECT_EQ(t.resumed_at, -1);
  EXPECT_EQ(t.summary, run_trial(base, 5, 1.2, 2).summary);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace magchain
