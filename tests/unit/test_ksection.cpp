// The k-section of the critical-frequency sweep (engine/critical_frequency.hpp) against
// a known threshold: a trial "breaks" when its ratio is at or above c. Checks the bracket
// it ends with, its agreement with a plain bisection written out here, the bracket
// widenings and their limits.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/critical_frequency.hpp"

namespace magchain {
namespace {

struct Outcome {
  CriticalSweepResult result;
  int rounds = 0;
  std::vector<double> tried;
};

Outcome search(double c, int points, double lo = 0.5, double hi = 2.0, double tol = 0.01) {
  CriticalSweepOptions o;
  o.lo = lo;
  o.hi = hi;
  o.tolerance = tol;
  o.points = points;
  KSection k(7, 3.0, o);
  Outcome out;
  while (!k.done()) {
    std::vector<bool> broke;
    for (double x : k.round()) {
      broke.push_back(x >= c);
      out.tried.push_back(x);
    }
    k.complete(broke);
    ++out.rounds;
  }
  out.result = k.result();
  return out;
}

// Today's rule, written out: widen down while lo breaks, up while hi follows, then halve.
std::pair<double, double> bisection(double c, double lo, double hi, double tol) {
  while (lo >= c) {
    hi = lo;
    lo /= 2;
  }
  while (hi < c) {
    lo = hi;
    hi *= 2;
  }
  while ((hi - lo) / lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (mid >= c ? hi : lo) = mid;
  }
  return {lo, hi};
}

TEST(KSection, OnePointIsBisectionToTheBit) {
  for (double c : {0.1234, 0.73, 1.0, 1.4142, 1.99, 3.7}) {
    const Outcome k = search(c, 1);
    const auto [lo, hi] = bisection(c, 0.5, 2.0, 0.01);
    ASSERT_TRUE(k.result.error.empty()) << c << ": " << k.result.error;
    EXPECT_EQ(k.result.lo, lo) << c;
    EXPECT_EQ(k.result.hi, hi) << c;
    EXPECT_EQ(k.result.trials, static_cast<int>(k.tried.size()));
  }
}

TEST(KSection, EveryKBracketsTheThresholdWithinTheTolerance) {
  for (int points : {1, 2, 3, 4, 7, 8}) {
    for (double c : {0.3, 0.7, 1.0, 1.31, 1.999, 2.5, 6.0}) {
      const Outcome k = search(c, points);
      const auto& r = k.result;
      ASSERT_TRUE(r.error.empty()) << points << ", " << c << ": " << r.error;
      EXPECT_LT(r.lo, c) << points << ", " << c;  // lo follows
      EXPECT_GE(r.hi, c) << points << ", " << c;  // hi breaks
      EXPECT_LE((r.hi - r.lo) / r.lo, 0.01) << points << ", " << c;
      EXPECT_DOUBLE_EQ(r.omega_c_sim, 0.5 * (r.lo + r.hi) * 3.0);
    }
  }
}

// Each narrowing round divides the bracket's width (1.5 at first) by K + 1, and the search
// stops when width/lo <= 0.01 with lo between 0.5 and c: so the rounds after the bracket's
// lie between ceil(log(1.5/(0.01 c))/log(K + 1)) and ceil(log(300)/log(K + 1)).
TEST(KSection, RoundsFallAsLogOfKPlusOne) {
  const double c = 1.2345;
  for (int points : {1, 3, 7}) {
    const Outcome k = search(c, points);
    const double base = std::log(points + 1.0);
    const int fewest = static_cast<int>(std::ceil(std::log(1.5 / (0.01 * c)) / base));
    const int most = static_cast<int>(std::ceil(std::log(300.0) / base));
    // The bracket takes two rounds with one point (lo, then hi), one with more.
    const int bracket = points == 1 ? 2 : 1;
    EXPECT_GE(k.rounds, bracket + fewest) << points;
    EXPECT_LE(k.rounds, bracket + most) << points;
    EXPECT_EQ(k.result.trials, (k.rounds - bracket) * points + (points == 1 ? 2 : 2)) << points;
  }
}

TEST(KSection, GivesUpAfterTheWideningsAllowed) {
  const Outcome low = search(1e-4, 4);
  EXPECT_EQ(low.result.error, "breaks even at the lowest ratio tried");
  const Outcome high = search(1e4, 4);
  EXPECT_EQ(high.result.error, "follows even at the highest ratio tried");
  const Outcome one = search(1e4, 1);
  EXPECT_EQ(one.result.error, "follows even at the highest ratio tried");
}

TEST(KSection, FailEndsTheSearchWithTheMessage) {
  CriticalSweepOptions o;
  KSection k(5, 2.0, o);
  ASSERT_FALSE(k.done());
  k.fail("trial at 0.5 failed");
  EXPECT_TRUE(k.done());
  EXPECT_EQ(k.result().error, "trial at 0.5 failed");
  EXPECT_EQ(k.result().N, 5);
}

}  // namespace
}  // namespace magchain
