// `magchain serve`: the live view over HTTP, through a real child process and an HTTP
// client. Its newest frame is the picture `play --out` renders of that frame (the same
// renderer, history and look); it follows a stream that grows; Ctrl-C ends it (exit 0);
// a port that is taken is refused naming it.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "render/image.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
extern "C" char** environ;

namespace {

using magchain::test::slurp;

int run_shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Serve : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("magchain_serve_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    stop();
    fs::remove_all(dir_);
  }
  int magchain(const std::string& args) {
    return run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " >/dev/null 2>'" +
                     (dir_ / "err.txt").string() + "'");
  }
  // The standard output of `magchain ARGS`.
  std::string output_of(const std::string& args) {
    run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " >out.txt 2>/dev/null");
    return slurp(dir_ / "out.txt");
  }
  // The number of frames of a stream, from its index.
  std::int64_t frames_of(const std::string& stream) {
    return static_cast<std::int64_t>(nlohmann::json::parse(output_of("play " + stream + " --info --json"))["frames"].size());
  }
  // Starts `magchain serve ARGS --port 0` and returns the port it printed (0: none in 20 s).
  int start(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && exec '" MAGCHAIN_BIN "' serve " + args +
                            " --port 0 >serve.out 2>serve.err";
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) return 0;
    const std::regex url(R"(http://127\.0\.0\.1:([0-9]+)/)");
    for (int i = 0; i < 200; ++i) {
      std::smatch m;
      const std::string out = slurp(dir_ / "serve.out");
      if (std::regex_search(out, m, url)) return std::stoi(m[1].str());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return 0;
  }
  // SIGINT, as Ctrl-C; the exit code (-1: it did not end).
  int stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // status.json once its frame is `frame` (or the last answer after 20 s).
  nlohmann::json status_at(httplib::Client& c, std::int64_t frame) {
    nlohmann::json s;
    for (int i = 0; i < 200; ++i) {
      if (auto res = c.Get("/status.json"); res && res->status == 200) {
        s = nlohmann::json::parse(res->body);
        if (s["frame"].get<std::int64_t>() == frame) return s;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return s;
  }
  fs::path dir_;
  pid_t pid_ = -1;
};

}  // namespace

TEST_F(Serve, TheNewestFrameIsWhatPlayRendersOfIt) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1"), 0) << slurp(dir_ / "err.txt");
  const std::string look = " --size 320x240 --view fig4";
  const int port = start("run/run.mcs" + look);
  ASSERT_GT(port, 0) << slurp(dir_ / "serve.err");
  httplib::Client c("127.0.0.1", port);
  const std::int64_t last = frames_of("run/run.mcs") - 1;
  const nlohmann::json s = status_at(c, last);
  ASSERT_EQ(s["frame"], last) << s.dump();
  EXPECT_EQ(s["indexed"], true);
  EXPECT_EQ(s["frames"], last + 1);
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("status.json"), std::string::npos);
  auto png = c.Get("/frame.png");
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  std::ofstream(dir_ / "served.png", std::ios::binary) << png->body;
  ASSERT_EQ(magchain("play run/run.mcs --out played --frame " + std::to_string(last) + look), 0);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(last));
  const magchain::Image served = magchain::read_png((dir_ / "served.png").string());
  const magchain::Image played = magchain::read_png((dir_ / "played" / name).string());
  EXPECT_EQ(served.width, 320);
  EXPECT_EQ(served.height, 240);
  EXPECT_TRUE(served.rgba == played.rgba) << "the served frame differs from play's";
  EXPECT_EQ(stop(), 0);
  EXPECT_NE(slurp(dir_ / "serve.out").find("serve: stopped"), std::string::npos) << slurp(dir_ / "serve.out");
}

// A stream that grows (here: a cut-off stream completed underneath the server, as a run
// writes it) is followed to its newest frame.
TEST_F(Serve, AGrowingStreamIsFollowed) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1"), 0);
  const std::string whole = slurp(dir_ / "run" / "run.mcs");
  fs::create_directories(dir_ / "live");
  std::ofstream(dir_ / "live" / "run.mcs", std::ios::binary) << whole.substr(0, whole.size() / 3);
  const int port = start("live/run.mcs --size 160x120");
  ASSERT_GT(port, 0) << slurp(dir_ / "serve.err");
  httplib::Client c("127.0.0.1", port);
  nlohmann::json early;
  for (int i = 0; i < 200 && !(early.contains("frame") && early["frame"].get<int>() >= 0); ++i) {
    if (auto res = c.Get("/status.json"); res) early = nlohmann::json::parse(res->body);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(early["frame"].get<int>(), 0) << early.dump();
  EXPECT_EQ(early["indexed"], false);
  std::ofstream(dir_ / "live" / "run.mcs", std::ios::binary | std::ios::app) << whole.substr(whole.size() / 3);
  const std::int64_t frames = frames_of("run/run.mcs");
  const nlohmann::json s = status_at(c, frames - 1);
  EXPECT_EQ(s["frame"], frames - 1) << s.dump();
  EXPECT_GT(frames - 1, early["frame"].get<std::int64_t>());
  EXPECT_EQ(stop(), 0);
}

TEST_F(Serve, ATakenPortOrAMissingStreamIsRefused) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.05"), 0);
  const int port = start("run/run.mcs --size 160x120");
  ASSERT_GT(port, 0);
  // (timeout: a second server that shared the port would serve until killed)
  EXPECT_EQ(run_shell("cd '" + dir_.string() + "' && timeout 20 '" MAGCHAIN_BIN "' serve run/run.mcs --port " +
                      std::to_string(port) + " >/dev/null 2>err.txt"),
            2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("--port " + std::to_string(port) + ": cannot listen there"),
            std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_EQ(magchain("serve nothere/run.mcs --timeout 0.3"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("nothere/run.mcs: cannot open"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_EQ(magchain("serve run/run.mcs --set fluid.dx=1"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("only render.* keys"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_EQ(stop(), 0);
}
