// BalancedRows (engine/sph/balanced_rows.hpp): how the density and force passes share
// their rows among threads. What a pass relies on: every row exactly once, in blocks in
// ascending order within a thread, whatever the shares; and shares that move towards the
// faster thread. The timing is synthetic here (next_shares takes the seconds as input),
// so nothing depends on this machine's speed.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/sph/balanced_rows.hpp"

namespace magchain::sph {
namespace {

TEST(SphBalancedRows, EveryRowIsVisitedOnceInAscendingBlocksOnAnyThreadCount) {
  for (const int threads : {1, 2, 3}) {
    for (const std::int64_t n : {std::int64_t{1}, std::int64_t{63}, std::int64_t{64},
                                 std::int64_t{1000}, std::int64_t{131093}}) {
      BalancedRows split;
      // Several runs, so that the later ones use learnt (unequal) shares.
      for (int run = 0; run < 4; ++run) {
        std::vector<int> visits(static_cast<std::size_t>(n), 0);
        // One slot a thread (no two threads write the same one).
        const auto T = static_cast<std::size_t>(threads);
        std::vector<std::int64_t> last(T, -1);
        std::vector<char> ascending(T, 1), whole_blocks(T, 1);
        split.run(n, threads, [&](std::int64_t i0, std::int64_t i1) {
          const auto t = static_cast<std::size_t>(omp_get_thread_num());
          ascending[t] = ascending[t] && i0 > last[t];
          last[t] = i0;
          whole_blocks[t] = whole_blocks[t] && i0 % BalancedRows::kBlock == 0 &&
                            (i1 - i0 == BalancedRows::kBlock || i1 == n);
          for (std::int64_t i = i0; i < i1; ++i) ++visits[static_cast<std::size_t>(i)];
        });
        for (std::int64_t i = 0; i < n; ++i)
          ASSERT_EQ(visits[static_cast<std::size_t>(i)], 1)
              << "row " << i << " of " << n << ", " << threads << " threads, run " << run;
        EXPECT_TRUE(std::all_of(ascending.begin(), ascending.end(), [](char c) { return c; }))
            << n << " rows, " << threads << " threads";
        EXPECT_TRUE(std::all_of(whole_blocks.begin(), whole_blocks.end(), [](char c) { return c; }))
            << n << " rows, " << threads << " threads";
      }
    }
  }
}

TEST(SphBalancedRows, BoundariesFollowTheSharesAndGiveEveryThreadABlock) {
  EXPECT_EQ(BalancedRows::boundaries({0.5, 0.5}, 100), (std::vector<std::int64_t>{0, 50, 100}));
  EXPECT_EQ(BalancedRows::boundaries({0.6, 0.4}, 100), (std::vector<std::int64_t>{0, 60, 100}));
  EXPECT_EQ(BalancedRows::boundaries({0.25, 0.25, 0.5}, 8),
            (std::vector<std::int64_t>{0, 2, 4, 8}));
  // A share that would round to no block still gets one.
  EXPECT_EQ(BalancedRows::boundaries({0.999, 0.001}, 10), (std::vector<std::int64_t>{0, 9, 10}));
  EXPECT_EQ(BalancedRows::boundaries({0.0, 1.0}, 10), (std::vector<std::int64_t>{0, 1, 10}));
}

TEST(SphBalancedRows, SharesMoveHalfWayTowardsEachThreadsRate) {
  // Equal halves of 100 blocks; thread 1 took twice as long: rates 50 and 25 blocks/s, so
  // the rate shares are 2/3 and 1/3, and the next shares half-way: 7/12 and 5/12.
  const std::vector<double> next = BalancedRows::next_shares({0.5, 0.5}, {0, 50, 100}, {1.0, 2.0});
  ASSERT_EQ(next.size(), 2u);
  EXPECT_NEAR(next[0], 7.0 / 12.0, 1e-15);
  EXPECT_NEAR(next[1], 5.0 / 12.0, 1e-15);
  // Repeated with the same per-block costs, the boundary converges to equal times.
  std::vector<double> share = {0.5, 0.5};
  for (int run = 0; run < 40; ++run) {
    const auto b = BalancedRows::boundaries(share, 3000);
    const double t0 = 1.0 * static_cast<double>(b[1] - b[0]),
                 t1 = 2.0 * static_cast<double>(b[2] - b[1]);
    share = BalancedRows::next_shares(share, b, {t0, t1});
  }
  EXPECT_NEAR(share[0], 2.0 / 3.0, 1e-3);
  // A run that timed nothing (a zero or non-finite time) leaves the shares alone.
  EXPECT_EQ(BalancedRows::next_shares({0.3, 0.7}, {0, 30, 100}, {0.0, 1.0}),
            (std::vector<double>{0.3, 0.7}));
  EXPECT_EQ(BalancedRows::next_shares({0.3, 0.7}, {0, 30, 100}, {1.0, std::nan("")}),
            (std::vector<double>{0.3, 0.7}));
}

}  // namespace
}  // namespace magchain::sph
