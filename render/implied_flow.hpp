// The flow a bead-level model implies, for the Fig. 2 view of models without fluid
// particles. For `stokes` each bead feels the drag -6 pi eta a V and the rotational
// drag -8 pi eta a^3 Omega, so it exerts on the liquid the force F = 6 pi eta a V and
// the torque T = 8 pi eta a^3 Omega; the flow is the superposition of their Stokeslets
// and rotlets (no image system, no interaction between beads, as in the model):
//   u(x) = sum_b (3 a/4) (I/r + r r^T/r^3) V_b + a^3 Omega_b x r / r^3,  r = x - X_b.
// Inside a bead the velocity is the bead's rigid motion V_b + Omega_b x r.
//
// For `rpy` the forces and torques the beads exert follow from their velocities through
// the model's own far field, (F, T) = M_RPY^-1 (V, Omega) (engine/hydro/rpy_mobility.hpp,
// unbounded fluid; the pairwise near field adds only equal and opposite pair forces,
// whose flow falls off as a force dipole's and is left out), and the flow is each
// sphere's Rotne-Prager field, exact for a lone sphere:
//   u(x) = sum_b [(1 + a^2/(3 r^2)) F_b + (1 - a^2/r^2) e (e.F_b)] / (8 pi eta r)
//          + T_b x r / (8 pi eta r^3).
// (A run in a periodic box, fluid.rpy_box = "periodic", is drawn with these free-space
// forms.)
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "engine/model_traits.hpp"
#include "engine/snapshot.hpp"

namespace magchain {

Vec3 stokes_implied_velocity(const BeadState& beads, const Vec3& x);

// The forces and torques of the rpy model's beads on the liquid, over its viscosity.
struct BeadLoads {
  Vec3s force, torque;
};
BeadLoads rpy_bead_loads(const BeadState& beads);
Vec3 rpy_implied_velocity(const BeadState& beads, const BeadLoads& loads, const Vec3& x);

// The velocity a bead-level model implies at x, by its law.
std::function<Vec3(const Vec3&)> implied_velocity(const BeadState& beads, ImpliedFlow law);

// |u| on an nx x nz grid of the plane y = y0: sample (i, k) at
// (x0 + (i + 0.5) h, y0, z0 + (k + 0.5) h), row k = 0 first. `inside` (optional) is set
// to 1 where the sample lies in a bead.
std::vector<float> stokes_speed_grid(const BeadState& beads, double x0, double z0, double y0,
                                     double h, int nx, int nz,
                                     std::vector<unsigned char>* inside = nullptr);
// The same for the velocity u.
std::vector<float> speed_grid(const BeadState& beads, const std::function<Vec3(const Vec3&)>& u,
                              double x0, double z0, double y0, double h, int nx, int nz,
                              std::vector<unsigned char>* inside = nullptr);

}  // namespace magchain
