// The translational block of engine/hydro/periodic_rpy.hpp, dimensionless.
#include "engine/reference/periodic_mobility.hpp"

#include <cmath>

#include "engine/hydro/periodic_rpy.hpp"

namespace magchain::reference {

Mat3 periodic_pair_mobility(const Vec3& r, double a, const Vec3& L, double xi) {
  return 6 * M_PI * a * hydro::PeriodicRpy(a, 1, L, xi).pair(r).tt;
}

Mat3 periodic_self_mobility(double a, const Vec3& L, double xi) {
  return 6 * M_PI * a * hydro::PeriodicRpy(a, 1, L, xi).self().tt;
}

Mat3 periodic_pair_mobility(const Vec3& r, double a, const Vec3& L) {
  return periodic_pair_mobility(r, a, L, 0);
}

Mat3 periodic_self_mobility(double a, const Vec3& L) { return periodic_self_mobility(a, L, 0); }

Mat3 free_pair_mobility(const Vec3& r, double a) {
  const double n = r.norm();
  const Vec3 e = r / n;
  const double c = 0.75 * a / n, d = a * a / (n * n);
  return c * ((1 + 2 * d / 3) * Mat3::Identity() + (1 - 2 * d) * (e * e.transpose()));
}

}  // namespace magchain::reference
