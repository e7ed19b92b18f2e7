// Short-range repulsion between bead surfaces, paper Eq. 32:
//   F_ab = F^rep tau exp(-tau s) / (1 - exp(-tau s)) e_ab,  s = R - 2a.
// Cut off at `cutoff_ranges`/tau (where it is below e^-cutoff_ranges of its scale);
// optionally shifted to vanish there, as the authors' code does (docs/physics.md).
#pragma once
#include "engine/vec.hpp"

namespace magchain {

// Magnitude of Eq. 32 at surface gap s > 0 with range = 1/tau > 0:
// Frep tau / expm1(tau s). Throws std::invalid_argument for s <= 0 or range <= 0.
double repulsion_force(double s, double Frep, double range);

struct RepulsionLaw {
  double F = 0.02115;
  double range = 0.001;  // 1/tau
  double cutoff_ranges = 40;
  bool shifted = false;

  double cutoff() const { return cutoff_ranges * range; }
  // Eq. 32 for 0 < s < cutoff (minus its value at the cut-off if shifted), 0 beyond.
  double force(double s) const;
  // d(force)/ds, for the stability estimate.
  double stiffness(double s) const;
};

struct PairClamps;

// Adds the repulsion of every pair closer than the cut-off to f (overlapping pairs at
// the clamped gap of engine/bead_pairs.hpp, recorded in *clamps when given).
void add_repulsion_forces(const Vec3s& x, double a, const RepulsionLaw& law, Vec3s& f,
                          PairClamps* clamps = nullptr);

}  // namespace magchain
