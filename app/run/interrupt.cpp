#include "app/run/interrupt.hpp"

#include <atomic>
#include <csignal>

#include "app/commands/commands.hpp"

namespace magchain {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_run_signal(int sig) {
  g_signal = sig;
  g_interrupted = true;
}

}  // namespace

RunInterrupt::RunInterrupt() {
  g_interrupted = false;
  g_signal = 0;
  previous_int_ = std::signal(SIGINT, on_run_signal);
  previous_term_ = std::signal(SIGTERM, on_run_signal);
}

RunInterrupt::~RunInterrupt() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

bool RunInterrupt::requested() { return g_interrupted.load(); }

int RunInterrupt::exit_code(int code) {
  return code == kExitInterrupted && g_signal.load() == SIGTERM ? 128 + SIGTERM : code;
}

}  // namespace magchain
