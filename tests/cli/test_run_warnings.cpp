// Warnings as state: the clamps that would act silently are counted (StepStats) and
// reported in summary.json, on the run's last console lines and in the `step` protocol's
// status reply. Scenarios built to overlap report them; a normal run reports zero.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using magchain::test::slurp;

// Two beads 0.2 a apart along a static field (omega = 0), strongly attracting (F0 = 10),
// no lubrication: at dt = 0.1 they close the gap in four steps. `extra` adds TOML lines.
std::string two_beads(const std::string& time, const std::string& extra) {
  return "name = \"overlap\"\n"
         "[beads]\ncount = 2\nradius = 1.0\nlayout = \"positions\"\n"
         "positions = [[-1.1, 0, 0], [1.1, 0, 0]]\n"
         "[fluid]\nmodel = \"stokes\"\ndynamics = \"overdamped\"\nviscosity = 0.2\n"
         "[magnetic]\nF0 = 10.0\n[field]\nomega = 0.0\n"
         "[lubrication]\nenabled = false\n" +
         time + extra;
}

class RunWarnings : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("magchain_warnings_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // magchain ARGS in dir_ (stdin from `input`); the exit code, stdout in out_.
  int magchain(const std::string& args, const std::string& input = "") {
    std::ofstream(dir_ / "in.txt") << input;
    const std::string cmd =
        "cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " <in.txt >out.txt 2>err.txt";
    const int status = std::system(cmd.c_str());
    out_ = slurp(dir_ / "out.txt");
    err_ = slurp(dir_ / "err.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  json summary(const std::string& folder) const {
    return json::parse(slurp(dir_ / folder / "summary.json"));
  }

  fs::path dir_;
  std::string out_, err_;
};

// The surface gaps of series.csv's rows after the first (the min_gap column).
std::vector<double> min_gaps_after_start(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::size_t column = 0;
  {
    std::istringstream h(line);
    std::string name;
    for (std::size_t k = 0; std::getline(h, name, ','); ++k)
      if (name == "min_gap") column = k;
  }
  std::vector<double> gaps;
  std::getline(in, line);  // t = 0
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t k = 0; k <= column; ++k) std::getline(row, cell, ',');
    gaps.push_back(std::stod(cell));
  }
  return gaps;
}

}  // namespace

TEST_F(RunWarnings, BeadsThatOverlapAreCountedAndReported) {
  // No repulsion: nothing keeps the beads apart, they pass into each other.
  std::ofstream(dir_ / "o.toml") << two_beads("[time]\ndt = 0.1\nduration = 1\n",
                                              "[repulsion]\nenabled = false\n");
  ASSERT_EQ(magchain("run o.toml --no-frames --out o"), 0) << err_;
  // A sample every step: the series says at which steps the beads overlapped.
  const auto gaps = min_gaps_after_start(slurp(dir_ / "o" / "series.csv"));
  ASSERT_EQ(gaps.size(), 10u);
  std::int64_t overlapped = 0;
  for (double g : gaps) overlapped += g < 0 ? 1 : 0;
  ASSERT_GT(overlapped, 0) << "the scenario no longer overlaps";
  const json s = summary("o"), w = s["warnings"];
  EXPECT_EQ(s["steps"].get<std::int64_t>(), 10);
  EXPECT_EQ(w["overlap_steps"].get<std::int64_t>(), overlapped);
  EXPECT_EQ(w["repulsion_clamp_steps"].get<std::int64_t>(), 0);  // repulsion is off
  EXPECT_NE(out_.find("warnings: beads overlapped at the end of " + std::to_string(overlapped) +
                      " of 10 steps"),
            std::string::npos)
      << out_;
}

TEST_F(RunWarnings, TheRepulsionClampIsCountedWhenAPairReachesContact) {
  // With repulsion, dt = 1 takes the pair past contact within the first step's midpoint
  // stage: the repulsion is evaluated at its clamped gap (and throws the beads apart).
  std::ofstream(dir_ / "c.toml") << two_beads("[time]\ndt = 1.0\nduration = 4\n", "");
  ASSERT_EQ(magchain("run c.toml --no-frames --out c -q"), 0) << err_;
  const json s = summary("c"), w = s["warnings"];
  EXPECT_EQ(s["steps"].get<std::int64_t>(), 4);
  EXPECT_EQ(w["repulsion_clamp_steps"].get<std::int64_t>(), 1);
  EXPECT_NE(out_.find("the repulsion was taken at its clamped gap"), std::string::npos) << out_;
}

TEST_F(RunWarnings, ANormalRunReportsZero) {
  ASSERT_EQ(magchain("run quick --no-frames --out q -q"), 0) << err_;
  const json s = summary("q");
  const json w = s["warnings"];
  EXPECT_GT(s["steps"].get<std::int64_t>(), 1000);
  for (const char* k :
       {"overlap_steps", "repulsion_clamp_steps", "min_gap_steps", "no_slip_limiter_steps",
        "no_slip_limited_particles", "split_steps", "forced_substeps"})
    EXPECT_EQ(w[k].get<std::int64_t>(), 0) << k;
  EXPECT_EQ(out_.find("warnings:"), std::string::npos) << out_;
}

TEST_F(RunWarnings, TheStepStatusReplyCarriesTheCounters) {
  std::ofstream(dir_ / "o.toml") << two_beads("[time]\ndt = 0.1\nduration = 1\n",
                                              "[repulsion]\nenabled = false\n");
  ASSERT_EQ(magchain("step o.toml", "status\nstep 10\nstatus\nquit\n"), 0) << err_;
  std::vector<json> replies;
  std::istringstream lines(out_);
  for (std::string line; std::getline(lines, line);) replies.push_back(json::parse(line));
  ASSERT_GE(replies.size(), 3u) << out_;
  EXPECT_EQ(replies[0]["warnings"]["overlap_steps"].get<std::int64_t>(), 0);
  // The same steps as the run above: the same count.
  ASSERT_EQ(magchain("run o.toml --no-frames --out o -q"), 0) << err_;
  const json run = summary("o")["warnings"];
  EXPECT_EQ(replies[2]["warnings"], run);
  EXPECT_GT(replies[2]["warnings"]["overlap_steps"].get<std::int64_t>(), 0);
}
