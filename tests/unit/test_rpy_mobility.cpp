// The Rotne-Prager-Yamakawa mobility of the rpy model (engine/hydro/rpy_mobility.hpp)
// against the two-sphere formulas written out here in vector form (velocities of the
// point-force and point-torque fields, not matrices), its joins at contact, and its
// positive definiteness at every gap, overlapping spheres included.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "engine/hydro/rpy_mobility.hpp"
#include "engine/reference/periodic_mobility.hpp"

using namespace magchain;

namespace {

constexpr double kEta = 0.2, kA = 1.3;

// Far forms (r >= 2a), as velocities: the Stokeslet with its Faxen terms, the rotlet,
// the potential dipole of a torque's far field.
Vec3 far_u_of_force(const Vec3& r, const Vec3& F) {
  const double R = r.norm(), a2 = kA * kA;
  const Vec3 e = r / R;
  return (F + e * e.dot(F)) / (8 * M_PI * kEta * R) +
         a2 / (4 * M_PI * kEta * R * R * R) * (F / 3 - e * e.dot(F));
}
Vec3 far_w_of_force(const Vec3& r, const Vec3& F) {
  return F.cross(r) / (8 * M_PI * kEta * std::pow(r.norm(), 3));
}
Vec3 far_w_of_torque(const Vec3& r, const Vec3& T) {
  const double R = r.norm();
  const Vec3 e = r / R;
  return (3 * e * e.dot(T) - T) / (16 * M_PI * kEta * R * R * R);
}
// Overlap forms (r < 2a), Wajnryb et al. (2013).
Vec3 near_u_of_force(const Vec3& r, const Vec3& F) {
  const double R = r.norm();
  const Vec3 e = r / R;
  return ((1 - 9 * R / (32 * kA)) * F + 3 * R / (32 * kA) * e * e.dot(F)) / (6 * M_PI * kEta * kA);
}
Vec3 near_w_of_force(const Vec3& r, const Vec3& F) {
  const double R = r.norm();
  const Vec3 e = r / R;
  return (R / kA) * (1 - 3 * R / (8 * kA)) / (16 * M_PI * kEta * kA * kA) * F.cross(e);
}
Vec3 near_w_of_torque(const Vec3& r, const Vec3& T) {
  const double R = r.norm(), u = R / kA;
  const Vec3 e = r / R;
  return ((1 - 27 * u / 32 + 5 * u * u * u / 64) * T +
          (9 * u / 32 - 3 * u * u * u / 64) * e * e.dot(T)) /
         (8 * M_PI * kEta * kA * kA * kA);
}

double rel(const Vec3& got, const Vec3& want) { return (got - want).norm() / want.norm(); }

}  // namespace

TEST(RpyMobility, PairBlocksAreTheTwoSphereFormulas) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (const double dist : {0.3, 1.0, 1.9, 2.0, 2.01, 2.5, 4.0, 11.0}) {
    SCOPED_TRACE(dist);
    const Vec3 r = dist * kA * Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 F(g(rng), g(rng), g(rng)), T(g(rng), g(rng), g(rng));
    const bool far = dist >= 2;
    const Vec3 u = far ? far_u_of_force(r, F) : near_u_of_force(r, F);
    const Vec3 wf = far ? far_w_of_force(r, F) : near_w_of_force(r, F);
    const Vec3 wt = far ? far_w_of_torque(r, T) : near_w_of_torque(r, T);
    EXPECT_LT(rel(hydro::rpy_tt(r, kA, kEta) * F, u), 1e-13);
    EXPECT_LT(rel(hydro::rpy_rt(r, kA, kEta) * F, wf), 1e-13);
    EXPECT_LT(rel(hydro::rpy_rr(r, kA, kEta) * T, wt), 1e-13);
    // The translational block is the reference's Rotne-Prager tensor (6 pi eta a M).
    if (far) {
      EXPECT_LT(rel(6 * M_PI * kEta * kA * hydro::rpy_tt(r, kA, kEta) * F,
                    reference::free_pair_mobility(r, kA) * F),
                1e-13);
    }
  }
}

TEST(RpyMobility, GrandMobilityHasTheLoneSphereDragsAndTheReciprocalCouplings) {
  const Vec3s x = {Vec3(0, 0, 0), Vec3(3.1, 0.4, -0.3), Vec3(0.5, 1.7, 1.2)};
  Eigen::MatrixXd M;
  hydro::rpy_grand_mobility(x, kA, kEta, M);
  ASSERT_EQ(M.rows(), 18);
  EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((M.block<3, 3>(6 * i, 6 * i) - Mat3::Identity() / (6 * M_PI * kEta * kA)).norm(),
              1e-16);
    EXPECT_LT((M.block<3, 3>(6 * i + 3, 6 * i + 3) -
               Mat3::Identity() / (8 * M_PI * kEta * std::pow(kA, 3)))
                  .norm(),
              1e-16);
  }
  // The velocity of 1 per torque on 2 is the angular velocity of 2 per force on 1
  // (Lorentz reciprocity), checked on vectors: F . (M_tr T) = T . (M_rt F).
  const Vec3 F(0.3, -1, 0.2), T(1, 0.5, -0.7);
  const Vec3 u1 = M.block<3, 3>(0, 9) * T;  // U_1 per T_2
  const Vec3 w2 = M.block<3, 3>(9, 0) * F;  // W_2 per F_1
  EXPECT_NEAR(F.dot(u1), T.dot(w2), 1e-15);
  EXPECT_LT(rel(w2, far_w_of_force(x[1] - x[0], F)), 1e-13);
}

TEST(RpyMobility, OverlapFormsJoinTheFarFormsWithTheirSlopesAtContact) {
  const Vec3 e = Vec3(1, 2, -0.5).normalized();
  const double h = 1e-6 * kA;
  for (auto block : {&hydro::rpy_tt, &hydro::rpy_rt, &hydro::rpy_rr}) {
    const Mat3 in = (*block)((2 * kA - h) * e, kA, kEta),
               out = (*block)((2 * kA + h) * e, kA, kEta);
    const Mat3 in2 = (*block)((2 * kA - 2 * h) * e, kA, kEta);
    const Mat3 out2 = (*block)((2 * kA + 2 * h) * e, kA, kEta);
    const double scale = out.norm();
    EXPECT_LT((in - out).norm(), 1e-5 * scale);
    // One-sided slopes agree (C1): a kink would show as a jump of order h in them.
    EXPECT_LT(((in - in2) - (out2 - out)).norm() / h, 1e-4 * scale / kA);
  }
}

TEST(RpyMobility, IsPositiveDefiniteAtEveryGapOverlapIncluded) {
  // Two spheres from nearly coincident through contact to far apart.
  for (double R = 0.01; R < 12; R *= 1.07) {
    Eigen::MatrixXd M;
    hydro::rpy_grand_mobility({Vec3::Zero(), R * kA * Vec3(0.6, 0, 0.8)}, kA, kEta, M);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6 * es.eigenvalues().maxCoeff()) << "R = " << R;
  }
  // Crowded random clusters: 12 spheres in a cube of 4 radii, most of them overlapping.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 4 * kA);
  for (int trial = 0; trial < 20; ++trial) {
    Vec3s x;
    for (int i = 0; i < 12; ++i) x.emplace_back(u(rng), u(rng), u(rng));
    Eigen::MatrixXd M;
    hydro::rpy_grand_mobility(x, kA, kEta, M);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0) << "trial " << trial;
  }
}
