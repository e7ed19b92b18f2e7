// Work split into bands of rows, one a thread, for the two costly CPU parts of a Fig. 2
// field frame (the SPH slice field's sums and their colouring), so that they take a
// fraction of the time on several cores. Each row is done by one thread in the same
// order whatever the count, so the result is the same bits with any.
#pragma once
#include <algorithm>
#include <system_error>
#include <thread>
#include <vector>

namespace magchain {

inline constexpr int kMaxRowBandThreads = 4;

// The cores, up to kMaxRowBandThreads.
inline int row_band_threads() {
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, kMaxRowBandThreads);
}

// fn(lo, hi) for bands [lo, hi) covering [0, n), one a thread (threads of them, at most n),
// the first on the calling thread. The other
// threads are started for the call (tens of microseconds against milliseconds of work): no
// pool spins on a core once the work is done. A band whose thread cannot be started is done
// on the calling thread.
template <class Fn>
void for_row_bands(int n, Fn&& fn, int threads = row_band_threads()) {
  const int bands = std::max(1, std::min(threads, n));
  std::vector<std::thread> helpers;
  helpers.reserve(static_cast<std::size_t>(bands - 1));
  for (int b = 1; b < bands; ++b) {
    try {
      helpers.emplace_back([&fn, n, b, bands] { fn(n * b / bands, n * (b + 1) / bands); });
    } catch (const std::system_error&) {  // no thread to be had: this one does the band
      fn(n * b / bands, n * (b + 1) / bands);
    }
  }
  fn(0, n / bands);
  for (std::thread& t : helpers) t.join();
}

}  // namespace magchain
