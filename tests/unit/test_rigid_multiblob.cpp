// The rigid multiblob resistance (engine/reference/rigid_multiblob.hpp), the reference the chain's
// rotational friction is measured against (bench/chain_friction.cpp), checked against
// exact results: a lone sphere's rotational friction, the two-sphere squeeze series
// (Stimson & Jeffery / Brenner), the Rotne-Prager coupling and the rotlet of spheres far
// apart, Hasimoto's periodic array and the periodic squeeze force, and the rigid-body
// identities of a turning sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/reference/hydrodynamic_reference.hpp"
#include "engine/reference/periodic_mobility.hpp"
#include "engine/reference/rigid_multiblob.hpp"

using namespace magchain;
using namespace magchain::reference;

// The shell is scaled to translate exactly; its rotation is the check. Measured: 0.9472,
// 0.9837, 0.9962 of 8 pi eta a^3 at 42, 162, 642 blobs.
TEST(RigidMultiblob, ALoneSpheresRotationalFrictionConvergesToTheExactOne) {
  const double eta = 0.7, a = 1.3;
  double previous = 1;
  for (int level = 1; level <= 3; ++level) {
    const Eigen::MatrixXd R = multiblob_resistance({Vec3(0.2, -1, 3)}, a, eta, level);
    EXPECT_NEAR(R(0, 0), 6 * M_PI * eta * a, 1e-9 * R(0, 0));
    const double rot = R(4, 4) / (8 * M_PI * eta * a * a * a);
    const double error = std::abs(rot - 1);
    EXPECT_LT(error, 0.6 * previous) << "level " << level;
    previous = error;
    EXPECT_NEAR(R(0, 4), 0, 1e-9 * R(0, 0));  // no translation-rotation coupling
  }
  EXPECT_LT(previous, 0.005);
}

// Two spheres approaching along their line of centres: force over 6 pi eta a U against
// the exact bispherical series. Measured at 162 blobs: 1.0015, 1.0058, 1.0128, 0.9225 at
// gaps 1, 0.5, 0.25, 0.1 a (a gap below the blobs' spacing, 0.26 a, is not resolved).
TEST(RigidMultiblob, TwoApproachingSpheresFollowTheExactSqueezeSeries) {
  for (double gap : {1.0, 0.5, 0.25}) {
    const Vec3s c = {Vec3(-1 - gap / 2, 0, 0), Vec3(1 + gap / 2, 0, 0)};
    const Eigen::MatrixXd R = multiblob_resistance(c, 1, 1, 2);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
    u(0) = 1;
    u(6) = -1;
    const Eigen::VectorXd f = R * u;
    const double lambda = f(0) / (6 * M_PI);
    EXPECT_NEAR(lambda / approach_lambda(gap, 1), 1, 0.02) << "gap " << gap;
    EXPECT_NEAR(f(6), -f(0), 1e-9 * f(0));  // momentum: equal and opposite
  }
}

// Far apart, the coupling is the Rotne-Prager tensor's, to O((a/R)^4): the 2 x 2
// translational resistance is the inverse of the spheres' far-field mobility. Measured:
// the self terms 3e-4 above it (the exact series' next term, of order (a/R)^4 = 1.3e-4).
TEST(RigidMultiblob, SpheresFarApartCoupleThroughTheRotnePragerTensor) {
  const Vec3 r(6, 7, -2);  // |r| = 9.43 a
  const Eigen::MatrixXd R = multiblob_resistance({Vec3::Zero(), r}, 1, 1, 2);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(6, 6);
  M.block<3, 3>(0, 3) = free_pair_mobility(r, 1);
  M.block<3, 3>(3, 0) = free_pair_mobility(-r, 1);
  const Eigen::MatrixXd expect = 6 * M_PI * M.inverse();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(R(i, 6 + j), expect(i, 3 + j), 2e-4 * 6 * M_PI) << i << j;
      EXPECT_NEAR(R(i, j), expect(i, j), 1e-3 * 6 * M_PI) << i << j;
    }
  EXPECT_GT(std::abs(R(0, 6)), 0.1 * 6 * M_PI * 1.5 / r.norm());  // not simply zero
}

// A lone sphere in a cubic box with its images: Hasimoto's K (to O(phi^2), 3e-5 here);
// radius and viscosity not 1, so that the correction's units are checked too.
TEST(RigidMultiblob, TheImageCorrectionGivesHasimotosPeriodicArray) {
  const double L = 13, a = 1.3, eta = 0.7;
  const Vec3s c = {Vec3(1, 2, 3)};
  const Eigen::MatrixXd R = multiblob_resistance(c, a, eta, 2);
  const Eigen::MatrixXd Rb = with_periodic_images(R, c, a, eta, Vec3(L, L, L));
  const double phi = 4 * M_PI * a * a * a / (3 * L * L * L);
  EXPECT_NEAR(Rb(1, 1) / (6 * M_PI * eta * a), hasimoto_K(phi), 1e-4);
  const Eigen::MatrixXd Rfar = with_periodic_images(R, c, a, eta, Vec3(4000, 4000, 4000));
  EXPECT_NEAR(Rfar(1, 1), R(1, 1), 1e-3 * R(1, 1));
}

// Two spheres approaching in the approach test's box: the pair part of the image
// correction, against the same correction on the exact series (hydrodynamic_reference).
TEST(RigidMultiblob, TwoApproachingSpheresInABoxFollowThePeriodicSqueezeForce) {
  const Vec3 box(10, 7, 7);
  for (double gap : {1.0, 0.5}) {
    const Vec3s c = {Vec3(-1 - gap / 2, 0, 0), Vec3(1 + gap / 2, 0, 0)};
    const Eigen::MatrixXd R = with_periodic_images(multiblob_resistance(c, 1, 1, 2), c, 1, 1, box);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
    u(0) = 1;
    u(6) = -1;
    const double lambda = (R * u)(0) / (6 * M_PI);
    const double exact = approach_lambda_periodic(gap, 1, box, Vec3(1, 0, 0));
    EXPECT_NEAR(lambda / exact, 1, 0.02) << "gap " << gap;
    EXPECT_GT(exact / approach_lambda(gap, 1), 1.05);  // the images matter here
  }
}

// The sign of the rotational coupling: a torque on one sphere moves a far one as the
// rotlet does, U_2 = T x r / (8 pi eta r^3), r from sphere 1 to sphere 2.
TEST(RigidMultiblob, ATorqueOnOneSphereMovesAFarOneAsTheRotletDoes) {
  const Vec3 r(7, -3, 5);
  const double eta = 0.5;
  const Eigen::MatrixXd R = multiblob_resistance({Vec3::Zero(), r}, 1, eta, 2);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(12);
  const Vec3 T(0.3, 1.1, -0.4);
  load.segment<3>(3) = T;
  const Eigen::VectorXd v = R.ldlt().solve(load);  // the velocities that torque gives
  const double Rn = r.norm();
  const Vec3 rotlet = T.cross(r) / (8 * M_PI * eta * Rn * Rn * Rn);
  EXPECT_LT((Vec3(v.segment<3>(6)) - rotlet).norm(), 0.01 * rotlet.norm());
  const Vec3 spin = T / (8 * M_PI * eta);  // and the first one turns with it
  EXPECT_LT((Vec3(v.segment<3>(3)) - spin).norm(), 0.03 * spin.norm());
}

// A lone sphere turning about an axis a distance D away: 6 pi eta a D^2 with its spin
// free (a lone sphere's translation and rotation do not couple) plus its own rotational
// friction with the spin locked.
TEST(RigidMultiblob, TurningFrictionOfALoneSphereIsItsDragTimesTheArmSquared) {
  const Vec3 centre(3, 1, -4), pivot(0, 1, 0), axis(0, 2, 0);  // D = 5, axis along y
  const Eigen::MatrixXd R = multiblob_resistance({centre}, 1, 1, 2);
  const auto f = turning_friction(R, {centre}, pivot, axis);
  EXPECT_NEAR(f.free_spin, 6 * M_PI * 25, 1e-9 * f.free_spin);
  EXPECT_NEAR(f.spin_locked - f.free_spin, R(4, 4), 1e-9 * f.free_spin);
}

// A chain turning: freeing the spins never adds dissipation, and the table's value (bench
// chain_friction) has converged in the shell: 162 and 642 blobs agree to 1 % (measured:
// 0.87 % at N = 3, 0.58 % at N = 4). Under AddressSanitizer this test is left out (its
// dense solve of 5778 unknowns takes 4 s in the release build).
TEST(RigidMultiblob, AChainsTurningFrictionHasConvergedAndFreeSpinsResistLess) {
  const Vec3s c = straight_chain(3, 2.005);
  const auto coarse =
      turning_friction(multiblob_resistance(c, 1, 1, 2), c, Vec3::Zero(), Vec3(0, 1, 0));
  const auto fine =
      turning_friction(multiblob_resistance(c, 1, 1, 3), c, Vec3::Zero(), Vec3(0, 1, 0));
  EXPECT_LT(fine.free_spin, fine.spin_locked);
  EXPECT_LT(coarse.free_spin, coarse.spin_locked);
  std::printf("N = 3, free spins: %.4f (162 blobs) / %.4f (642 blobs) = %.5f\n", coarse.free_spin,
              fine.free_spin, coarse.free_spin / fine.free_spin);
  EXPECT_NEAR(coarse.free_spin / fine.free_spin, 1, 0.01);
}

TEST(RigidMultiblob, OverlappingSpheresAndBadLevelsAreRefused) {
  EXPECT_THROW(multiblob_resistance({Vec3::Zero(), Vec3(1.9, 0, 0)}, 1, 1, 2),
               std::invalid_argument);
  EXPECT_THROW(multiblob_shell(0), std::invalid_argument);
  EXPECT_THROW(multiblob_shell(5), std::invalid_argument);
}
