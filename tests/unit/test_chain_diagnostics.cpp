// Chain diagnostics: angles relative to B, chain order, fragments, breakup and
// re-attachment events.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/chain_diagnostics.hpp"
#include "engine/chain_layout.hpp"
#include "engine/field.hpp"

using namespace magchain;

TEST(ChainDiagnostics, LineLagIsFoldedModuloPi) {
  EXPECT_NEAR(line_lag(0.3, Vec3(1, 0, 0)), 0.3, 1e-15);
  EXPECT_NEAR(line_lag(0.3, Vec3(-1, 0, 0)), 0.3, 1e-15);  // a line, not a vector
  EXPECT_NEAR(line_lag(0.0, field_direction(0.2)), -0.2, 1e-15);  // ahead of the field
  EXPECT_NEAR(line_lag(10 * M_PI + 0.1, Vec3(1, 0, 0)), 0.1, 1e-12);
  EXPECT_NEAR(line_lag(M_PI / 2, Vec3(1, 0, 0)), M_PI / 2, 1e-15);  // (-pi/2, pi/2]
}

// A blown-up state (NaN) or one so large that the distances overflow (a stream frame
// read back, a diverged run): no chain geometry, every bead its own fragment.
TEST(ChainDiagnostics, PositionsWithoutDistancesHaveNoChainGeometry) {
  for (const double bad : {std::nan(""), 1e300, -1e300, HUGE_VAL}) {
    Vec3s x = straight_chain(5, 1.0, 0.01, 0.3);
    x[2].z() = bad;
    if (bad == 1e300) x[3].z() = -1e300;  // finite, but their distance overflows
    const ChainGeometry g = analyze_chain(x, 1.0, 0.0, 0.05);
    EXPECT_EQ(g.fragments, 5) << bad;
    EXPECT_TRUE(g.path.empty()) << bad;
    EXPECT_TRUE(std::isnan(g.central_angle)) << bad;
  }
}

TEST(ChainDiagnostics, StraightChainAtAnAngle) {
  const double chi = 0.7, psi = 0.9;
  const Vec3s x = straight_chain(7, 1.0, 0.005, chi);
  const ChainGeometry g = analyze_chain(x, 1.0, psi, 0.01);
  EXPECT_EQ(g.fragments, 1);
  ASSERT_EQ(g.path.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(g.path[k], k);
  EXPECT_NEAR(g.central_angle, psi - chi, 1e-12);
  EXPECT_NEAR(g.chain_lag, psi - chi, 1e-12);
  EXPECT_NEAR(g.end_lag, psi - chi, 1e-12);
  EXPECT_NEAR(g.max_gap, 0.005, 1e-12);
  EXPECT_NEAR(g.min_gap, 0.005, 1e-12);
}

TEST(ChainDiagnostics, OrderIsFoundForShuffledBeads) {
  Vec3s x = straight_chain(5, 1.0, 0.004, 0.0);
  std::swap(x[0], x[3]);  // bead 0 now sits at position 3 of the chain
  const ChainGeometry g = analyze_chain(x, 1.0, 0.0, 0.01);
  ASSERT_EQ(g.path.size(), 5u);
  EXPECT_EQ(g.path, (std::vector<int>{3, 1, 2, 0, 4}));
}

TEST(ChainDiagnostics, SShapeEndsLeadTheCentre) {
  // Field at 30 deg; the ends are rotated further toward the field than the centre.
  Vec3s x = straight_chain(7, 1.0, 0.005, 0.0);
  const double psi = 30 * M_PI / 180;
  for (int i : {0, 6}) {
    const int inner = i == 0 ? 1 : 5;
    const Vec3 d = x[i] - x[inner];
    const double turn = 0.2;  // rotate the end bond by +0.2 rad about the inner bead
    x[i] = x[inner] + Eigen::AngleAxisd(-turn, Vec3::UnitY()) * d;
  }
  const ChainGeometry g = analyze_chain(x, 1.0, psi, 0.01);
  EXPECT_NEAR(g.central_angle, psi, 1e-12);
  EXPECT_NEAR(g.end_lag, psi - 0.2, 1e-9);
  EXPECT_LT(g.end_lag, g.central_angle);
}

// Beads placed apart (beads.layout = "positions") start separate: their first state is
// the baseline, not a breakup at t = 0 at no bond (which the summary reported as bond 0).
TEST(ChainDiagnostics, BeadsThatStartApartHaveNotBroken) {
  const double a = 1.0, gap = 0.005, threshold = 2 * gap;
  Vec3s x = straight_chain(3, a, gap, 0.0);
  x[2].x() += 0.5;  // two fragments: beads 0-1 and bead 2
  BreakupTracker tr;
  tr.update(0.0, analyze_chain(x, a, 0.0, threshold), x, a);
  EXPECT_FALSE(tr.broke());
  EXPECT_TRUE(tr.events().empty());
  x = straight_chain(3, a, gap, 0.0);  // bead 2 joins
  tr.update(1.0, analyze_chain(x, a, 0.0, threshold), x, a);
  EXPECT_EQ(tr.reattachments(), 1);
  EXPECT_FALSE(tr.broke());
  x[0].x() -= 0.5;  // and the chain they formed breaks at its first bond
  tr.update(2.0, analyze_chain(x, a, 0.0, threshold), x, a);
  ASSERT_TRUE(tr.broke());
  EXPECT_EQ(tr.first_breakup()->bond, 1);
  EXPECT_DOUBLE_EQ(tr.first_breakup()->t, 2.0);
}

TEST(ChainDiagnostics, BreakupAndReattachmentEvents) {
  const double a = 1.0, gap = 0.005, threshold = 2 * gap;
  Vec3s x = straight_chain(7, a, gap, 0.0);
  BreakupTracker tr;
  tr.update(0.0, analyze_chain(x, a, 0.0, threshold), x, a);
  EXPECT_FALSE(tr.broke());
  // Open the bond between beads 3 and 4 (bond 4 of 6, a central one).
  for (int i = 4; i < 7; ++i) x[i].x() += 0.5;
  const ChainGeometry g = analyze_chain(x, a, 0.0, threshold);
  EXPECT_EQ(g.fragments, 2);
  EXPECT_TRUE(g.path.empty());
  EXPECT_TRUE(std::isnan(g.central_angle));
  tr.update(1.0, g, x, a);
  ASSERT_TRUE(tr.broke());
  ASSERT_NE(tr.first_breakup(), nullptr);
  EXPECT_EQ(tr.first_breakup()->bond, 4);
  EXPECT_EQ(tr.first_breakup()->beads, (std::array<int, 2>{3, 4}));
  EXPECT_DOUBLE_EQ(tr.first_breakup()->t, 1.0);
  EXPECT_TRUE(BreakupTracker::is_central_bond(4, 7));
  EXPECT_TRUE(BreakupTracker::is_central_bond(3, 7));
  EXPECT_FALSE(BreakupTracker::is_central_bond(2, 7));
  // Re-attach in another order: fragment 4..6 flipped so that bead 6 meets bead 3.
  Vec3s y = straight_chain(7, a, gap, 0.0);
  std::swap(y[4], y[6]);
  const ChainGeometry g2 = analyze_chain(y, a, 0.0, threshold);
  EXPECT_EQ(g2.fragments, 1);
  tr.update(2.0, g2, y, a);
  EXPECT_EQ(tr.reattachments(), 1);
  EXPECT_EQ(g2.path, (std::vector<int>{0, 1, 2, 3, 6, 5, 4}));
  EXPECT_EQ(tr.events().size(), 2u);
}
