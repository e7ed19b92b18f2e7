// Pieces shared by the tests of the bead models (tests/unit/test_stokes_model.cpp,
// test_rpy_model.cpp, test_bead_models.cpp): a bent chain on which every pair term acts,
// the induced-dipole force written out from Eq. 4 as the independent value, a scalar
// RK4 for a relaxing pair's gap, and the scenario with the magnetic term switched off.
#pragma once
#include <cmath>

#include "engine/field.hpp"
#include "engine/params.hpp"

namespace magchain::scenes {

// The N = 7 chain's critical frequency in the rpy model, over Eq. 27's: the midpoint of
// the bracket [1.6602, 1.6719] of `magchain sweep fig5_sweep --n 4..11 --set
// fluid.model=rpy` (docs/validation.md).
constexpr double kRpyCriticalRatio7 = 1.666;

// n beads 2.004 apart along x, bent out of line by 0.3 sin(i) in z.
inline Vec3s bent_chain(int n) {
  Vec3s x;
  for (int i = 0; i < n; ++i) x.emplace_back(2.004 * i, 0, 0.3 * std::sin(i));
  return x;
}

// The force on bead i from the induced dipoles of all others at field phase psi, Eq. 4
// summed over the pairs: F0 / r^4 [2 (m.e) m - (5 (m.e)^2 - 1) e].
inline Vec3 eq4_force_on(const Vec3s& x, int i, double psi, double F0) {
  Vec3 f = Vec3::Zero();
  const Vec3 m = field_direction(psi);
  for (int j = 0; j < static_cast<int>(x.size()); ++j) {
    if (j == i) continue;
    const Vec3 r = x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)];
    const Vec3 e = r.normalized();
    const double me = m.dot(e);
    f += F0 / std::pow(r.norm(), 4) * (2 * me * m - (5 * me * me - 1) * e);
  }
  return f;
}

// The gap s(t_end) of ds/dt = rate(s) from s0, by RK4 in steps of h: the scalar
// reference for a pair that only relaxes along its line of centres.
template <class Rate>
double rk4_gap(Rate rate, double s0, double t_end, double h) {
  double s = s0;
  for (double t = 0; t < t_end - 1e-12; t += h) {
    const double k1 = rate(s), k2 = rate(s + 0.5 * h * k1), k3 = rate(s + 0.5 * h * k2),
                 k4 = rate(s + h * k3);
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return s;
}

// `p` with the magnetic term switched off; the field then needs an explicit frequency
// (a ratio of w_c means nothing without it) and the chain its gap.
inline Params without_magnetic(Params p) {
  p.magnetic.enabled = false;
  p.field.omega_is_ratio = false;
  p.field.omega = 0.001;
  p.beads.gap = 0.005;
  return p;
}

}  // namespace magchain::scenes
