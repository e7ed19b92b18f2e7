// Flow marks of the Fig. 2 view (render/flow_marks.hpp) against flows whose lines are known:
// a uniform flow (straight lines, equal arrows along it), a rigid rotation seen from the lab
// (circles about the axis) and from the frame rotating with it (no flow at all).
#include <gtest/gtest.h>

#include <cmath>

#include "render/flow_marks.hpp"

using namespace magchain;

namespace {

FlowView view(double omega = 0) {
  FlowView v;
  v.x0 = -10;
  v.x1 = 10;
  v.z0 = -6;
  v.z1 = 6;
  v.cx = 1.0;
  v.cz = -0.5;
  v.omega = omega;
  return v;
}

// A rigid rotation at rate w about (1, -0.5) in the x-z plane (psi grows from x to z).
PlaneVelocity rotation(double w) {
  return [w](double x, double z, Vec3& u) {
    u = Vec3(-w * (z + 0.5), 0, w * (x - 1.0));
    return true;
  };
}

}  // namespace

TEST(FlowMarks, AUniformFlowGivesStraightLinesAndEqualArrowsAlongIt) {
  const PlaneVelocity u = [](double, double, Vec3& out) {
    out = Vec3(0.3, 0.7, 0);  // the out-of-plane part plays no role
    return true;
  };
  const auto lines = flow_lines(u, view(), 1.0, 0.05, 50);
  ASSERT_FALSE(lines.empty());
  for (const auto& line : lines) {
    for (const Vec3& p : line) EXPECT_NEAR(p.z(), line.front().z(), 1e-12);
    EXPECT_LT(line.front().x(), line.back().x());
  }
  const auto arrows = velocity_arrows(u, view(), 2.0, 0);
  ASSERT_EQ(arrows.size() % 3, 0u);
  for (std::size_t k = 0; k < arrows.size(); k += 3) {  // shafts: +x, 2 long
    EXPECT_NEAR(arrows[k].x1 - arrows[k].x0, 2.0, 1e-12);
    EXPECT_NEAR(arrows[k].z1 - arrows[k].z0, 0.0, 1e-12);
  }
}

TEST(FlowMarks, ARigidRotationDrawsCirclesInTheLabAndNothingInItsOwnFrame) {
  const auto lab = flow_lines(rotation(0.02), view(0), 1.5, 0.01, 20);
  ASSERT_FALSE(lab.empty());
  double worst = 0;
  for (const auto& line : lab) {
    const double r0 = std::hypot(line.front().x() - 1.0, line.front().z() + 0.5);
    for (const Vec3& p : line)
      worst = std::max(worst, std::abs(std::hypot(p.x() - 1.0, p.z() + 0.5) - r0) / r0);
  }
  std::printf("rigid rotation, lab frame: %zu lines, largest radius drift %.2e\n", lab.size(),
              worst);
  EXPECT_LT(worst, 1e-3);  // second-order steps of 0.01, one turn at most (a closed line ends)
  // The frame rotating with the flow at its own rate: the liquid is at rest there.
  const auto own = flow_lines(rotation(0.02), view(0.02), 1.5, 0.05, 20);
  EXPECT_TRUE(own.empty()) << own.size() << " lines, the first from (" << own[0].front().x() << ", "
                           << own[0].front().z() << ")";
}

TEST(FlowMarks, PointsWithoutVelocityStopTheLinesAndGetNoArrows) {
  // No velocity inside the disc of radius 2 about the origin.
  const PlaneVelocity u = [](double x, double z, Vec3& out) {
    if (x * x + z * z < 4) return false;
    out = Vec3(1, 0, 0);
    return true;
  };
  for (const auto& line : flow_lines(u, view(), 1.0, 0.05, 50))
    for (const Vec3& p : line) EXPECT_GE(p.x() * p.x() + p.z() * p.z(), 4 - 1e-9);
  for (const Segment& a : velocity_arrows(u, view(), 1.0, 0)) {
    const double mx = 0.5 * (a.x0 + a.x1), mz = 0.5 * (a.z0 + a.z1);
    EXPECT_GE(mx * mx + mz * mz, 4 - 2.0) << "an arrow inside the disc";
  }
}
