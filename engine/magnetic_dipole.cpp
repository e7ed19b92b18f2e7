#include "engine/magnetic_dipole.hpp"

#include <cmath>

#include "engine/bead_pairs.hpp"

namespace magchain {

Vec3 dipole_pair_force(const Vec3& r_ab, const Vec3& m_hat, double F0, double a) {
  const double R = r_ab.norm();
  const Vec3 e = r_ab / R;
  const double me = m_hat.dot(e);
  const double rbar2 = (R / a) * (R / a);
  const double scale = F0 / (rbar2 * rbar2);
  return scale * (2.0 * me * m_hat - (5.0 * me * me - 1.0) * e);
}

void add_dipole_forces(const Vec3s& x, const Vec3& m_hat, double F0, double a, Vec3s& f) {
  // Newton's third law: F_ba(e) = -F_ab(e) since the law is odd in e.
  add_pair_forces(x.size(), FreeSeparation{x}, f, DipoleEvaluator{m_hat, F0, a});
}

}  // namespace magchain
