// Every output path of the program refuses what stands there when it is not a regular
// file (a FIFO, a unix socket, a device node, a folder), naming it, and never blocks on it
// nor renames over it: step's save and render, run --out, play --out, sweep --out,
// theory --ode. The "device" is a symbolic link to /dev/null in the test's folder: the
// program follows it and refuses; the test itself only stats /dev/null (a rename over the
// link would replace the link, never the device). Each child runs under `timeout`, so a
// program that blocks on a FIFO fails the test (exit 124) instead of hanging it.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/support/program.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using magchain::test::describe;
using magchain::test::slurp;
using Result = magchain::test::ProgramResult;
const auto quote = magchain::test::shell_quote;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class OutputTargets : public testing::Test {
 protected:
  void SetUp() override { dir_ = magchain::test::make_temp_dir("magchain_targets_"); }
  void TearDown() override {
    for (int fd : sockets_) ::close(fd);
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  // `magchain ARGS` in dir_ with `input` on its standard input, killed after 20 s
  // (timeout's exit code 124 then tells that it blocked).
  Result run(const std::string& args, const std::string& input = "") {
    const fs::path in = dir_ / "stdin.txt", out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::ofstream(in) << input;
    return magchain::test::run_shell_to_files("cd " + quote(dir_.string()) +
                                                  " && timeout -s KILL 20 " + quote(MAGCHAIN_BIN) +
                                                  " " + args + " <" + quote(in.string()),
                                              out, err);
  }

  void make_fifo(const fs::path& p) {
    ASSERT_EQ(::mkfifo(p.c_str(), 0644), 0) << p << ": " << std::strerror(errno);
  }
  // A listening unix socket at p (closed at the end of the test).
  void make_socket(const fs::path& p) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockets_.push_back(fd);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    ASSERT_LT(p.string().size(), sizeof a.sun_path) << p;
    std::strcpy(a.sun_path, p.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0)
        << p << ": " << std::strerror(errno);
    ASSERT_EQ(::listen(fd, 1), 0);
  }
  // A link to /dev/null (checked to be a character device, by stat only).
  void make_device_link(const fs::path& p) {
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    ASSERT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null is not a character device here";
    fs::create_symlink("/dev/null", p);
  }

  static bool is_fifo(const fs::path& p) { return fs::is_fifo(fs::symlink_status(p)); }
  static bool is_socket(const fs::path& p) { return fs::is_socket(fs::symlink_status(p)); }
  static bool is_link_to_dev_null(const fs::path& p) {
    std::error_code ec;
    return fs::is_symlink(fs::symlink_status(p)) && fs::read_symlink(p, ec) == "/dev/null";
  }

  fs::path dir_;
  std::vector<int> sockets_;
};

std::vector<json> replies_of(const std::string& out) {
  std::vector<json> replies;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) replies.push_back(json::parse(line, nullptr, false));
  return replies;
}

}  // namespace

// step: save and render to a FIFO, a socket, a device (link) and a folder are each
// answered with an error naming the path and what it is; the session goes on (a save to a
// regular file after them works), nothing is renamed over them, no temporary is left.
TEST_F(OutputTargets, StepSaveAndRenderRefuseNonRegularTargets) {
  make_fifo(dir_ / "fifo");
  make_socket(dir_ / "sock");
  make_device_link(dir_ / "dev");
  fs::create_directories(dir_ / "folder");
  const std::vector<std::pair<std::string, std::string>> targets = {
      {"fifo", "is a FIFO (named pipe), not a regular file"},
      {"sock", "is a socket, not a regular file"},
      {"dev", "is a character device, not a regular file"},
      {"folder", "is a folder, not a regular file"}};
  std::string script;
  for (const auto& t : targets)
    script += "save " + t.first + "\nrender " + t.first + " --size 64x48\n";
  script += "save good.mcsave\nquit\n";
  const Result r = run("step quick -q", script);
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::vector<json> replies = replies_of(r.out);
  ASSERT_EQ(replies.size(), 2 * targets.size() + 2) << describe(r);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    for (std::size_t k = 0; k < 2; ++k) {
      const json& reply = replies[2 * i + k];
      const std::string cmd = k == 0 ? "save" : "render";
      EXPECT_EQ(reply.value("ok", true), false) << reply.dump();
      EXPECT_EQ(reply.value("error", ""), cmd + ": " + targets[i].first + ": " + targets[i].second +
                                              ": refusing to write there")
          << reply.dump();
    }
    EXPECT_FALSE(fs::exists(dir_ / (targets[i].first + ".tmp"))) << targets[i].first;
  }
  EXPECT_EQ(replies[2 * targets.size()].value("ok", false), true)
      << replies[2 * targets.size()].dump();
  EXPECT_TRUE(fs::is_regular_file(dir_ / "good.mcsave"));
  EXPECT_TRUE(is_fifo(dir_ / "fifo"));
  EXPECT_TRUE(is_socket(dir_ / "sock"));
  EXPECT_TRUE(is_link_to_dev_null(dir_ / "dev"));
  EXPECT_TRUE(fs::is_directory(dir_ / "folder"));
}

// A FIFO or socket at PATH.tmp (the checkpoint's temporary) is refused too, unopened.
TEST_F(OutputTargets, StepSaveRefusesAFifoAtItsTemporaryName) {
  make_fifo(dir_ / "state.tmp");
  const Result r = run("step quick -q", "save state\nquit\n");
  ASSERT_EQ(r.code, 0) << describe(r);
  const std::vector<json> replies = replies_of(r.out);
  ASSERT_GE(replies.size(), 1u) << describe(r);
  EXPECT_EQ(replies[0].value("ok", true), false) << replies[0].dump();
  EXPECT_TRUE(contains(replies[0].value("error", ""), "state.tmp: is a FIFO (named pipe)"))
      << replies[0].dump();
  EXPECT_FALSE(fs::exists(dir_ / "state"));
  EXPECT_TRUE(is_fifo(dir_ / "state.tmp"));
}

// run --out: a FIFO, socket or device where the run writes a file is refused before the run.
TEST_F(OutputTargets, RunRefusesNonRegularOutputFilesUpFront) {
  struct Case {
    const char* file;
    const char* kind;
  };
  for (const Case c :
       {Case{"series.csv", "a FIFO (named pipe)"}, Case{"summary.json", "a socket"},
        Case{"run.mcs", "a character device"}, Case{"bonds.csv", "a FIFO (named pipe)"}}) {
    const fs::path o = dir_ / (std::string("o_") + c.file);
    fs::create_directories(o);
    const std::string kind = c.kind;
    if (kind == "a socket")
      make_socket(o / c.file);
    else if (kind == "a character device")
      make_device_link(o / c.file);
    else
      make_fifo(o / c.file);
    const Result r = run("run quick --no-frames -q --out " + quote(o.string()));
    EXPECT_EQ(r.code, 2) << c.file << "\n" << describe(r);
    EXPECT_TRUE(
        contains(r.err, std::string(c.file) + " is " + c.kind + ", where the run writes a file"))
        << r.err;
    EXPECT_FALSE(fs::is_regular_file(fs::symlink_status(o / c.file))) << c.file;
  }
}

// A frame's name taken by a FIFO (play --out): refused naming the file, not blocked on, and
// the FIFO is still there (no temporary renamed over it).
TEST_F(OutputTargets, PlayOutRefusesAFifoAtAFramesName) {
  ASSERT_EQ(run("run quick --no-frames -q --out o --set time.rotations=0.05").code, 0);
  fs::create_directories(dir_ / "frames");
  make_fifo(dir_ / "frames" / "frame_000000.png");
  const Result r = run("play o/run.mcs --out frames --frame 0 --size 64x48");
  EXPECT_NE(r.code, 0) << describe(r);
  EXPECT_NE(r.code, 124) << "play blocked on the FIFO\n" << describe(r);
  EXPECT_TRUE(contains(r.err, "frame_000000.png: is a FIFO (named pipe), not a regular file"))
      << r.err;
  EXPECT_TRUE(is_fifo(dir_ / "frames" / "frame_000000.png"));
  EXPECT_FALSE(fs::exists(dir_ / "frames" / "frame_000000.png.part"));
}

// sweep --out: its log taken by a FIFO is refused before any trial runs.
TEST_F(OutputTargets, SweepOutRefusesAFifoAtItsLog) {
  fs::create_directories(dir_ / "s");
  make_fifo(dir_ / "s" / "trials.jsonl");
  const Result r = run("sweep quick --n 3..3 --out s");
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "trials.jsonl: is a FIFO (named pipe), not a regular file")) << r.err;
  EXPECT_TRUE(is_fifo(dir_ / "s" / "trials.jsonl"));
}

// theory --ode to a FIFO or a device: refused naming it, exit 2.
TEST_F(OutputTargets, TheoryOdeRefusesAFifoAndADevice) {
  make_fifo(dir_ / "ode.csv");
  make_device_link(dir_ / "dev.csv");
  for (const char* target : {"ode.csv", "dev.csv"}) {
    const Result r = run(std::string("theory quick --ode ") + target);
    EXPECT_EQ(r.code, 2) << target << "\n" << describe(r);
    EXPECT_TRUE(contains(r.err, std::string("--ode ") + target + ": is a")) << r.err;
  }
  EXPECT_TRUE(is_fifo(dir_ / "ode.csv"));
  EXPECT_TRUE(is_link_to_dev_null(dir_ / "dev.csv"));
}
