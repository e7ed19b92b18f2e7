// The near field the rpy model adds to the RPY far field (engine/hydro/rpy_mobility.hpp),
// pairwise as a resistance on the beads' relative translation, in the manner of Stokesian
// dynamics (Brady & Bossis 1988: the far-field resistance M^-1 plus, per close pair, the
// exact two-sphere resistance minus its far-field part). docs/physics.md, *The rpy model*.
//
// Two forms (lubrication.near_field):
// - "exact" (default). Normal: A(s) = 3 pi eta a (lambda(s) - lambda_rpy(s)), the exact
//   squeeze of two equal spheres, F = 6 pi eta a (V/2) lambda(s) at relative speed V
//   (Stimson & Jeffery 1926, Brenner 1961, the bispherical series below), minus the
//   squeeze the pair's RPY mobility already gives, lambda_rpy = 1/(1 - 3a/(2R) + a^3/R^3),
//   R = 2a + s: two beads then feel exactly lambda(s) (tested from a gap of 1 a down to
//   0.005 a). Tangential: B(s) = -g(s) of Eq. 31 (its ln(a/s), the leading term of the
//   exact shear resistance, Jeffrey & Onishi 1984; the RPY far field has no logarithm),
//   acting on the sliding velocity of the surfaces at the middle of the gap (R/2 from
//   either centre),
//     V_slide = (U_a - U_b) - (R/2) (W_a + W_b) x e,
//   with the force there: -B V_slide_t on a, its negative on b, and the torque
//   -(R/2) e x F_a on each. A pair turning rigidly (U_a - U_b = W x (R e), W_a = W_b = W)
//   does not slide: its friction stays finite at contact, as the exact Stokes friction
//   of touching spheres does.
// - "eq31": Eqs. 30-31 as the stokes model has them, A = -f(s) and B = -g(s) on the
//   relative translation U_a - U_b, added on top of the far field (which then holds the
//   far-field squeeze twice, and the tangential term on rigid turning).
//   lambda(s) = 4/3 sinh(alpha) sum_n n(n+1)/((2n-1)(2n+3))
//               [ (4 cosh^2((n+1/2) alpha) + (2n+1)^2 sinh^2 alpha)
//                 / (2 sinh((2n+1) alpha) - (2n+1) sinh(2 alpha)) - 1 ],
//   cosh(alpha) = 1 + s/(2a).
// Both act below lubrication.cutoff, with the gap clamped at lubrication.min_gap (the
// stokes model's LubricationLaw, engine/lubrication.hpp). In the generalized velocities
// q = (U_a, W_a, U_b, W_b) of the pair the near field is the resistance J^T P J, with
// P = A ee + B (1 - ee) and J q = U_a - U_b + l [e]x (W_a + W_b), l = R/2 ("exact") or 0
// ("eq31"); ee [e]x = 0, so the normal part sees the translations only.
#pragma once
#include <vector>

#include "engine/lubrication.hpp"
#include "engine/vec.hpp"

namespace magchain::hydro {

// lambda(s) of the exact squeeze, s/a > 0 (the series summed to 1e-15).
double squeeze_lambda(double gap_over_a);
// lambda_rpy(s): the squeeze of the two-sphere RPY mobility.
double squeeze_lambda_rpy(double gap_over_a);

// lambda - lambda_rpy, interpolated from a table built once per process over
// s/a = 1e-4 .. 4 (linear in ln s of s (lambda - lambda_rpy), relative error below 1e-6).
// s/a outside that range is clamped into it.
double squeeze_excess(double gap_over_a);
inline constexpr double kSqueezeTableMinGap = 1e-4, kSqueezeTableMaxGap = 4.0;

struct NearFieldLaw {
  LubricationLaw lub;  // cut-off, min_gap, shift, viscosity; its tangential part is used
  bool exact = true;   // "exact" (true) or "eq31"
  double a = 1;
  // A and B of a pair at surface gap s (zero at and beyond the cut-off).
  LubricationLaw::Resistance resistance(double s) const;
  // The lever l of J at centre distance R: R/2 ("exact": the sliding velocity) or 0 ("eq31").
  double lever(double R) const { return exact ? 0.5 * R : 0; }
};

// One pair within the near field's reach: beads a, b, e the unit vector from b to a.
struct NearFieldPair {
  int a, b;
  Vec3 e;
  double normal, tangential;  // A, B
  double lever;               // l
  Mat3 P() const {
    const Mat3 ee = e * e.transpose();
    return normal * ee + tangential * (Mat3::Identity() - ee);
  }
  // l [e]x: the rotational blocks of J.
  Mat3 spin_block() const;
};

}  // namespace magchain::hydro
