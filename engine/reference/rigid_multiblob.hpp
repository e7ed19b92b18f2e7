// Stokes resistance of rigid spheres by the rigid multiblob method (Usabiaga, Kallemov,
// Delmotte, Bhalla, Griffith & Donev 2016): a brute-force reference for what no closed
// form gives, such as a chain of spheres turning (docs/validation.md, "Chain friction").
//
// Each sphere is a shell of blobs at the vertices of an icosphere (level k: 10 4^k + 2
// vertices: 42, 162, 642, 2562). Blobs of radius b are coupled by the Rotne-Prager-Yamakawa
// tensor, with its overlap form below 2b (Rotne & Prager 1969):
//   r >= 2b:  M = 1/(8 pi eta r) [ (1 + 2b^2/(3r^2)) I + (1 - 2b^2/r^2) e e ],
//   r <  2b:  M = 1/(6 pi eta b) [ (1 - 9r/(32b)) I + (3r/(32b)) e e ],
// self M = I/(6 pi eta b). The blob forces lambda solve M lambda = u, every blob moving
// with its sphere's rigid velocity u_k = U_s + W_s x (x_k - X_s) (dense Cholesky,
// O(n^3) in the number of blobs n). With K the map from the spheres' velocities to the
// blobs', the spheres' resistance is R = K^T M^-1 K: the force and torque (about its
// centre) that the fluid exerts on each sphere are -R (U_1, W_1, ..., U_N, W_N).
//
// Blob radius: half the shortest edge of the icosphere. Calibration: the shell's radius is
// scaled so that a lone sphere's translational friction is 6 pi eta a exactly; its
// rotational friction then misses 8 pi eta a^3 by the shell's discretisation error, and the
// two-sphere squeeze force misses the exact series (tests/unit/test_rigid_multiblob.cpp).
//
// Periodic box (the SPH runs' geometry): the spheres' images are added as in Stokesian
// dynamics, on the translational degrees of freedom, as for the approach force
// (hydrodynamic_reference.hpp): R_box = R + P^T [ (M_box)^-1 - (M_free)^-1 ] P, M the
// spheres' far-field (Rotne-Prager) translational mobility, Ewald-summed in the box
// (periodic_mobility.hpp) or in unbounded fluid, P the selection of the translations.
// The images' rotational couplings are left out.
#pragma once
#include <Eigen/Dense>

#include "engine/vec.hpp"

namespace magchain::reference {

struct MultiblobShell {
  Vec3s points;        // blob positions about the centre of a sphere of radius 1
  double blob_radius;  // for that sphere
};

// The calibrated shell of one sphere of hydrodynamic radius 1; level 1..4.
MultiblobShell multiblob_shell(int level);

// 6N x 6N resistance (order U_1, W_1, U_2, W_2, ...) of equal spheres of radius a at the
// given centres in unbounded fluid of viscosity eta. Spheres may not overlap.
Eigen::MatrixXd multiblob_resistance(const Vec3s& centres, double a, double eta, int level);

// The Stokesian-dynamics image correction above, added to a resistance R of the same
// spheres (centres at least 2a apart) for the periodic box `box`.
Eigen::MatrixXd with_periodic_images(const Eigen::MatrixXd& R, const Vec3s& centres, double a,
                                     double eta, const Vec3& box);

// A rigid cluster turning at unit angular velocity about `axis` through `pivot`: every
// sphere translates with axis x (X_s - pivot). Returns the torque about the pivot (along
// the axis) that the fluid resists with: with every sphere's spin locked to the cluster's
// (spin_locked), and with the spheres free to spin (each torque-free; never larger, by
// the minimum-dissipation theorem).
struct TurningFriction {
  double spin_locked = 0, free_spin = 0;
};
TurningFriction turning_friction(const Eigen::MatrixXd& R, const Vec3s& centres, const Vec3& pivot,
                                 const Vec3& axis);

// N spheres at spacing d along x, centred on the origin.
Vec3s straight_chain(int N, double d);

}  // namespace magchain::reference
