#include "app/pipeline/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>

namespace magchain {

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double fraction, std::int64_t steps) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_start = std::chrono::duration<double>(now - start_).count();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_start < 2.0 || since_last < (tty_ ? 0.5 : 5.0)) return;
  last_ = now;
  const double eta = fraction > 0 ? since_start * (1 - fraction) / fraction : 0;
  const std::string line =
      fmt::format("{}: {:5.1f}%  {} steps  {:.0f} steps/s  ETA {:.1f} s", label_, 100 * fraction,
                  steps, static_cast<double>(steps) / since_start, eta);
  if (tty_)
    fmt::print(stderr, "\r{}   ", line);
  else
    fmt::print(stderr, "{}\n", line);
  shown_ = true;
}

void Progress::finish() {
  if (shown_ && tty_) fmt::print(stderr, "\n");
}

}  // namespace magchain
