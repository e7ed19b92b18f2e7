// Vector types shared by the engine. Eigen fixed-size types, no alignment
// surprises (Vector3d is not vectorised, so std::vector<Vec3> is safe).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace magchain {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Vec3s = std::vector<Vec3>;

// Orientation after rotating by omega over dt (exact rotation, renormalised); q itself
// when the angle is zero (or not a number).
inline Quat rotate(const Quat& q, const Vec3& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (!(angle > 0)) return q;
  return (Quat(Eigen::AngleAxisd(angle, omega / omega.norm())) * q).normalized();
}
}  // namespace magchain
