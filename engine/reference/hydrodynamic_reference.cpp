#include "engine/reference/hydrodynamic_reference.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/reference/periodic_mobility.hpp"

namespace magchain::reference {

double hasimoto_K(double phi) {
  if (!(phi > 0 && phi < 0.1)) throw std::invalid_argument("hasimoto_K: phi out of (0, 0.1)");
  const double inv = 1 - 1.7601 * std::cbrt(phi) + phi - 1.5593 * phi * phi;
  return 1 / inv;
}

double rotating_sphere_periodic_factor(double phi) { return 1 + phi; }

double approach_lambda(double gap, double radius) {
  if (!(gap > 0 && radius > 0)) throw std::invalid_argument("approach_lambda: gap, radius > 0");
  const double alpha = std::acosh(1 + gap / (2 * radius));
  const double sh = std::sinh(alpha), sh2a = std::sinh(2 * alpha);
  double sum = 0;
  for (int n = 1; n < 100000; ++n) {
    const double k = 2 * n + 1;
    if (k * alpha > 600) break;  // the bracket has converged to 0 (terms ~ e^(-k alpha))
    const double ch = std::cosh(0.5 * k * alpha);
    const double term =
        static_cast<double>(n) * (n + 1) / ((2.0 * n - 1) * (2.0 * n + 3)) *
        ((4 * ch * ch + k * k * sh * sh) / (2 * std::sinh(k * alpha) - k * sh2a) - 1);
    sum += term;
    if (std::abs(term) < 1e-15 * std::abs(sum)) break;
  }
  return 4.0 / 3.0 * sh * sum;
}

double approach_force(double gap, double radius, double eta, double relative_speed) {
  return 6 * M_PI * eta * radius * 0.5 * relative_speed * approach_lambda(gap, radius);
}

double approach_lambda_periodic(double gap, double radius, const Vec3& box, const Vec3& axis) {
  const Vec3 e = axis.normalized(), r = (2 * radius + gap) * e;
  const double m_box =
      e.dot((periodic_self_mobility(radius, box) - periodic_pair_mobility(r, radius, box)) * e);
  const double m_free = 1 - e.dot(free_pair_mobility(r, radius) * e);
  return approach_lambda(gap, radius) + 1 / m_box - 1 / m_free;
}

}  // namespace magchain::reference
