// One sphere in the SPH fluid against exact Stokes-flow results, shared by the tests
// (tests/unit/test_sph_beads.cpp) and the benchmark that tabulates them over
// resolutions and lattice placements (bench/bead_hydrodynamics.cpp).
//
// Both loads are averaged over a window of time, not read at one step: the fluid
// particles next to the sphere pass its frozen particles one lattice spacing at a time,
// and the lattice around it turns into a disordered arrangement once the fluid has moved
// a few radii, so the load drifts by a few per cent over tens to hundreds of time units
// (README, "Hydrodynamics against exact results").
#pragma once
#include <cmath>
#include <functional>

#include "engine/hydrodynamic_reference.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/param_schema.hpp"
#include "tests/support/sph_scenes.hpp"

namespace magchain::scenes {

struct LoadWindow {
  double from = 0, to = 0;  // average over steps with from <= t <= to (time units)
};

// Where the sphere sits, relative to the box centre (a lattice cell's centre: the sites
// are at (i + 1/2) dx): the tests' placement is a generic one; the README's table adds
// the lattice's special points.
inline const Vec3 kGenericPlacement(0.01, 0.02, -0.015);

// A change to the scene's parameters before it is built (e.g. another no-slip rule).
using ParamsEdit = std::function<void(Params&)>;

// A sphere held at rest in a periodic cube of side L, the fluid driven past it by a
// uniform body force and started at the expected mean velocity U = 0.02 (Re = 0.1), so
// that only the flow around the sphere has to develop (the box's own relaxation time,
// rho L^3/(6 pi eta a K), is about 90 time units). Returns the window average of
// F / (6 pi eta a U_mean) / K_Hasimoto(phi), U_mean the superficial velocity (fluid
// momentum / (rho L^3)) at each step, phi = 4/3 pi a^3 / L^3.
inline double drag_over_hasimoto(double dx, double L, LoadWindow w,
                                 const Vec3& centre = kGenericPlacement, int threads = 0,
                                 const ParamsEdit& edit = {}) {
  const double U = 0.02, eta = 0.2;
  const double phi = 4.0 / 3.0 * M_PI / (L * L * L);
  const double K = reference::hasimoto_K(phi);
  Params p = sph_beads(L, L, L, dx, w.to, {centre});
  p.fluid.threads = threads;
  if (edit) edit(p);
  p.flow.initial = "uniform";
  p.flow.velocity = U;
  p.flow.body_force = "constant";
  p.flow.force = 6 * M_PI * eta * U * K / (L * L * L * (1 - phi));
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  m.prescribe_bead(0, Vec3::Zero(), Vec3::Zero(), true);
  double sum = 0;
  long count = 0;
  while (sim->state().step < sim->setup().steps) {
    sim->step();
    if (sim->state().t < w.from) continue;
    const double u_mean = m.total_momentum().x() / (L * L * L);
    sum += m.beads()[0].hydro_force.x() / (6 * M_PI * eta * u_mean) / K;
    ++count;
  }
  return sum / static_cast<double>(count);
}

// A sphere turning at Omega = 0.02 about y in a periodic cube of side L: the window
// average of the torque over 8 pi eta a^3 Omega (1 + phi).
inline double torque_over_exact(double dx, double L, LoadWindow w,
                                const Vec3& centre = kGenericPlacement, int threads = 0,
                                const ParamsEdit& edit = {}) {
  const double W = 0.02, eta = 0.2;
  const double phi = 4.0 / 3.0 * M_PI / (L * L * L);
  const double exact = 8 * M_PI * eta * W * reference::rotating_sphere_periodic_factor(phi);
  Params p = sph_beads(L, L, L, dx, w.to, {centre});
  p.fluid.threads = threads;
  if (edit) edit(p);
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  m.prescribe_bead(0, Vec3::Zero(), Vec3(0, W, 0), false);
  double sum = 0;
  long count = 0;
  while (sim->state().step < sim->setup().steps) {
    sim->step();
    if (sim->state().t < w.from) continue;
    sum += -m.beads()[0].hydro_torque.y() / exact;
    ++count;
  }
  return sum / static_cast<double>(count);
}

}  // namespace magchain::scenes
