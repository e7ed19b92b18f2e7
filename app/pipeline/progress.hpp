// Progress with an ETA on stderr, for runs longer than a couple of seconds.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace magchain {

class Progress {
 public:
  Progress(std::string label, bool enabled);
  // fraction in [0, 1]; steps taken so far.
  void update(double fraction, std::int64_t steps);
  void finish();
  double elapsed() const;

 private:
  std::string label_;
  bool enabled_, tty_, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace magchain
