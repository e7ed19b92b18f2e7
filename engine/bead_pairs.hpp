// The one loop over bead pairs, and the pair evaluators of the bead-bead terms
// (paper Sec. II: the dipole force of Eq. 4, the repulsion of Eq. 32, the lubrication
// of Eqs. 30-31), in the manner of HOOMD-blue's pair evaluators: an evaluator knows one
// pair law, the loop knows the pairs.
//
// for_each_bead_pair visits every pair i < j once, in the order (0,1), (0,2), ...,
// (1,2), ...: the order of every sum over pairs. The separation r_ij = x_i - x_j comes from a callable: the
// plain difference (FreeSeparation) for the unbounded stokes model, the minimum image
// (the periodic sph model) otherwise.
//
// add_pair_forces adds, for each pair in an evaluator's range, its force on i to f[i]
// and the negative to f[j] (Newton's third law: every law here is odd in r).
#pragma once
#include <cmath>
#include <cstddef>

#include "engine/lubrication.hpp"
#include "engine/magnetic_dipole.hpp"
#include "engine/repulsion.hpp"
#include "engine/vec.hpp"

namespace magchain {

// What the evaluators saw that a silent clamp would hide (per evaluation; the models
// turn them into the per-step counters of StepStats).
struct PairClamps {
  bool repulsion_overlap = false;    // a pair's surface gap at or below the repulsion clamp
  bool lubrication_min_gap = false;  // a lubricated pair's gap below lubrication.min_gap
};

// r_ij = x_i - x_j of an unbounded domain.
struct FreeSeparation {
  const Vec3s& x;
  Vec3 operator()(std::size_t i, std::size_t j) const { return x[i] - x[j]; }
};

// Calls visit(i, j, r_ij, |r_ij|) for every pair i < j of n beads.
template <class Separation, class Visit>
void for_each_bead_pair(std::size_t n, const Separation& separation, Visit&& visit) {
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 r = separation(i, j);
      visit(i, j, r, r.norm());
    }
}

// An evaluator has in_range(R), whether the pair at centre distance R feels its law,
// and force(i, j, r, R), the force on i from j for a pair in range.

// Eq. 4: the dipole force on i from j, all pairs (no cut-off).
struct DipoleEvaluator {
  Vec3 m_hat;
  double F0, a;
  bool in_range(double) const { return true; }
  Vec3 force(std::size_t, std::size_t, const Vec3& r, double) const {
    return dipole_pair_force(r, m_hat, F0, a);
  }
};

// Eq. 32 below the law's cut-off. Overlapping beads (s <= 0) get the force at a tiny
// positive gap, 1e-6 ranges: finite and strongly repulsive instead of a NaN; that clamp
// is recorded in `clamps` (when given).
struct RepulsionEvaluator {
  const RepulsionLaw& law;
  double a;
  PairClamps* clamps = nullptr;
  static double clamp_gap(const RepulsionLaw& law) { return 1e-6 * law.range; }
  bool in_range(double R) const { return R < 2 * a + law.cutoff(); }
  Vec3 force(std::size_t, std::size_t, const Vec3& r, double R) const {
    const double s0 = R - 2 * a, floor = clamp_gap(law);
    if (s0 <= floor && clamps) clamps->repulsion_overlap = true;
    return law.force(std::max(s0, floor)) * (r / R);
  }
};

// Eqs. 30-31 within the law's reach, for the velocities v (explicit evaluation).
struct LubricationEvaluator {
  const LubricationLaw& law;
  double a;
  const Vec3s& v;
  PairClamps* clamps = nullptr;
  // The resistances of a pair at centre distance R within the law's reach (gaps below
  // min_gap recorded in *clamps when given).
  static LubricationLaw::Resistance resistance(const LubricationLaw& law, double a, double R,
                                               PairClamps* clamps) {
    const double s = R - 2 * a;
    if (s < law.min_gap && clamps) clamps->lubrication_min_gap = true;
    return law.resistance(s, a, a);
  }
  static bool in_range(const LubricationLaw& law, double a, double R) {
    return R - 2 * a < law.reach();
  }
  bool in_range(double R) const { return in_range(law, a, R); }
  Vec3 force(std::size_t i, std::size_t j, const Vec3& r, double R) const {
    return lubrication_pair_force(resistance(law, a, R, clamps), r / R, v[i] - v[j]);
  }
};

// Adds, for every pair in the evaluator's range, its force on i from j to f[i] and the
// negative to f[j].
template <class Separation, class Evaluator>
void add_pair_forces(std::size_t n, const Separation& separation, Vec3s& f,
                     const Evaluator& evaluator) {
  for_each_bead_pair(n, separation, [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
    if (!evaluator.in_range(R)) return;
    const Vec3 fij = evaluator.force(i, j, r, R);
    f[i] += fij;
    f[j] -= fij;
  });
}

// The same for several laws at once: per pair, the sum of the evaluators' forces (each
// where in range, in the order given) goes to f[i] and its negative to f[j]. The sum of
// one pair's terms rounds differently from adding each term to f on its own, so a model
// keeps to one of the two forms (the bits of its runs depend on it).
template <class Separation, class... Evaluators>
void add_summed_pair_forces(std::size_t n, const Separation& separation, Vec3s& f,
                            const Evaluators&... evaluators) {
  for_each_bead_pair(n, separation, [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
    Vec3 fij = Vec3::Zero();
    ((evaluators.in_range(R) ? (void)(fij += evaluators.force(i, j, r, R)) : (void)0), ...);
    f[i] += fij;
    f[j] -= fij;
  });
}

}  // namespace magchain
