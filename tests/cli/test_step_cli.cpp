// `magchain step` through a real child process: a script on its standard input, one JSON
// reply line per command on its standard output. Stepping, changing omega, rendering,
// errors that do not end the session, save and a second session continuing from the
// checkpoint file with the same bits, bad input refused with exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct Session {
  int code = -1;
  std::vector<json> replies;
  std::string out, err;
};

using magchain::test::slurp;

class StepCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("magchain_step_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `magchain step ARGS` in dir_ with `script` on its standard input.
  Session run(const std::string& args, const std::string& script) {
    const fs::path in = dir_ / "script.txt", out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::ofstream(in) << script;
    const std::string cmd = "cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' step " + args + " <'" +
                            in.string() + "' >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    Session s;
    s.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    s.out = slurp(out);
    s.err = slurp(err);
    std::istringstream lines(s.out);
    std::string line;
    while (std::getline(lines, line)) {
      try {
        s.replies.push_back(json::parse(line));
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not one JSON object per line: " << line << ": " << e.what();
      }
    }
    return s;
  }

  fs::path dir_;
};

std::string describe(const Session& s) { return "exit " + std::to_string(s.code) + "\n" + s.out + "\n" + s.err; }

}  // namespace

TEST_F(StepCli, AScriptedSessionStepsChangesOmegaAndRenders) {
  const std::string script =
      "status\n"
      "step 40\n"
      "frame\n"
      "# a comment and a blank line get no reply\n"
      "\n"
      "set omega_ratio 2.5\n"
      "step 25\n"
      "frame\n"
      "run-to 30\n"
      "render frame.png --view fig4 --size 320x240\n"
      "render fig2.png --size 320x240 --no-overlay\n"
      "set nonsense 1\n"
      "set fluid.viscosity 0.3\n"
      "step many\n"
      "render bad.png --view nope\n"
      "bogus\n"
      "run-to 1e30\n"
      "step 100000000000000\n"
      "status\n"
      "quit\n"
      "step 5\n";
  const Session s = run("quick", script);
  ASSERT_EQ(s.code, 0) << describe(s);
  ASSERT_EQ(s.replies.size(), 18u) << describe(s) << "\n(one reply per command up to quit)";
  const auto& st0 = s.replies[0];
  ASSERT_TRUE(st0["ok"].get<bool>()) << st0;
  const double dt = st0["dt"], w0 = st0["omega"], wc = st0["omega_c_eq27"];
  EXPECT_EQ(st0["step"], 0);
  EXPECT_EQ(st0["model"], "stokes");
  EXPECT_NEAR(w0 / wc, 1.6, 1e-12);  // quick.toml: omega_ratio = 1.6

  // step 40: 40 steps, t = 40 dt, the field turned by omega t.
  const auto& s1 = s.replies[1];
  EXPECT_TRUE(s1["ok"].get<bool>()) << s1;
  EXPECT_EQ(s1["cmd"], "step");
  EXPECT_EQ(s1["steps"], 40);
  EXPECT_EQ(s1["step"], 40);
  EXPECT_NEAR(s1["t"].get<double>(), 40 * dt, 1e-12 * 40 * dt);
  EXPECT_NEAR(s1["field_phase"].get<double>(), w0 * 40 * dt, 1e-13);

  const auto& f1 = s.replies[2];
  EXPECT_EQ(f1["step"], 40);
  ASSERT_EQ(f1["beads"]["x"].size(), 7u);
  ASSERT_EQ(f1["beads"]["v"].size(), 7u);
  EXPECT_EQ(f1["fragments"], 1);
  EXPECT_EQ(f1["path"].size(), 7u);
  // The chain follows the field with a lag: a small positive central angle.
  EXPECT_GT(f1["central_angle"].get<double>(), 0.0);
  EXPECT_LT(f1["central_angle"].get<double>(), 0.5);

  // set omega_ratio 2.5: the new omega; the phase goes on from where it was.
  const auto& set = s.replies[3];
  ASSERT_TRUE(set["ok"].get<bool>()) << set;
  const double w1 = set["omega"];
  EXPECT_NEAR(w1, 2.5 * wc, 1e-15);
  EXPECT_EQ(set["field_phase"], s1["field_phase"]);
  const auto& s2 = s.replies[4];
  EXPECT_EQ(s2["step"], 65);
  EXPECT_NEAR(s2["t"].get<double>(), 65 * dt, 1e-12 * 65 * dt);
  EXPECT_NEAR(s2["field_phase"].get<double>(), w0 * 40 * dt + w1 * 25 * dt, 1e-13);
  const auto& f2 = s.replies[5];
  EXPECT_EQ(f2["omega"], w1);
  EXPECT_NE(f2["beads"]["x"], f1["beads"]["x"]);

  // run-to 30: the step nearest t = 30.
  const auto& rt = s.replies[6];
  const double t30 = rt["t"];
  EXPECT_LE(std::abs(t30 - 30), 0.5 * dt + 1e-12) << rt;
  EXPECT_EQ(rt["steps"].get<int>(), rt["step"].get<int>() - 65);

  // Two renders: PNGs of the requested size, not blank, different views differ.
  for (int k : {7, 8}) {
    ASSERT_TRUE(s.replies[k]["ok"].get<bool>()) << s.replies[k];
    EXPECT_EQ(s.replies[k]["width"], 320);
    EXPECT_EQ(s.replies[k]["height"], 240);
  }
  const magchain::Image a = magchain::read_png((dir_ / "frame.png").string());
  const magchain::Image b = magchain::read_png((dir_ / "fig2.png").string());
  EXPECT_EQ(a.width, 320);
  EXPECT_EQ(a.height, 240);
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    std::uint32_t c;
    std::memcpy(&c, &a.rgba[i], 4);
    colours.insert(c);
  }
  EXPECT_GT(colours.size(), 10u) << "the fig4 frame is blank";
  EXPECT_NE(a.rgba, b.rgba);

  // Errors answer ok: false naming what is wrong, and the session goes on.
  auto error_of = [&](int k) {
    EXPECT_FALSE(s.replies[k]["ok"].get<bool>()) << s.replies[k];
    return s.replies[k].value("error", std::string());
  };
  EXPECT_NE(error_of(9).find("unknown key \"nonsense\""), std::string::npos);
  EXPECT_NE(error_of(10).find("fluid.viscosity cannot be changed"), std::string::npos);
  EXPECT_NE(error_of(11).find("\"many\" is not a number of steps"), std::string::npos);
  EXPECT_NE(error_of(12).find("render.view"), std::string::npos);
  EXPECT_NE(error_of(13).find("unknown command \"bogus\""), std::string::npos);
  // A run length that `run` refuses (more than 1e11 steps) is refused, not stepped for days.
  EXPECT_NE(error_of(14).find("more than 1e11"), std::string::npos);
  EXPECT_NE(error_of(15).find("more than 1e11"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
  const auto& st1 = s.replies[16];
  EXPECT_EQ(st1["step"], rt["step"]) << "failed commands do not step";
  EXPECT_EQ(st1["omega"], w1);
  EXPECT_EQ(s.replies[17]["cmd"], "quit");
}

TEST_F(StepCli, ASavedSessionContinuesWithTheSameBits) {
  // One session: steps, a new omega, save, more steps. A second session from the file
  // takes the same steps: the same state to the last bit, breakups included.
  const Session a = run("quick -q",
                        "step 1500\nset omega 0.0041\nstep 7\nsave run.ckpt\nstep 1600\nframe\nstatus\n");
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(a.replies.size(), 7u) << describe(a);
  ASSERT_TRUE(a.replies[3]["ok"].get<bool>()) << a.replies[3];
  EXPECT_GT(a.replies[3]["bytes"].get<int>(), 900);
  ASSERT_TRUE(fs::exists(dir_ / "run.ckpt"));
  const Session b = run("run.ckpt -q", "status\nstep 1600\nframe\nstatus\n");
  ASSERT_EQ(b.code, 0) << describe(b);
  ASSERT_EQ(b.replies.size(), 4u) << describe(b);
  EXPECT_EQ(b.replies[0]["step"], 1507);
  EXPECT_EQ(b.replies[0]["omega"], 0.0041);
  EXPECT_EQ(b.replies[0]["started_from"], "checkpoint");
  const json& fa = a.replies[5];
  const json& fb = b.replies[2];
  EXPECT_EQ(fb["step"], 3107);
  EXPECT_EQ(fb["t"], fa["t"]);
  EXPECT_EQ(fb["field_phase"], fa["field_phase"]);
  EXPECT_EQ(fb["beads"], fa["beads"]);  // 17 significant digits: the same doubles
  EXPECT_EQ(fb["central_angle"], fa["central_angle"]);
  EXPECT_EQ(b.replies[3]["breakups"], a.replies[6]["breakups"]);
  EXPECT_EQ(b.replies[3]["reattachments"], a.replies[6]["reattachments"]);
  EXPECT_GT(a.replies[6]["breakups"].get<int>(), 0) << "the quick chain breaks by step 3107";
}

TEST_F(StepCli, EndOfInputEndsTheSessionAndBadStartsAreRefused) {
  const Session eof = run("quick", "step 3\n");
  EXPECT_EQ(eof.code, 0) << describe(eof);
  EXPECT_EQ(eof.replies.size(), 1u);

  const Session missing = run("no_such_scenario", "");
  EXPECT_EQ(missing.code, 2) << describe(missing);
  EXPECT_NE(missing.err.find("no_such_scenario"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.replies.empty());

  const Session badkey = run("quick --set field.omegga=1", "");
  EXPECT_EQ(badkey.code, 2) << describe(badkey);
  EXPECT_NE(badkey.err.find("field.omegga"), std::string::npos) << badkey.err;

  ASSERT_EQ(run("quick -q", "step 20\nsave s.ckpt\n").code, 0);
  const Session physics = run("s.ckpt --set fluid.viscosity=0.5", "");
  EXPECT_EQ(physics.code, 2) << describe(physics);
  EXPECT_NE(physics.err.find("fluid.viscosity: cannot be changed when starting from a saved state"),
            std::string::npos)
      << physics.err;

  // A damaged checkpoint file: the checksum names the offset.
  std::string bytes = slurp(dir_ / "s.ckpt");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  std::ofstream(dir_ / "bad.ckpt", std::ios::binary) << bytes;
  const Session damaged = run("bad.ckpt", "");
  EXPECT_EQ(damaged.code, 2) << describe(damaged);
  EXPECT_NE(damaged.err.find("checksum mismatch"), std::string::npos) << damaged.err;
  EXPECT_NE(damaged.err.find("byte " + std::to_string(bytes.size() - 4)), std::string::npos) << damaged.err;

  // Cut short.
  std::ofstream(dir_ / "short.ckpt", std::ios::binary) << bytes.substr(0, 40);
  const Session cut = run("short.ckpt", "");
  EXPECT_EQ(cut.code, 2) << describe(cut);
  EXPECT_NE(cut.err.find("truncated"), std::string::npos) << cut.err;

  // Empty, or with its magic number gone: not read as a scenario (whose TOML or key
  // errors would say nothing about the file being a damaged saved state).
  std::ofstream(dir_ / "empty.ckpt", std::ios::binary).flush();
  std::ofstream(dir_ / "garbage.mcs", std::ios::binary) << "\xff\xfe not a stream";
  for (const char* file : {"empty.ckpt", "garbage.mcs"}) {
    const Session r = run(file, "");
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_NE(r.err.find(std::string(file) + ": byte 0: not a state stream nor a checkpoint file"), std::string::npos)
        << r.err;
  }
}
