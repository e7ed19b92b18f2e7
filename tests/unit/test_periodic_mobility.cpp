// The Ewald-summed Rotne-Prager mobility in a periodic box (engine/reference/periodic_mobility.hpp)
// and the periodic squeeze force built on it, against Hasimoto's cubic-lattice series,
// the free Rotne-Prager tensor and the split's own invariance.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/reference/hydrodynamic_reference.hpp"
#include "engine/reference/periodic_mobility.hpp"

using namespace magchain;
using namespace magchain::reference;

// Hasimoto (1959): a simple cubic array of spheres, 1/K = 1 - 1.7601 phi^(1/3) + phi
// - 1.5593 phi^2; the Rotne-Prager sum carries the first three terms exactly.
TEST(PeriodicMobility, TheSelfMobilityInACubicBoxIsHasimotosSeries) {
  for (double L : {6.0, 10.0, 20.0}) {
    const double phi = 4 * M_PI / (3 * L * L * L);
    const double series = 1 / hasimoto_K(phi) + 1.5593 * phi * phi;  // 1 - 1.7601 phi^1/3 + phi
    const Mat3 m = periodic_self_mobility(1.0, Vec3(L, L, L));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(m(i, i), series, 1e-5) << "L = " << L;
      for (int j = 0; j < 3; ++j) {
        if (i != j) {
          EXPECT_NEAR(m(i, j), 0, 1e-12);
        }
      }
    }
  }
}

// The result must not depend on how the sum is split between real and wave space.
TEST(PeriodicMobility, TheSumDoesNotDependOnTheEwaldParameter) {
  const Vec3 box(10, 7, 7), r(3.0, 0.4, -0.7);
  const Mat3 s0 = periodic_self_mobility(1.0, box, 0.15),
             p0 = periodic_pair_mobility(r, 1.0, box, 0.15);
  for (double xi : {0.3, 0.6}) {
    EXPECT_LT((periodic_self_mobility(1.0, box, xi) - s0).norm(), 1e-11) << xi;
    EXPECT_LT((periodic_pair_mobility(r, 1.0, box, xi) - p0).norm(), 1e-11) << xi;
  }
  EXPECT_LT((p0 - p0.transpose()).norm(), 1e-13);
  EXPECT_LT((periodic_pair_mobility(-r, 1.0, box) - p0).norm(), 1e-12);
}

// Far from its images a pair feels the free Rotne-Prager tensor: along the line of
// centres 3a/(2R) - a^3/R^3, across it 3a/(4R) + a^3/(2R^3). The images shift self
// and pair mobility alike (by -2.837 a/L), so the pair's relative mobility is compared.
TEST(PeriodicMobility, APairInALargeBoxFeelsTheFreeRotnePragerTensor) {
  const double R = 3;
  const Mat3 f = free_pair_mobility(Vec3(R, 0, 0), 1.0);
  EXPECT_NEAR(f(0, 0), 1.5 / R - 1 / (R * R * R), 1e-15);
  EXPECT_NEAR(f(1, 1), 0.75 / R + 0.5 / (R * R * R), 1e-15);
  const Vec3 big(400, 400, 400);
  const Mat3 rel =
      periodic_self_mobility(1.0, big) - periodic_pair_mobility(Vec3(R, 0, 0), 1.0, big);
  EXPECT_LT((rel - (Mat3::Identity() - f)).norm(), 1e-5);
}

// The squeeze force in a box: the exact two-sphere series in a large box, and an image
// correction that falls as the box volume grows (the pair's far field is a force dipole,
// its images' flow at the pair is of order R^2/L^3).
TEST(PeriodicMobility, TheSqueezeForceInABoxTendsToTheUnboundedOne) {
  const Vec3 x(1, 0, 0);
  for (double s : {1.0, 0.1, 0.01}) {
    const double free = approach_lambda(s, 1);
    EXPECT_NEAR(approach_lambda_periodic(s, 1, Vec3(400, 400, 400), x), free, 1e-5 * free) << s;
    const double small = approach_lambda_periodic(s, 1, Vec3(10, 7, 7), x) - free;
    const double large = approach_lambda_periodic(s, 1, Vec3(20, 14, 14), x) - free;
    EXPECT_GT(small, 0) << s;  // the images resist the relative motion
    EXPECT_GT(small / large, 6) << s;
    EXPECT_LT(small / large, 9) << s;
  }
}
