// Lubrication between two spheres, paper Eqs. 30-31 (Kim & Karrila), general radii:
//   F^n_ab = f(s) (V_ab . e) e,   F^t_ab = g(s) V_ab . (1 - e e),   V_ab = V_a - V_b,
//   f(s) = -6 pi eta [ (a_a a_b/(a_a+a_b))^2 / s + a_a b (1 + 7b + b^2)/(5 (1+b)^3) ln(a_a/s) ],
//   g(s) = -6 pi eta a_a [ 4b (2 + b + 2b^2) / (15 (1+b)^3) ] ln(a_a/s),   b = a_b/a_a.
// The factor b in f's log term is Jeffrey & Onishi's (1984); the paper prints Eq. 31
// without it, which only matters for unequal radii (lubrication.cpp says why).
// It only corrects what the fluid model does not resolve: it acts below a cut-off gap,
// the gap is clamped at a minimum, and f and g may be shifted to vanish at the cut-off
// (docs/decisions/lubrication-cutoffs.md). The resistances A = -f, B = -g are clamped at zero, so a
// cut-off beyond s = a_a (where the logarithms turn negative) never yields a negative resistance.
#pragma once
#include <algorithm>

#include "engine/vec.hpp"

namespace magchain {

struct LubricationLaw {
  double eta = 0.2;
  double cutoff = 1.0;  // the normal part acts below this gap
  double min_gap = 1e-3;
  bool shifted = false;
  // The tangential part acts below this gap; 0 means the normal part's `cutoff`.
  double tangential_cutoff = 0;
  double tangential_reach() const { return tangential_cutoff > 0 ? tangential_cutoff : cutoff; }
  double reach() const { return std::max(cutoff, tangential_reach()); }  // either part acts below

  struct Resistance {
    double normal = 0;      // A = -f(s) >= 0
    double tangential = 0;  // B = -g(s) >= 0
  };
  // Resistances of the pair (radii a_a, a_b) at surface gap s; each zero at or beyond its
  // cut-off (and shifted to vanish there if `shifted`).
  Resistance resistance(double s, double a_a, double a_b) const;
};

// The raw functions of Eq. 31 (no cut-off, clamp or shift), for tests and theory.
double lubrication_f(double s, double eta, double a_a, double a_b);
double lubrication_g(double s, double eta, double a_a, double a_b);

// Force on bead a from bead b for relative velocity v_ab and unit vector e from b to a.
Vec3 lubrication_pair_force(const LubricationLaw::Resistance& r, const Vec3& e, const Vec3& v_ab);

struct PairClamps;

// Adds the lubrication force of every pair within the cut-off to f (explicit
// evaluation: diagnostics, tests and force superposition; integration is implicit).
// Gaps below min_gap are recorded in *clamps when given.
void add_lubrication_forces(const Vec3s& x, const Vec3s& v, double a, const LubricationLaw& law,
                            Vec3s& f, PairClamps* clamps = nullptr);

}  // namespace magchain
