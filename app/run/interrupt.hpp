// Ctrl-C (SIGINT) and SIGTERM (kill, a batch system's time limit) end a run the same
// way: the outputs are closed and summarised; the exit is 128 + the signal's number.
#pragma once

namespace magchain {

// Catches both signals while it lives (one at a time: a run's), then restores the
// handlers that were there before.
class RunInterrupt {
 public:
  RunInterrupt();
  ~RunInterrupt();
  RunInterrupt(const RunInterrupt&) = delete;
  RunInterrupt& operator=(const RunInterrupt&) = delete;

  // Whether a signal came (read between steps by the sample hook).
  static bool requested();
  // The process's exit code for a run that ended with `code`: kExitInterrupted becomes
  // 128 + SIGTERM when SIGTERM ended it.
  static int exit_code(int code);

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace magchain
