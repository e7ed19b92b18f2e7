// for_row_bands (render/row_bands.hpp): the bands cover every row once, whatever the
// number of threads (what makes a banded computation the same bits with any).
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "render/row_bands.hpp"

namespace {

TEST(RowBands, EveryRowIsDoneOnceWithAnyNumberOfThreads) {
  for (int threads = 1; threads <= 5; ++threads)
    for (int n = 0; n <= 37; ++n) {
      std::vector<std::atomic<int>> done(static_cast<std::size_t>(n));
      std::atomic<int> calls{0};
      magchain::for_row_bands(
          n,
          [&](int lo, int hi) {
            ++calls;
            for (int r = lo; r < hi; ++r) ++done[static_cast<std::size_t>(r)];
          },
          threads);
      for (int r = 0; r < n; ++r)
        ASSERT_EQ(done[static_cast<std::size_t>(r)].load(), 1)
            << "row " << r << " of " << n << ", " << threads << " threads";
      EXPECT_EQ(calls.load(), std::max(1, std::min(threads, n)));
    }
}

}  // namespace
