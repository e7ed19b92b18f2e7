// A test fixture for the commands that serve HTTP (`magchain serve`, `magchain live`): a
// fresh folder per test, the command started in it as a child process with --port 0
// (its standard output and error in NAME.out and NAME.err), the port it printed, and
// SIGINT (Ctrl-C) to end it.
#pragma once
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>

#include "tests/support/files.hpp"

extern "C" char** environ;

namespace magchain::test {

class ServedProgram : public ::testing::Test {
 protected:
  explicit ServedProgram(std::string command) : command_(std::move(command)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("magchain_" + command_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    stop();
    std::filesystem::remove_all(dir_);
  }
  // `magchain ARGS` run to its end in the folder (stderr in err.txt); its exit code.
  int magchain(const std::string& args) {
    const int status = std::system(("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args +
                                    " >/dev/null 2>'" + (dir_ / "err.txt").string() + "'")
                                       .c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Starts `magchain COMMAND ARGS --port 0` and returns the port it printed (0: none in 20 s).
  int start(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && exec '" MAGCHAIN_BIN "' " + command_ +
                            " " + args + " --port 0 >" + command_ + ".out 2>" + command_ + ".err";
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
      return 0;
    const std::regex url(R"(http://127\.0\.0\.1:([0-9]+)/)");
    for (int i = 0; i < 200; ++i) {
      std::smatch m;
      const std::string out = slurp(dir_ / (command_ + ".out"));
      if (std::regex_search(out, m, url)) return std::stoi(m[1].str());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return 0;
  }
  // A second `magchain COMMAND ARGS` on the port this one serves is refused: exit 2,
  // naming the port (under timeout: a second server that shared the port would serve
  // until killed).
  void expect_the_taken_port_refused(int port, const std::string& args) {
    const int status =
        std::system(("cd '" + dir_.string() + "' && timeout 20 '" MAGCHAIN_BIN "' " + command_ +
                     " " + args + " --port " + std::to_string(port) + " >/dev/null 2>err.txt")
                        .c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
    const std::string err = slurp(dir_ / "err.txt");
    EXPECT_NE(err.find("--port " + std::to_string(port) + ": cannot listen there"),
              std::string::npos)
        << err;
  }
  // SIGINT, as Ctrl-C; the exit code (-1: it did not end, or was not started).
  int stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string command_;
  std::filesystem::path dir_;
  pid_t pid_ = -1;
};

}  // namespace magchain::test
