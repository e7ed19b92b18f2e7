// Lubrication functions of Eq. 31 and the force of Eq. 30.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/lubrication.hpp"

using namespace magchain;

TEST(Lubrication, EqualRadiiReduceToTheKnownCoefficients) {
  // a_a = a_b = a: f = -6 pi eta (a^2/(4s) + (9/40) a ln(a/s)), g = -pi eta a ln(a/s)
  // (the tangential coefficient of Eq. 22).
  const double eta = 0.2, a = 1.0;
  for (double s : {1e-3, 4.66e-3, 0.05, 0.5}) {
    EXPECT_NEAR(lubrication_f(s, eta, a, a),
                -6 * M_PI * eta * (a * a / (4 * s) + 9.0 / 40.0 * a * std::log(a / s)),
                1e-12 * std::abs(lubrication_f(s, eta, a, a)));
    EXPECT_NEAR(lubrication_g(s, eta, a, a), -M_PI * eta * a * std::log(a / s), 1e-12);
  }
}

TEST(Lubrication, UnequalRadiiHandValue) {
  // a_a = 1, a_b = 2 (b = 2), s = 0.01, eta = 1:
  // reduced radius 2/3 -> (4/9)/0.01 = 44.444..., log coefficient 2 * 19/135 = 38/135
  // (Jeffrey & Onishi's g2 = b (1 + 7b + b^2) / (5 (1 + b)^3); Eq. 31 as printed drops the
  // b and gives 19/135), ln(100) = 4.6051702; g coefficient 4*2*(2+2+8)/(15*27) = 96/405.
  EXPECT_NEAR(lubrication_f(0.01, 1.0, 1.0, 2.0),
              -6 * M_PI * (400.0 / 9.0 + 38.0 / 135.0 * 4.605170185988091), 1e-9);
  EXPECT_NEAR(lubrication_g(0.01, 1.0, 1.0, 2.0), -6 * M_PI * (96.0 / 405.0) * 4.605170185988091,
              1e-9);
}

// The singular parts of a pair's resistance belong to the pair, not to one sphere of it:
// exchanging the spheres changes f and g only through the O(1) constant ln(a_a/a_b) that
// the argument of the logarithm carries, the same at every gap. (Eq. 31's normal term as
// printed fails this for unequal radii: its ln(1/s) coefficient differs by the factor b.)
TEST(Lubrication, ExchangingTheSpheresLeavesTheSingularPartsAlone) {
  for (double b : {0.25, 0.5, 2.0, 3.0}) {
    const double eta = 0.7, a_a = 1.3, a_b = b * a_a;
    auto swap_difference_f = [&](double s) {
      return lubrication_f(s, eta, a_a, a_b) - lubrication_f(s, eta, a_b, a_a);
    };
    auto swap_difference_g = [&](double s) {
      return lubrication_g(s, eta, a_a, a_b) - lubrication_g(s, eta, a_b, a_a);
    };
    const double f_scale = std::abs(lubrication_f(1e-4, eta, a_a, a_b));
    const double g_scale = std::abs(lubrication_g(1e-4, eta, a_a, a_b));
    EXPECT_NEAR(swap_difference_f(1e-4), swap_difference_f(0.3), 1e-12 * f_scale) << b;
    EXPECT_NEAR(swap_difference_g(1e-4), swap_difference_g(0.3), 1e-12 * g_scale) << b;
  }
}

TEST(Lubrication, CutoffClampAndShift) {
  LubricationLaw law{0.2, 0.5, 1e-3, false};
  EXPECT_EQ(law.resistance(0.5, 1, 1).normal, 0.0);
  EXPECT_EQ(law.resistance(0.7, 1, 1).tangential, 0.0);
  // Below the minimum gap the resistance is that of the minimum gap.
  EXPECT_EQ(law.resistance(1e-5, 1, 1).normal, law.resistance(1e-3, 1, 1).normal);
  EXPECT_NEAR(law.resistance(0.01, 1, 1).normal, -lubrication_f(0.01, 0.2, 1, 1), 1e-12);
  // Shifted: continuous at the cut-off.
  law.shifted = true;
  EXPECT_NEAR(law.resistance(0.5 * (1 - 1e-9), 1, 1).normal, 0.0, 1e-6);
  EXPECT_NEAR(law.resistance(0.01, 1, 1).normal,
              -lubrication_f(0.01, 0.2, 1, 1) + lubrication_f(0.5, 0.2, 1, 1), 1e-12);
  // A cut-off beyond s = a, where ln(a/s) < 0, never gives a negative resistance.
  LubricationLaw wide{0.2, 3.0, 1e-3, false};
  EXPECT_GE(wide.resistance(2.5, 1, 1).tangential, 0.0);
  EXPECT_GE(wide.resistance(2.5, 1, 1).normal, 0.0);
}

TEST(Lubrication, TheTangentialPartCanHaveItsOwnCutOff) {
  // The SPH model's correction: normal part below 0.45 a, tangential below 0.125 a.
  const LubricationLaw law{0.2, 0.45, 1e-3, true, 0.125};
  EXPECT_EQ(law.reach(), 0.45);
  const auto mid = law.resistance(0.3, 1, 1);
  EXPECT_NEAR(mid.normal, -lubrication_f(0.3, 0.2, 1, 1) + lubrication_f(0.45, 0.2, 1, 1), 1e-12);
  EXPECT_GT(mid.normal, 0.0);
  EXPECT_EQ(mid.tangential, 0.0);  // beyond its own cut-off
  const auto near = law.resistance(0.01, 1, 1);  // each part shifted by its own cut-off
  EXPECT_NEAR(near.normal, -lubrication_f(0.01, 0.2, 1, 1) + lubrication_f(0.45, 0.2, 1, 1), 1e-12);
  EXPECT_NEAR(near.tangential, -lubrication_g(0.01, 0.2, 1, 1) + lubrication_g(0.125, 0.2, 1, 1),
              1e-12);
  EXPECT_NEAR(law.resistance(0.125 * (1 - 1e-9), 1, 1).tangential, 0.0, 1e-6);  // continuous
  // Without a tangential cut-off both parts share the normal one.
  const LubricationLaw shared{0.2, 0.45, 1e-3, true};
  EXPECT_EQ(shared.tangential_reach(), 0.45);
  EXPECT_GT(shared.resistance(0.3, 1, 1).tangential, 0.0);
}

TEST(Lubrication, ForceSplitsIntoNormalAndTangentialParts) {
  const LubricationLaw::Resistance r{3.0, 0.5};
  const Vec3 e(1, 0, 0);
  const Vec3 v(2.0, -1.0, 0.5);
  const Vec3 f = lubrication_pair_force(r, e, v);
  EXPECT_NEAR(f.x(), -3.0 * 2.0, 1e-15);
  EXPECT_NEAR(f.y(), 0.5, 1e-15);
  EXPECT_NEAR(f.z(), -0.25, 1e-15);
  Vec3s x = {Vec3(0, 0, 0), Vec3(2.01, 0, 0)};
  Vec3s vel = {Vec3(0.1, 0.2, 0), Vec3(-0.1, 0, 0.3)};
  Vec3s fs(2, Vec3::Zero());
  add_lubrication_forces(x, vel, 1.0, LubricationLaw{}, fs);
  EXPECT_LT((fs[0] + fs[1]).norm(), 1e-14 * fs[0].norm());
  EXPECT_LT(fs[0].dot(vel[0] - vel[1]), 0);  // dissipative
}
