// Tiny scenes shared by tests and benchmarks, so the two never drift apart.
#pragma once
#include "engine/params.hpp"

namespace magchain::scenes {

// The paper's Sec. IV chain (F0 = 1.63, eta = 0.2, Frep = 0.02115, 1/tau = 0.001) with N
// beads at omega = ratio * w_c(Eq. 27), for the given number of field rotations.
inline Params paper_chain(int n, double ratio, double rotations,
                          const char* dynamics = "overdamped") {
  Params p;
  p.name = "test_chain";
  p.beads.count = n;
  p.fluid.dynamics = dynamics;
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = ratio;
  p.time.rotations = rotations;
  return p;
}

// The same chain in the bead model `model` ("stokes", "rpy").
inline Params model_chain(const char* model, int n, double ratio, double rotations) {
  Params p = paper_chain(n, ratio, rotations);
  p.fluid.model = model;
  return p;
}

// Beads at the given centres under a field that stands still (omega = 0), for one time
// unit: a scene for the forces and resistances of one configuration.
inline Params beads_at(const Vec3s& centres, const char* model = "stokes") {
  Params p;
  p.fluid.model = model;
  p.beads.count = static_cast<int>(centres.size());
  p.beads.layout = "positions";
  p.beads.positions = centres;
  p.field.omega_is_ratio = false;
  p.field.omega = 0;
  p.time.duration = 1;
  return p;
}

// Two beads along x at surface gap `gap`.
inline Params bead_pair(double gap, const char* model = "stokes") {
  return beads_at({Vec3(0, 0, 0), Vec3(2 + gap, 0, 0)}, model);
}

}  // namespace magchain::scenes
