// A figure of the machine a benchmark ran on, to compare benchmark figures across
// machines: how many dependent integer additions a core retires per second (one per
// cycle on the x86-64 cores we know, so about the clock frequency the process gets,
// throttling and time-sharing by a hypervisor included).
#pragma once
#include <chrono>
#include <cmath>
#include <cstdint>

namespace magchain::bench {

// Dependent additions per second over about 0.3 s; NaN where it is not measured (not x86-64).
inline double dependent_adds_per_second() {
#if defined(__x86_64__)
  std::uint64_t x = 0;
  const std::int64_t n = 200'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < n; ++k) asm volatile("add $1, %0" : "+r"(x));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return x == static_cast<std::uint64_t>(n) && s > 0 ? static_cast<double>(n) / s : NAN;
#else
  return NAN;
#endif
}

}  // namespace magchain::bench
