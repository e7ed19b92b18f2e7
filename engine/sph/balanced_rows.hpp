// A pass's rows shared among its threads in contiguous ranges whose sizes follow how
// fast each thread went the last time. The two cores of a shared or virtual machine are
// often not equally fast (another guest on one of them, a frequency difference): measured
// on the 2-core machine of docs/performance.md, one core ran the same rows up to 17 %
// slower, and with equal halves the other waited that long at the end of every pass.
// Each row's result is computed by the same operations whichever thread takes it, so
// moving the boundary changes the speed, never the bits.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace magchain::sph {

class BalancedRows {
 public:
  // Calls body(i0, i1) on blocks of rows [i0, i1) (at most kBlock rows, in ascending
  // order within a thread) covering [0, n), on `threads` OpenMP threads.
  template <class Body>
  void run(std::int64_t n, int threads, Body&& body) {
    const std::int64_t blocks = (n + kBlock - 1) / kBlock;
    if (threads <= 1 || blocks < 2 * threads) {
      for (std::int64_t b = 0; b < blocks; ++b) body(b * kBlock, std::min(n, (b + 1) * kBlock));
      return;
    }
    std::vector<double> seconds(static_cast<std::size_t>(threads), 0.0);
    std::vector<std::int64_t> bounds;
#pragma omp parallel num_threads(threads)
    {
#pragma omp single
      {
        const auto team = static_cast<std::size_t>(omp_get_num_threads());
        if (share_.size() != team) share_.assign(team, 1.0 / static_cast<double>(team));
        bounds = boundaries(share_, blocks);
      }  // the barrier at its end: every thread sees the bounds
      const int t = omp_get_thread_num();
      const double t0 = omp_get_wtime();
      for (std::int64_t b = bounds[t]; b < bounds[t + 1]; ++b)
        body(b * kBlock, std::min(n, (b + 1) * kBlock));
      seconds[static_cast<std::size_t>(t)] = omp_get_wtime() - t0;
    }
    seconds.resize(share_.size());
    share_ = next_shares(share_, bounds, seconds);
  }

  // Block boundaries for shares of `blocks` blocks (one more than shares; each thread takes
  // at least one block, given at least as many blocks as shares).
  static std::vector<std::int64_t> boundaries(const std::vector<double>& share,
                                              std::int64_t blocks) {
    const std::size_t T = share.size();
    std::vector<std::int64_t> bounds(T + 1, 0);
    double sum = 0;
    for (std::size_t t = 0; t + 1 < T; ++t) {
      sum += share[t];
      const auto want = static_cast<std::int64_t>(sum * static_cast<double>(blocks) + 0.5);
      bounds[t + 1] = std::clamp<std::int64_t>(want, bounds[t] + 1,
                                               blocks - static_cast<std::int64_t>(T - t - 1));
    }
    bounds[T] = blocks;
    return bounds;
  }

  // The next shares: in proportion to each thread's blocks a second in the run of `bounds`
  // that took `seconds`, half-way from the old ones (one slow pass, a preemption, moves the
  // boundary only part of the way). The old shares if a thread's time or blocks are not
  // positive.
  static std::vector<double> next_shares(const std::vector<double>& share,
                                         const std::vector<std::int64_t>& bounds,
                                         const std::vector<double>& seconds) {
    const std::size_t T = share.size();
    std::vector<double> rate(T), next(T);
    double total = 0;
    for (std::size_t t = 0; t < T; ++t) {
      const double took = seconds[t], blocks = static_cast<double>(bounds[t + 1] - bounds[t]);
      if (!(took > 0) || !(blocks > 0)) return share;
      rate[t] = blocks / took;
      total += rate[t];
    }
    for (std::size_t t = 0; t < T; ++t) next[t] = 0.5 * share[t] + 0.5 * rate[t] / total;
    return next;
  }

  static constexpr std::int64_t kBlock = 64;

 private:
  std::vector<double> share_;
};

}  // namespace magchain::sph
