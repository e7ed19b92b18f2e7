// Rigid beads made of frozen SPH particles (paper Sec. III A, docs/physics.md).
//
// Construction: the lattice particles inside each bead's sphere (|x - X| < a) are taken
// out of the fluid. By default ("quarter_pattern") they are replaced by the sites
// strictly inside the sphere of a lattice of the same spacing offset from the bead's
// centre by (1/4, 1/4, 1/4) dx: the same particles in every bead wherever it sits (35,
// 114 and 272 at dx = a/2, a/3, a/4, within 1-4 % of the sphere's volume in sites).
// That differs on purpose from the issue's "the particles inside each bead sphere
// become the bead" ("lattice": they stay as they are, 99-136 at a/3 by placement): with
// the lattice's own sites the torque on a turning bead at dx = a/3 spread over 0.926-1.011
// of 8 pi eta a^3 Omega with where the centre fell in a cell, outside the 3 % asked for;
// the pattern, with the no-slip rule's curvature term, holds 0.994-1.007 at the same five
// placements, drag 0.990-1.007 and the squeeze force within 10 %
// (docs/decisions/bead-particles.md). The other constructions stay as options: "lattice",
// concentric shells at radii a - (k - 1/2) dx ("shells", the authors' construction,
// docs/physics.md) and the pattern with o = 1/2 ("cell_pattern", 20 % more sites than the volume).
// Mass and inertia come from those particles (each of mass rho0 dx^3), as the issue asks: M = n m,
// the inertia tensor about their centre of mass. The authors' code (docs/physics.md) instead snaps
// bead centres to lattice sites and uses M = rho0 4/3 pi a^3, I = 0.4 M a^2; we keep the sphere
// centres where the scenario puts them (snapping would move a chain's beads, spaced by 2a + 0.005
// a, into contact), so the particles' centre of mass sits a small offset from the sphere centre and
// the body is integrated about its centre of mass.
//
// Motion: velocity-Verlet halves for the linear momentum M V and the angular momentum
// L (world frame) of each bead; the orientation advances by the exact rotation of
// Omega = R I_body^-1 R^T L over the step (unit quaternions, renormalised); every bead
// particle is placed at X_com + R r_body, with velocity V + Omega x (R r_body), so the
// particles keep their relative positions to round-off. A bead can instead have
// prescribed velocities (tests: drag, torque, approach), optionally with its position
// held fixed (a quasi-static resistance measurement at one geometry).
#pragma once
#include <vector>

#include "engine/sph/particles.hpp"
#include "engine/sph/periodic_box.hpp"
#include "engine/vec.hpp"

namespace magchain::sph {

struct RigidBead {
  double radius = 1;
  double mass = 0;                   // sum of its particles' masses
  Mat3 inertia_body = Mat3::Zero();  // about the centre of mass, body frame
  Mat3 inertia_body_inv = Mat3::Zero();
  Vec3 com = Vec3::Zero();          // centre of mass (not wrapped: beads move continuously)
  Vec3 centre_body = Vec3::Zero();  // sphere centre - com, body frame
  Quat q = Quat::Identity();        // body -> world
  Vec3 v = Vec3::Zero();            // velocity of the centre of mass
  Vec3 L = Vec3::Zero();            // angular momentum about the centre of mass, world frame
  Vec3 omega = Vec3::Zero();        // angular velocity, world frame
  Vec3 force = Vec3::Zero();        // total force of the last evaluation
  Vec3 torque = Vec3::Zero();       // total torque about the com of the last evaluation
  Vec3 hydro_force = Vec3::Zero();  // the SPH part (Eq. 29) of force and torque
  Vec3 hydro_torque = Vec3::Zero();
  bool prescribed = false;            // velocities given, not integrated
  bool hold_position = false;         // prescribed and not moving (frozen geometry)
  std::vector<std::int32_t> members;  // current indices of its particles, in creation order

  Vec3 centre() const { return com + q * centre_body; }
  // Velocity of the material point at world position offset r from the com.
  Vec3 velocity_at(const Vec3& r) const { return v + omega.cross(r); }
  Vec3 centre_velocity() const { return velocity_at(q * centre_body); }
  void update_omega();  // Omega from L and the current orientation
};

enum class BeadParticles { Lattice, Shells, CellPattern, QuarterPattern };

// Turns the particles inside each sphere (centres `centres`, radius a) into bead
// particles (Lattice), or replaces them by concentric shells of particles at radii
// a - (k - 1/2) dx (Shells) or by a lattice pattern of spacing dx inside the sphere
// (CellPattern, QuarterPattern; these change the particle count), and builds the beads.
// Throws std::invalid_argument when a sphere holds no lattice particle or two spheres
// claim the same particle.
std::vector<RigidBead> make_rigid_beads(Particles& p, const PeriodicBox& box, const Vec3s& centres,
                                        double radius, double particle_mass,
                                        BeadParticles kind = BeadParticles::Lattice, double dx = 0);

// Refreshes each bead's member indices after a reordering of the particles.
void index_bead_members(const Particles& p, std::vector<RigidBead>& beads);

// Places every bead particle rigidly (position wrapped into the box, velocity of the
// rigid motion) and adds the displacement of each to disp (for the list's skin test).
void place_bead_particles(Particles& p, const PeriodicBox& box, const std::vector<RigidBead>& beads,
                          std::vector<double>& dispx, std::vector<double>& dispy,
                          std::vector<double>& dispz);

}  // namespace magchain::sph
