// Exact and asymptotic Stokes-flow results the SPH model is checked against (docs/validation.md).
//
// - Hasimoto (1959), simple cubic array: a sphere held in a periodic cubic box of volume
//   fraction phi = 4/3 pi a^3/L^3 feels F = 6 pi eta a U K(phi), with U the mean
//   (superficial) velocity of the fluid relative to the sphere, averaged over the whole
//   cell, and  1/K = 1 - 1.7601 phi^(1/3) + phi - 1.5593 phi^2 + O(phi^(8/3))
//   (the next terms, Sangani & Acrivos 1982, are below 1e-5 for phi < 0.01).
// - A sphere rotating at Omega in the same periodic array: the cell's mean vorticity must
//   vanish, so the sphere turns against a background rotation -phi Omega:
//     T = 8 pi eta a^3 Omega (1 + phi)   to first order in phi (the rotlet images'
//   velocity gradients cancel at a lattice site by cubic symmetry).
// - Two equal spheres approaching along their line of centres with speeds U each
//   (relative speed 2U): F = 6 pi eta a U lambda(s), the exact bispherical series of
//   Stimson & Jeffery (1926) / Maude (1961), in the form of Brenner (1961):
//     lambda = 4/3 sinh(alpha) sum_n n(n+1)/((2n-1)(2n+3))
//              [ (4 cosh^2((n+1/2) alpha) + (2n+1)^2 sinh^2 alpha)
//                / (2 sinh((2n+1) alpha) - (2n+1) sinh(2 alpha)) - 1 ],
//     cosh(alpha) = 1 + s/(2a),
//   which tends to a/(2s) + (9/20) ln(a/s) + O(1) at contact (the f of Eq. 31, Kim &
//   Karrila) and to 1 + 3a/(2R) far apart.
// - The same two spheres in a periodic box (the SPH tests' geometry): the periodic
//   images are added as in Stokesian dynamics (Brady, Phillips, Lester & Bossis 1988),
//   where the resistance is the inverse of the far-field mobility plus the exact
//   two-sphere resistance minus its far-field part:
//     lambda_box = lambda + 1/m_box - 1/m_free,
//   m = e.(M_11 - M_12).e 6 pi eta a, the Rotne-Prager mobility of the pair's relative
//   motion along the line of centres e, Ewald-summed in the box (periodic_mobility.hpp)
//   or in unbounded fluid (m_free = 1 - 3a/(2R) + a^3/R^3). In the 10 x 7 x 7 box of
//   the approach test this adds 14 % at a gap of 1 a and 0.5 % at 0.01 a.
#pragma once
#include "engine/vec.hpp"

namespace magchain::reference {

double hasimoto_K(double phi);
double rotating_sphere_periodic_factor(double phi);  // T / (8 pi eta a^3 Omega)
double approach_lambda(double gap, double radius);   // lambda(s) above
// Force on each of two approaching spheres (relative speed V along the line of centres).
double approach_force(double gap, double radius, double eta, double relative_speed);
// lambda_box above: the spheres' line of centres along `axis` (any length) in a box.
double approach_lambda_periodic(double gap, double radius, const Vec3& box, const Vec3& axis);

}  // namespace magchain::reference
