// Far-field mobility of equal spheres in a periodic orthorhombic box: the Rotne-Prager
// tensor summed over all periodic images by Ewald's method (Hasimoto 1959; Beenakker
// 1986, J. Chem. Phys. 85, 1581), with the convention of Hasimoto's Green's function:
// the cell's mean velocity is zero (no k = 0 term).
//
// Results are dimensionless, 6 pi eta a times the mobility (velocity per force), so a
// lone sphere in unbounded fluid has the identity. In a cubic box of side L the self
// mobility is 1 - 2.837297 a/L + (4 pi/3)(a/L)^3, the first terms of Hasimoto's 1/K
// (tested), and two spheres far apart in a large box feel the free Rotne-Prager tensor.
//
// The split (xi the Ewald parameter, rho = xi r, Gaussian width sigma = 1/(sqrt 2 xi)):
//   real space: the Stokeslet minus the Stokeslet of a Gaussian blob, written through
//     the biharmonic potential B with G = (-I lap + grad grad) B / eta, B = -r/(8 pi)
//     (radial derivatives in the .cpp);
//   wave space: (1/V) sum_k (I - k k/k^2)(1 - a^2 k^2/3) exp(-k^2/(4 xi^2))/k^2 cos(k.r).
// The Rotne-Prager tensor of two spheres at r >= 2a is (1 + a^2/3 lap) G (a^2/6 per
// sphere); every image pair in the boxes used here is that far apart.
#pragma once
#include "engine/vec.hpp"

namespace magchain::reference {

// 6 pi eta a M_12(r): the velocity of sphere 1 per force on sphere 2 at separation r,
// summed over the images of sphere 2. |r| must be at least 2a for every image.
Mat3 periodic_pair_mobility(const Vec3& r, double radius, const Vec3& box);
// 6 pi eta a M_11: one sphere and its own images.
Mat3 periodic_self_mobility(double radius, const Vec3& box);
// The same sums with an explicit Ewald parameter (the result does not depend on it;
// the test checks that).
Mat3 periodic_pair_mobility(const Vec3& r, double radius, const Vec3& box, double xi);
Mat3 periodic_self_mobility(double radius, const Vec3& box, double xi);

// 6 pi eta a M_12 in unbounded fluid (Rotne & Prager 1969), |r| >= 2a.
Mat3 free_pair_mobility(const Vec3& r, double radius);

}  // namespace magchain::reference
