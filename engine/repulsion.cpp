#include "engine/repulsion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/bead_pairs.hpp"

namespace magchain {

double repulsion_force(double s, double Frep, double range) {
  if (!(range > 0)) throw std::invalid_argument("repulsion: range must be > 0");
  if (!(s > 0)) throw std::invalid_argument("repulsion: surface gap s must be > 0");
  const double tau = 1.0 / range;
  return Frep * tau / std::expm1(tau * s);  // e^{-tau s}/(1 - e^{-tau s}) = 1/expm1(tau s)
}

double RepulsionLaw::force(double s) const {
  if (s >= cutoff()) return 0.0;
  const double f = repulsion_force(s, F, range);
  return shifted ? f - repulsion_force(cutoff(), F, range) : f;
}

double RepulsionLaw::stiffness(double s) const {
  if (s >= cutoff()) return 0.0;
  const double tau = 1.0 / range;
  const double em1 = std::expm1(tau * s);
  return -F * tau * tau * (em1 + 1.0) / (em1 * em1);
}

void add_repulsion_forces(const Vec3s& x, double a, const RepulsionLaw& law, Vec3s& f,
                          PairClamps* clamps) {
  add_pair_forces(x.size(), FreeSeparation{x}, f, RepulsionEvaluator{law, a, clamps});
}

}  // namespace magchain
