// Far-field mobility of equal spheres in a periodic orthorhombic box, in the form the
// references use: the translational block of the Ewald-summed Rotne-Prager tensor
// (engine/hydro/periodic_rpy.hpp, Hasimoto 1959, Beenakker 1986), with Hasimoto's
// convention that the cell's mean velocity is zero (no k = 0 term).
//
// Results are dimensionless, 6 pi eta a times the mobility (velocity per force), so a
// lone sphere in unbounded fluid has the identity. In a cubic box of side L the self
// mobility is 1 - 2.837297 a/L + (4 pi/3)(a/L)^3, the first terms of Hasimoto's 1/K
// (tested), and two spheres far apart in a large box feel the free Rotne-Prager tensor.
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
