// `magchain sweep` over MPI ranks (app/sweep_mpi.hpp) and resumed from its record
// (app/sweep_record.hpp): the table of a k-section is the same, to the bit, for one
// process and for mpirun -np 1, 2 and 3; a sweep killed with SIGKILL and resumed with
// another rank count gives it too; a failing trial is reported by N and omega; bad
// --resume folders and changed parameters are refused naming the file and the key.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/support/program.hpp"

#ifndef MAGCHAIN_BIN
#error "MAGCHAIN_BIN must name the magchain binary"
#endif

namespace fs = std::filesystem;

namespace {

using Result = magchain::test::ProgramResult;
using magchain::test::describe;
using magchain::test::slurp;
const auto quote = magchain::test::shell_quote;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// A tiny SPH box (tests/cli/sph_tiny_sweep.toml, also scripts/bench_sweep.sh's): a chain of
// 3 beads at forces 20 x the paper's, a field rotation of about 1 k steps, so a trial of
// half a rotation runs in seconds.
const fs::path kSmallSph = fs::path(MAGCHAIN_SOURCE_DIR) / "tests/cli/sph_tiny_sweep.toml";

class SweepMpi : public testing::Test {
 protected:
  void SetUp() override {
    cwd_ = magchain::test::make_temp_dir("magchain_sweep_mpi_");
#ifndef MAGCHAIN_MPIEXEC
    GTEST_SKIP() << "built without MPI (MAGCHAIN_MPI=OFF or no MPI found)";
#endif
  }
  void TearDown() override {
    std::error_code ec;
    if (!cwd_.empty()) fs::remove_all(cwd_, ec);
  }

  // `magchain ARGS` in cwd_, under `mpirun -np ranks` when ranks > 0.
  Result run(int ranks, const std::string& args, const std::string& env = "") {
    std::string launcher;
#ifdef MAGCHAIN_MPIEXEC
    if (ranks > 0)
      launcher = quote(MAGCHAIN_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " +
                 std::to_string(ranks) + " ";
#endif
    const fs::path err = cwd_ / ("stderr_" + std::to_string(counter_++) + ".txt");
    return magchain::test::run_shell("cd " + quote(cwd_.string()) + " && " + env + " " + launcher +
                                         quote(MAGCHAIN_BIN) + " " + args,
                                     err);
  }

  fs::path cwd_;
  int counter_ = 0;
};

const std::string kStokes = "sweep fig5_sweep --n 4..8 --points 3 --tol 0.1 --rotations 1";

TEST_F(SweepMpi, StokesTableIsTheSameForOneProcessAndOneTwoThreeRanks) {
  const Result serial = run(0, kStokes + " --threads 1 --csv --out serial");
  ASSERT_EQ(serial.code, 0) << describe(serial);
  const std::string table = slurp(cwd_ / "serial" / "table.csv");
  ASSERT_EQ(lines(table).size(), 6u) << table;  // the header and N = 4..8
  const Result threads = run(0, kStokes + " --threads 3 --csv");
  ASSERT_EQ(threads.code, 0) << describe(threads);
  EXPECT_EQ(threads.out, serial.out) << "3 threads";
  for (int ranks : {1, 2, 3}) {
    const std::string dir = "np" + std::to_string(ranks);
    const Result r = run(ranks, kStokes + " --threads 1 --csv --out " + dir);
    ASSERT_EQ(r.code, 0) << ranks << " ranks\n" << describe(r);
    EXPECT_EQ(slurp(cwd_ / dir / "table.csv"), table) << ranks << " ranks";
    EXPECT_EQ(r.out, serial.out) << ranks << " ranks";
    if (ranks > 1) {
      EXPECT_TRUE(contains(r.err, ", rank 1)")) << "rank 1 ran trials\n" << r.err;
    }
  }
}

// One process against 3 ranks (more slots than a round's 2 trials; -np 1 and 2 run the
// stokes sweeps above): each sph sweep costs about 8 s of CPU, minutes on a loaded machine.
TEST_F(SweepMpi, SphTableIsTheSameForOneProcessAndThreeRanks) {
  fs::copy_file(kSmallSph, cwd_ / "tiny.toml");
  const std::string sweep =
      "sweep tiny.toml --n 3 --points 2 --lo 0.7 --hi 1.4 --tol 0.5 --rotations 0.5 --csv";
  const Result serial = run(0, sweep + " --threads 1 --out serial");
  ASSERT_EQ(serial.code, 0) << describe(serial);
  const std::string table = slurp(cwd_ / "serial" / "table.csv");
  ASSERT_EQ(lines(table).size(), 2u) << table;
  for (int ranks : {3}) {
    const std::string dir = "np" + std::to_string(ranks);
    const Result r = run(ranks, sweep + " --threads 1 --out " + dir);
    ASSERT_EQ(r.code, 0) << ranks << " ranks\n" << describe(r);
    EXPECT_EQ(slurp(cwd_ / dir / "table.csv"), table) << ranks << " ranks";
  }
}

// SIGKILL after the 7th trial is recorded (MAGCHAIN_SWEEP_KILL_AFTER), a torn line
// appended as a kill in the middle of a write leaves it, then resumed on 3 ranks and,
// killed again, resumed by one process: the table of the sweep never stopped.
TEST_F(SweepMpi, KilledAndResumedWithOtherRankCountsGivesTheSameTable) {
  const Result whole = run(0, kStokes + " --threads 1 --csv --out whole");
  ASSERT_EQ(whole.code, 0) << describe(whole);
  const std::string table = slurp(cwd_ / "whole" / "table.csv");
  const std::size_t trials = lines(slurp(cwd_ / "whole" / "trials.jsonl")).size();
  ASSERT_GT(trials, 14u);

  const Result killed =
      run(2, kStokes + " --threads 1 --csv --out cut", "MAGCHAIN_SWEEP_KILL_AFTER=7");
  EXPECT_NE(killed.code, 0) << describe(killed);
  EXPECT_FALSE(fs::exists(cwd_ / "cut" / "table.csv"));
  ASSERT_EQ(lines(slurp(cwd_ / "cut" / "trials.jsonl")).size(), 7u);
  { std::ofstream(cwd_ / "cut" / "trials.jsonl", std::ios::app) << R"({"N":8,"ratio":0.9,"bro)"; }

  const Result again =
      run(3, "sweep --resume cut --threads 1 --csv", "MAGCHAIN_SWEEP_KILL_AFTER=4");
  EXPECT_NE(again.code, 0) << describe(again);
  EXPECT_TRUE(contains(again.err, "trials.jsonl: ignored the torn last line 8")) << again.err;
  ASSERT_EQ(lines(slurp(cwd_ / "cut" / "trials.jsonl")).size(), 11u);

  const Result done = run(0, "sweep --resume cut --threads 1 --csv");
  ASSERT_EQ(done.code, 0) << describe(done);
  EXPECT_EQ(slurp(cwd_ / "cut" / "table.csv"), table);
  EXPECT_EQ(done.out, whole.out);
  EXPECT_EQ(lines(slurp(cwd_ / "cut" / "trials.jsonl")).size(), trials) << "no trial ran twice";
  std::size_t recorded = 0;
  for (const auto& l : lines(done.err)) recorded += contains(l, "(recorded)");
  EXPECT_EQ(recorded, 11u) << done.err;
}

// A stokes chain on a fixed time step just below its stability limit, with no substeps
// allowed: at N = 6 the trial at the lowest frequency fails (the limit falls below the
// step as the chain settles), N = 4 and 5 do not. The failure is reported with its N and
// omega, the sweep ends non-zero, the other searches finish and every trial is recorded.
TEST_F(SweepMpi, AFailingTrialIsReportedByNAndOmegaAndTheRecordStays) {
  const Result r =
      run(2,
          "sweep fig5_sweep --n 4..6 --points 2 --tol 0.1 --rotations 1 --threads 1 --csv "
          "--out bad --set time.dt=0.45 --set time.max_substeps=1");
  EXPECT_EQ(r.code, 1) << describe(r);
  // The round's first failure: lo = 0.5 (hi = 2 fails too), whichever ended first.
  EXPECT_TRUE(
      contains(r.err,
               "error: N = 6: the trial at omega/w_c(Eq. 27) = 0.5 (omega = 0.0013932352) failed "
               "on rank "))
      << r.err;
  EXPECT_TRUE(contains(r.err, "which would need 2 substeps (time.max_substeps = 1)")) << r.err;
  EXPECT_TRUE(contains(r.err, "error: 1 of 3 bead counts have no critical frequency")) << r.err;
  const auto log = lines(slurp(cwd_ / "bad" / "trials.jsonl"));
  int failed = 0, finished[7] = {};
  for (const auto& l : log) {
    const auto j = nlohmann::json::parse(l);  // every line whole
    if (j.contains("error")) {
      ++failed;
      EXPECT_EQ(j["N"], 6) << l;
    } else {
      ++finished[j["N"].get<int>()];
    }
  }
  EXPECT_GE(failed, 1);
  EXPECT_EQ(finished[4], 8);
  EXPECT_EQ(finished[5], 8);
  const auto table = lines(slurp(cwd_ / "bad" / "table.csv"));
  ASSERT_EQ(table.size(), 4u);
  EXPECT_TRUE(contains(table[3], "time.max_substeps")) << table[3];  // N = 6: its error
  EXPECT_EQ(table[1].back(), ',') << table[1];                       // N = 4: none
}

TEST_F(SweepMpi, TooManyThreadsForTheCoresWarnsAndRuns) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const Result r =
      run(2, "sweep fig5_sweep --n 4 --tol 0.1 --rotations 2 --threads " + std::to_string(cores));
  EXPECT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.err, "warning: --threads " + std::to_string(cores) +
                                  " x 2 ranks on this node = " + std::to_string(2 * cores) +
                                  " threads, above the " + std::to_string(cores) + " cores"))
      << r.err;
}

TEST_F(SweepMpi, ForeignOrMissingResumeFolderIsRefusedNamingTheFile) {
  const Result missing = run(2, "sweep --resume nowhere");
  EXPECT_EQ(missing.code, 2) << describe(missing);
  EXPECT_TRUE(contains(missing.err, "error: --resume nowhere: not a folder")) << missing.err;
  fs::create_directories(cwd_ / "run_out");
  std::ofstream(cwd_ / "run_out" / "sweep.json") << R"({"name": "quick", "steps": 100})";
  const Result foreign = run(2, "sweep --resume run_out");
  EXPECT_EQ(foreign.code, 2) << describe(foreign);
  EXPECT_TRUE(contains(foreign.err, "run_out/sweep.json: not a magchain sweep record"))
      << foreign.err;
  EXPECT_EQ(foreign.out, "");
  const Result alone = run(0, "sweep --resume run_out");
  EXPECT_EQ(alone.code, 2) << describe(alone);
  EXPECT_TRUE(contains(alone.err, "run_out/sweep.json: not a magchain sweep record")) << alone.err;
}

TEST_F(SweepMpi, ResumeWithOtherParametersIsRefusedNamingTheKey) {
  const std::string sweep =
      "sweep fig5_sweep --n 4..5 --points 3 --tol 0.1 --rotations 2 --threads 1";
  const Result first = run(0, sweep + " --out rec", "MAGCHAIN_SWEEP_KILL_AFTER=2");
  ASSERT_NE(first.code, 0) << describe(first);
  const Result viscosity = run(2, "sweep --resume rec --set fluid.viscosity=0.3");
  EXPECT_EQ(viscosity.code, 2) << describe(viscosity);
  EXPECT_TRUE(contains(viscosity.err, "fluid.viscosity is 0.3 here, 0.2 in ")) << viscosity.err;
  EXPECT_TRUE(contains(viscosity.err, "rec/sweep.json")) << viscosity.err;
  const Result points = run(0, "sweep fig5_sweep --resume rec --points 2");
  EXPECT_EQ(points.code, 2) << describe(points);
  EXPECT_TRUE(contains(points.err, "--points is 2 here, 3 in ")) << points.err;
  const Result fresh = run(0, sweep + " --out rec");
  EXPECT_EQ(fresh.code, 2) << describe(fresh);
  EXPECT_TRUE(contains(fresh.err, "holds a sweep already")) << fresh.err;
  EXPECT_EQ(lines(slurp(cwd_ / "rec" / "trials.jsonl")).size(), 2u) << "the record is untouched";
}

}  // namespace
