// Eq. 28 for the particles next to beads, with the no-slip boundary condition, and the
// force and torque on each bead (Eq. 29).
//
// No-slip (Morris, Fox & Zhu 1997; Bian, Litvinov, Qian, Ellero & Adams 2012, paper
// ref. 27): in a pair of a fluid particle f and a particle c of bead B, c carries an
// artificial velocity, f's velocity relative to the bead extrapolated linearly through
// the surface to c:
//   n = (x_f - X)/|x_f - X|,  d_f = |x_f - X| - a,  d_c = a - (x_c - X).n,
//   r = min(d_c / max(d_f, d_min), beta_max - 1)       (the factor is beta = 1 + r),
//   rigid reference (default):  v_c = u(x_c) - r (v_f - u(x_f)),
//   surface reference:          v_c = V_s - r (v_f - V_s),  V_s = u(X + a n),
// with u(x) = V + Omega x (x - X_com) the bead's rigid-body velocity field.
// The authors' code (docs/physics.md) is the surface reference with d_min = 0 (a fluid particle
// at or inside the surface gets the cap) and beta_max = 1.5. magchain differs on
// purpose (docs/decisions/no-slip-reference-and-curvature.md): relative to V_s, a turning bead's
// fluid sees 2/3 of its shear (the rigid velocity grows along n, V_s does not), and the cap of 1.5
// leaves every bead particle deeper than d_f/2 at the capped velocity, so the surface slips;
// bounding d_f from below (d_min = dx/4) keeps beta finite at the surface instead. The
// two references agree for a bead that only translates.
// Curvature (fluid.no_slip_curvature, on by default; rigid reference only): next to a no-slip
// sphere the tangential relative velocity w_t at a distance s from the surface obeys, from the
// Stokes equations with w = 0 on the surface, w_t'' = -(2/a) w_t' + (tangential pressure
// gradient)/eta: w_t = w1 s (1 - s/a + ...) when that gradient vanishes (a turning sphere:
// w = Omega x r (a^3/r^3 - 1) = -3 Omega x n s (1 - s/a + 4 s^2/3a^2)). The linear rule
// reads w1 as w_f/d_f and continues w_t into the bead as -w1 d_c; to second order w1 =
// (w_f/d_f)(1 + d_f/a) and w_t(-d_c) = -w1 d_c (1 + d_c/a), so the tangential part gets
//   v_c = u(x_c) - r [k (w_f - n (n.w_f)) + n (n.w_f)],  k = (1 + d_f/a)(1 + d_c/a),
// w_f = v_f - u(x_f); the normal part (O(s^2) at the surface) keeps the linear rule. The
// pressure-gradient term (for a translating sphere it adds half as much again, w_t'' =
// -(3/a) w_t') is left out (not tried: it needs the tangential pressure gradient at the
// surface, to be taken from the particles' pressures). With the default beads
// (quarter_pattern) at dx = a/3 it takes the torque on a lattice site and a face centre from
// 0.937 and 0.945 of 8 pi eta a^3 Omega to 0.994 and 1.004 (0.994-1.007 over five
// placements); the authors' code has no such term (docs/physics.md).
// In that pair c also takes f's pressure (so a bead exerts no spurious pressure of its
// own frozen density) and keeps its own number density.
// Pairs of two particles of the same bead are skipped (their forces cancel within the
// rigid body); pairs of particles of two different beads use their rigid velocities and
// own pressures.
//
// Stability: the velocity-Verlet step with the viscous force at the half-kicked velocity
// takes a drag dv/dt = -k v as v <- (1 - k dt) v, stable for k dt < 2. A fluid particle's
// pair with a bead particle is such a drag, amplified by the extrapolation factor 1 + r
// (up to beta_max = 10); summed over the two beads of a closing gap it passes 2 (measured
// at dx = a/3: up to 1.36 next to a turning sphere, between 1.75 and 1.9 in the flow past a
// sphere centred on a lattice site, 1.96 in a 0.09 a gap some steps before a blow-up).
// The limiter scales that particle's ratios r by one factor gamma < 1 so that dt
// lambda_max/m stays at stiffness_max; the bead particles' rows use the same gamma.
//
// The pair force is computed by the same arithmetic from both sides, so it is exactly
// antisymmetric: what the fluid gains the bead loses (to round-off where the limiter
// binds: the fluid side subtracts the scaled part from its sum).
#pragma once
#include <cstdint>
#include <vector>

#include "engine/sph/kernel_quintic.hpp"
#include "engine/sph/neighbour_list.hpp"
#include "engine/sph/particles.hpp"
#include "engine/sph/pass_buffers.hpp"
#include "engine/sph/rigid_beads.hpp"
#include "engine/sph/simd_target.hpp"

namespace magchain::sph {

// Rows that need this treatment: every bead particle, and every fluid particle with a
// bead particle in its list. mask[i] = 1 for them; returns their indices (ascending).
// threads: OpenMP threads of the scan; the result is the same for any.
std::vector<std::int32_t> no_slip_rows(const Particles& p, const NeighbourList& nl,
                                       std::vector<std::uint8_t>& mask, int threads = 1);

struct NoSlipSettings {
  double eta = 0;
  // The viscous operator's coefficients (forces_eq28.hpp): A of (e.v) e and B of v, in
  // units of eta; Eq. 28 (fluid.viscous_operator = "paper") is A = D + 2 = 5, B = 0.
  double central = 5, velocity = 0;
  double regulariser2 = 0;  // e h^2 of the B term's r W'/(r^2 + e h^2) (absolute)
  double mass = 0;
  double beta_max = 1.5;
  double min_distance = 0;       // d_f >= this in the ratio d_c/d_f (absolute); 0 = no bound
  bool rigid_reference = false;  // velocities relative to the rigid motion, not to V_s
  // With rigid_reference: the tangential part of the relative velocity extrapolated to
  // second order in the sphere's curvature (the ratio times (1 + d_f/a)(1 + d_c/a)).
  bool curvature = false;
  bool bead_bead_pairs = false;  // pairs of particles of two different beads
  // Stability limiter (0 = off): a fluid particle whose pairs with bead particles make
  // dt lambda_max(A)/m exceed stiffness_max has its extrapolation ratios scaled down
  // until it does not (A: the viscous terms' drag tensor on its velocity). dt: the step.
  double stiffness_max = 0;
  double dt = 0;
  // The instruction set of the rows' pairs with fluid particles (engine/sph/simd_target.hpp).
  SimdTarget simd = kSimdAuto;
};

// Accelerations (Eq. 28, /m) of the given rows into p.ax/ay/az, with the no-slip pairs.
// Returns how many fluid particles the stability limiter scaled (0 when it is off).
// buffers: kept arrays for the pass (engine/sph/pass_buffers.hpp), or null. A fluid row's
// pairs with fluid particles are the force pass's (forces_eq28.hpp, PlainPairs): with
// buffers, buffers->records must be that pass's records of this state (compute_accelerations
// with the same buffers and viscous operator just before, as SphModel calls them); without,
// they are made here.
std::int64_t compute_no_slip_accelerations(Particles& p, const std::vector<std::int32_t>& rows,
                                           const std::vector<RigidBead>& beads,
                                           const NeighbourList& nl, const PeriodicBox& box,
                                           const QuinticKernel& kernel, const NoSlipSettings& s,
                                           int threads, PassBuffers* buffers = nullptr);

// Eq. 29: F_B = sum_{c in B} m a_c and T_B = sum (x_c - X_com) x m a_c, in creation order
// (the same bits for any thread count), into each bead's hydro_force and hydro_torque.
void bead_hydrodynamic_loads(const Particles& p, double mass, std::vector<RigidBead>& beads);

}  // namespace magchain::sph
