// The Ewald-summed RPY blocks in a periodic box (engine/hydro/periodic_rpy.hpp): the split
// does not change them, they tend to the free blocks (written out here) as the box grows,
// the images' correction falls as 1/L^3 (relative translation, rt, rr),
// and the grand mobility is symmetric positive definite, overlapping spheres included.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "engine/hydro/periodic_rpy.hpp"

using namespace magchain;
using hydro::PeriodicRpy;

namespace {

// The free two-sphere blocks at r >= 2a (Rotne & Prager 1969), written out.
PeriodicRpy::Blocks free_blocks(const Vec3& r, double a, double eta) {
  const double R = r.norm();
  const Vec3 e = r / R;
  const Mat3 ee = e * e.transpose(), I = Mat3::Identity();
  Mat3 ex;
  ex << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
  return {((1 + 2 * a * a / (3 * R * R)) * I + (1 - 2 * a * a / (R * R)) * ee) / (8 * M_PI * eta * R),
          -ex / (8 * M_PI * eta * R * R), (3 * ee - I) / (16 * M_PI * eta * R * R * R)};
}

double largest(const Mat3& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(PeriodicRpy, TheBlocksDoNotDependOnTheEwaldParameter) {
  const Vec3 box(10, 7, 8), r(3.0, 0.4, -0.7);
  const PeriodicRpy base(1, 0.2, box, 0.2);
  for (double xi : {0.35, 0.7}) {
    const PeriodicRpy other(1, 0.2, box, xi);
    const auto p = other.pair(r), q = base.pair(r);
    EXPECT_LT(largest(p.tt - q.tt), 1e-11 * largest(q.tt)) << xi;
    EXPECT_LT(largest(p.rt - q.rt), 1e-11 * largest(q.rt)) << xi;
    EXPECT_LT(largest(p.rr - q.rr), 1e-11 * largest(q.rr)) << xi;
    EXPECT_LT(largest(other.self().tt - base.self().tt), 1e-11 * largest(base.self().tt)) << xi;
    EXPECT_LT(largest(other.self().rr - base.self().rr), 1e-11 * largest(base.self().rr)) << xi;
  }
  // Periodic in r, even (tt, rr) and odd (rt) under r -> -r, rt antisymmetric.
  const auto q = base.pair(r), shifted = base.pair(r + Vec3(10, -7, 16)), back = base.pair(-r);
  EXPECT_LT(largest(shifted.rr - q.rr), 1e-13 * largest(q.rr));
  EXPECT_LT(largest(back.tt - q.tt) + largest(back.rr - q.rr), 1e-13 * largest(q.tt));
  EXPECT_LT(largest(back.rt + q.rt), 1e-13 * largest(q.rt));
  EXPECT_LT(largest(q.rt + q.rt.transpose()), 1e-13 * largest(q.rt));
  EXPECT_EQ(base.self().rt.norm(), 0.0);
}

TEST(PeriodicRpy, ALargeBoxGivesTheFreeBlocksWithImageCorrectionsOfTheFarFieldsOrder) {
  const double a = 1, eta = 0.2;
  const Vec3 r(2.4, 0.3, -0.5);
  const auto f = free_blocks(r, a, eta);
  double d_tt[2], d_rt[2], d_rr[2], d_self[2];
  const double sides[2] = {40, 80};
  for (int k = 0; k < 2; ++k) {
    const PeriodicRpy box(a, eta, Vec3(sides[k], sides[k], sides[k]));
    const auto p = box.pair(r);
    // (relative to the self mobility: the images' mean flow, -2.837 a/L of it, moves both)
    d_tt[k] = largest((box.self().tt - p.tt) - (Mat3::Identity() / (6 * M_PI * eta * a) - f.tt)) /
              largest(f.tt);
    d_rt[k] = largest(p.rt - f.rt) / largest(f.rt);
    d_rr[k] = largest(p.rr - f.rr) / largest(f.rr);
    d_self[k] = largest(box.self().rr - Mat3::Identity() / (8 * M_PI * eta)) /
                (1 / (8 * M_PI * eta));
  }
  std::printf("L = 40, 80: relative tt %.3g %.3g, rt %.3g %.3g, rr %.3g %.3g, self rr %.3g %.3g\n",
              d_tt[0], d_tt[1], d_rt[0], d_rt[1], d_rr[0], d_rr[1], d_self[0], d_self[1]);
  // The relative translation, rt, rr and the self rotation: the images' flow gradient
  // and vorticity at the pair fall as 1/L^3.
  EXPECT_LT(d_tt[1], 1e-3);
  EXPECT_NEAR(d_tt[0] / d_tt[1], 8, 1.0);
  EXPECT_LT(d_rt[1], 1e-3);
  EXPECT_LT(d_rr[1], 1e-3);
  EXPECT_LT(d_self[1], 1e-4);
  EXPECT_NEAR(d_rt[0] / d_rt[1], 8, 1.0);
  EXPECT_NEAR(d_rr[0] / d_rr[1], 8, 1.0);
  EXPECT_NEAR(d_self[0] / d_self[1], 8, 1.0);
}

TEST(PeriodicRpy, TheGrandMobilityIsSymmetricPositiveDefiniteAtEveryGap) {
  const PeriodicRpy box(1, 0.2, Vec3(12, 8, 12));
  for (double gap : {3.0, 0.5, 0.005, -0.3, -1.5}) {  // (negative: overlapping)
    Vec3s x;
    for (int i = 0; i < 5; ++i) x.emplace_back((2 + gap) * i - 4, 0.1 * i, 0);
    Eigen::MatrixXd M;
    box.grand_mobility(x, M);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff()) << gap;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0) << gap;
  }
  EXPECT_THROW(PeriodicRpy(1, 0.2, Vec3(12, 3.9, 12)), std::invalid_argument);
}
