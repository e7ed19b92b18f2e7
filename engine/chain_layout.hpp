// Initial bead layouts: a straight chain along the field at t = 0 (paper Sec. IV A), or a
// given list of centres.
#pragma once
#include "engine/params.hpp"
#include "engine/snapshot.hpp"

namespace magchain {

// N centres on a line through the origin at angle `angle` in the x-z plane, spaced
// by 2a + gap, centred on the origin.
Vec3s straight_chain(int count, double radius, double gap, double angle);

// Bead state at rest for the given centres (mass and inertia from the bead density).
BeadState beads_at_rest(const Vec3s& x, double radius, double density);

}  // namespace magchain
