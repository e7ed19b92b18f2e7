#include "engine/hydro/rpy_mobility.hpp"

#include <cmath>

namespace magchain::hydro {

Mat3 cross_matrix(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Mat3 rpy_tt_far(const Vec3& r, double a, double eta) {
  const double R = r.norm();
  const Vec3 e = r / R;
  const double q = a * a / (R * R);
  return ((1 + 2 * q / 3) * Mat3::Identity() + (1 - 2 * q) * (e * e.transpose())) /
         (8 * M_PI * eta * R);
}

Mat3 rpy_rt_far(const Vec3& r, double, double eta) {
  const double R = r.norm();
  return -(1 / (8 * M_PI * eta * R * R)) * cross_matrix(r / R);
}

Mat3 rpy_rr_far(const Vec3& r, double, double eta) {
  const double R = r.norm();
  const Vec3 e = r / R;
  return (3 * (e * e.transpose()) - Mat3::Identity()) / (16 * M_PI * eta * R * R * R);
}

PairBlocks rpy_far_blocks(const Vec3& r, double a, double eta) {
  return {rpy_tt_far(r, a, eta), rpy_rt_far(r, a, eta), rpy_rr_far(r, a, eta)};
}

Mat3 rpy_tt(const Vec3& r, double a, double eta) {
  const double R = r.norm();
  if (R >= 2 * a) return rpy_tt_far(r, a, eta);
  const Vec3 e = r / R;
  const Mat3 ee = e * e.transpose();
  const double q = R / (32 * a);
  return ((1 - 9 * q) * Mat3::Identity() + 3 * q * ee) / (6 * M_PI * eta * a);
}

Mat3 rpy_rt(const Vec3& r, double a, double eta) {
  const double R = r.norm();
  if (R >= 2 * a) return rpy_rt_far(r, a, eta);
  const double c = (R / a - 3 * R * R / (8 * a * a)) / (16 * M_PI * eta * a * a);
  return -c * cross_matrix(r / R);
}

Mat3 rpy_rr(const Vec3& r, double a, double eta) {
  const double R = r.norm();
  if (R >= 2 * a) return rpy_rr_far(r, a, eta);
  const Vec3 e = r / R;
  const Mat3 ee = e * e.transpose();
  const double u = R / a, u3 = u * u * u;
  return ((1 - 27 * u / 32 + 5 * u3 / 64) * Mat3::Identity() + (9 * u / 32 - 3 * u3 / 64) * ee) /
         (8 * M_PI * eta * a * a * a);
}

void rpy_grand_mobility(const Vec3s& x, double a, double eta, Eigen::MatrixXd& M) {
  const Mat3 I = Mat3::Identity();
  assemble_grand_mobility(
      x.size(),
      [&](std::size_t i, std::size_t j) {
        const Vec3 r = x[i] - x[j];
        return PairBlocks{rpy_tt(r, a, eta), rpy_rt(r, a, eta), rpy_rr(r, a, eta)};
      },
      PairBlocks{I / (6 * M_PI * eta * a), Mat3::Zero(), I / (8 * M_PI * eta * a * a * a)}, M);
}

}  // namespace magchain::hydro
