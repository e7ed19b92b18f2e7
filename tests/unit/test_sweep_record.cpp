// The record of a resumable sweep (app/sweep_record.hpp): what it keeps, how it reads a
// log cut by a kill, and what it refuses, each refusal naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/sweep/sweep_record.hpp"

namespace magchain {
namespace {

namespace fs = std::filesystem;

class SweepRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("magchain_sweep_record_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static nlohmann::json header() {
    return {{"format", kSweepFormat},
            {"version", kSweepFormatVersion},
            {"scenario", "/x/fig5_sweep.toml"},
            {"overrides", nlohmann::json::array()},
            {"sweep", {{"n", "4..8"}, {"points", 3}}},
            {"params", {{"fluid.viscosity", 0.2}, {"fluid.model", "stokes"}}}};
  }
  static TrialOutcome trial(int N, double ratio, bool broke) {
    TrialOutcome t;
    t.N = N;
    t.ratio = ratio;
    t.broke = broke;
    t.wall_s = 0.25;
    t.summary = {{"steps", 1234}};
    return t;
  }
  std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(SweepRecordTest, KeepsTrialsToTheBit) {
  const double ratio = 0.1 + 0.2;  // 0.30000000000000004
  {
    SweepRecord r = SweepRecord::create(dir_, header());
    r.append(trial(5, ratio, true));
    r.append(trial(6, 2.0 / 3.0, false));
  }
  const SweepRecord r = SweepRecord::open(dir_);
  EXPECT_EQ(r.header(), header());
  ASSERT_EQ(r.trials().size(), 2u);
  EXPECT_EQ(r.trials()[0].N, 5);
  EXPECT_EQ(r.trials()[0].ratio, ratio);
  EXPECT_TRUE(r.trials()[0].broke);
  EXPECT_EQ(r.trials()[1].ratio, 2.0 / 3.0);
  EXPECT_FALSE(r.trials()[1].broke);
  EXPECT_EQ(r.trials()[1].summary["steps"], 1234);
  EXPECT_TRUE(r.notes().empty());
}

TEST_F(SweepRecordTest, DropsATornLastLineWithANoteAndAppendsAfterTheRest) {
  std::size_t whole = 0;
  {
    SweepRecord r = SweepRecord::create(dir_, header());
    r.append(trial(5, 0.75, true));
    whole = fs::file_size(dir_ / "trials.jsonl");
  }
  {
    std::ofstream log(dir_ / "trials.jsonl", std::ios::app | std::ios::binary);
    log << R"({"N":6,"ratio":0.8,"bro)";  // a kill in the middle of the write
  }
  {
    SweepRecord r = SweepRecord::open(dir_);
    ASSERT_EQ(r.trials().size(), 1u);
    ASSERT_EQ(r.notes().size(), 1u);
    EXPECT_NE(r.notes()[0].find("trials.jsonl: ignored the torn last line 2"), std::string::npos)
        << r.notes()[0];
    EXPECT_NE(r.notes()[0].find("byte offset " + std::to_string(whole)), std::string::npos)
        << r.notes()[0];
    EXPECT_EQ(fs::file_size(dir_ / "trials.jsonl"), whole) << "the torn part is cut off";
    r.append(trial(6, 0.8, false));
  }
  const SweepRecord r = SweepRecord::open(dir_);
  ASSERT_EQ(r.trials().size(), 2u);
  EXPECT_TRUE(r.notes().empty());
}

TEST_F(SweepRecordTest, RefusesABadLineBeforeTheLast) {
  { SweepRecord r = SweepRecord::create(dir_, header()); }
  {
    std::ofstream log(dir_ / "trials.jsonl", std::ios::app | std::ios::binary);
    log << "{\"N\":5,\"ratio\":0.75,\"broke\":true}\nnot "
           "json\n{\"N\":5,\"ratio\":0.8,\"broke\":true}\n";
  }
  try {
    SweepRecord::open(dir_);
    FAIL() << "a bad line in the middle is refused";
  } catch (const SweepRecordError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("trials.jsonl: line 2 (byte offset "), std::string::npos) << m;
  }
}

TEST_F(SweepRecordTest, RefusesAForeignOrMissingFolderNamingTheFile) {
  auto message = [&] {
    try {
      SweepRecord::open(dir_);
    } catch (const SweepRecordError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message().find("--resume " + dir_.string() + ": not a folder"), std::string::npos)
      << message();
  fs::create_directories(dir_);
  EXPECT_NE(message().find("cannot read " + (dir_ / "sweep.json").string()), std::string::npos)
      << message();
  std::ofstream(dir_ / "sweep.json") << "{\"name\": \"a run's summary\"}";
  EXPECT_NE(message().find((dir_ / "sweep.json").string() + ": not a magchain sweep record"),
            std::string::npos)
      << message();
  std::ofstream(dir_ / "sweep.json") << "\x28\xb5\x2f\xfd binary";
  EXPECT_NE(
      message().find((dir_ / "sweep.json").string() + ": not a magchain sweep record (not JSON"),
      std::string::npos)
      << message();
}

TEST_F(SweepRecordTest, RefusesToStartASecondSweepInTheSameFolder) {
  { SweepRecord r = SweepRecord::create(dir_, header()); }
  try {
    SweepRecord::create(dir_, header());
    FAIL() << "a second sweep in the folder is refused";
  } catch (const SweepRecordError& e) {
    EXPECT_NE(std::string(e.what()).find("holds a sweep already"), std::string::npos) << e.what();
  }
}

TEST(SweepHeader, NamesTheFirstKeyThatDiffers) {
  nlohmann::json a = {{"sweep", {{"n", "4..8"}, {"points", 3}}},
                      {"params", {{"fluid.viscosity", 0.2}, {"fluid.model", "stokes"}}}};
  EXPECT_EQ(header_difference(a, a, "F"), "");
  nlohmann::json b = a;
  b["params"]["fluid.viscosity"] = 0.3;
  EXPECT_EQ(header_difference(b, a, "F"), "fluid.viscosity is 0.3 here, 0.2 in F");
  nlohmann::json c = a;
  c["sweep"]["points"] = 2;
  EXPECT_EQ(header_difference(c, a, "F"), "--points is 2 here, 3 in F");
  nlohmann::json d = a;
  d["params"].erase("fluid.model");
  EXPECT_EQ(header_difference(d, a, "F"), "fluid.model is (none) here, stokes in F");
}

}  // namespace
}  // namespace magchain
