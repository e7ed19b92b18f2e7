// One sphere, or two approaching, in the SPH fluid against exact Stokes-flow results,
// shared by the tests (tests/unit/test_sph_beads.cpp) and the benchmarks that tabulate
// them over resolutions and lattice placements (bench/bead_hydrodynamics.cpp,
// bench/squeeze_force.cpp).
//
// Both loads are averaged over a window of time, not read at one step: the fluid
// particles next to the sphere pass its frozen particles one lattice spacing at a time,
// and the lattice around it turns into a disordered arrangement once the fluid has moved
// a few radii, so the load drifts by a few per cent over tens to hundreds of time units
// (docs/validation.md).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "engine/models/sph_model.hpp"
#include "engine/param_schema.hpp"
#include "engine/reference/hydrodynamic_reference.hpp"
#include "engine/sph/periodic_box.hpp"
#include "tests/support/sph_scenes.hpp"

namespace magchain::scenes {

struct LoadWindow {
  double from = 0, to = 0;  // average over steps with from <= t <= to (time units)
};

// Where the sphere sits, relative to the box centre (a lattice cell's centre: the sites
// are at (i + 1/2) dx): the tests' placement is a generic one; docs/validation.md's table adds
// the lattice's special points.
inline const Vec3 kGenericPlacement(0.01, 0.02, -0.015);

// A change to the scene's parameters before it is built (e.g. another no-slip rule).
using ParamsEdit = std::function<void(Params&)>;

// The fluid of a periodic cube of side L (viscosity eta, one sphere of radius 1 at rest)
// started at velocity U along x and driven by the uniform body force that holds that
// mean against the sphere's Hasimoto drag.
inline void drive_fluid_past_sphere(Params& p, double U, double L, double eta) {
  const double phi = 4.0 / 3.0 * M_PI / (L * L * L);
  p.flow.initial = "uniform";
  p.flow.velocity = U;
  p.flow.body_force = "constant";
  p.flow.force = 6 * M_PI * eta * U * reference::hasimoto_K(phi) / (L * L * L * (1 - phi));
}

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
  drive_fluid_past_sphere(p, U, L, eta);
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

// The turning sphere's rate, and the window its torque is averaged over. The bead's
// particles and the fluid around it start on one cubic lattice, and a quarter turn
// about a lattice axis (pi/2/Omega = 78.5 time units) brings the bead's particles back
// onto (nearly, the axis being off a lattice point) that lattice's pattern: the torque
// oscillates with that period (measured at dx = a/3, the tests' placement, in bins of 10
// time units: 0.934 at t = 30-50, 0.984 at 90-100, 0.966 at 110-130, 0.986 at 140-150),
// and the first quarter turn holds the start-up dip as the flow sets in and the ordered
// lattice around the bead breaks up (its lowest bin 0.934; the later quarters' lowest
// about 0.966). So the window is the second quarter turn, one whole period after the
// first (the quarters' means: docs/decisions/bead-particles.md).
inline constexpr double kTurnRate = 0.02;
inline LoadWindow quarter_turn_window() {
  const double quarter = M_PI / 2 / kTurnRate;
  return {quarter, 2 * quarter};
}

// The fluid's flow around the turning sphere, fitted in shells of radius [r0, r1) to the
// rotlet of the torque T, u = T/(8 pi eta) y x r / r^3 (unbounded fluid): amplitude A
// from u.(y x r) = A |y x r|^2 / r^3 by least squares over the fluid particles, reported
// as A / (Omega a^3) (1 for a no-slip sphere in unbounded fluid, the torque over 8 pi eta
// a^3 Omega in general). Away from the surface and from the images (about 1.4-2 a in the
// cube of side 8 a) it says how much the fluid itself turns, whatever the bead's force
// read-out; the periodic images lower it further out.
struct RotletShell {
  double r0 = 0, r1 = 0, amplitude = 0;
};

struct TurningSphereLoads {
  double torque = 0;                // window mean, over 8 pi eta a^3 Omega (1 + phi)
  std::vector<RotletShell> shells;  // window mean of the fit, every 10th step
};

// A sphere turning at Omega = kTurnRate about y in a periodic cube of side L: the window
// average of the torque over 8 pi eta a^3 Omega (1 + phi), and the flow fitted in the
// shells between consecutive `shell_edges` (in radii; none: the torque alone).
inline TurningSphereLoads turning_sphere_loads(double dx, double L, LoadWindow w,
                                               const Vec3& centre, int threads,
                                               const ParamsEdit& edit,
                                               const std::vector<double>& shell_edges) {
  const double W = kTurnRate, eta = 0.2;
  const double phi = 4.0 / 3.0 * M_PI / (L * L * L);
  const double exact = 8 * M_PI * eta * W * reference::rotating_sphere_periodic_factor(phi);
  Params p = sph_beads(L, L, L, dx, w.to, {centre});
  p.fluid.threads = threads;
  if (edit) edit(p);
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  m.prescribe_bead(0, Vec3::Zero(), Vec3(0, W, 0), false);
  const std::size_t nshell = shell_edges.size() > 1 ? shell_edges.size() - 1 : 0;
  std::vector<double> num(nshell, 0.0), den(nshell, 0.0);
  const Vec3 X = Vec3(p.box.lx, p.box.ly, p.box.lz) / 2 + centre;  // the sphere's centre
  const sph::PeriodicBox box(Vec3(p.box.lx, p.box.ly, p.box.lz));
  double sum = 0;
  long count = 0;
  while (sim->state().step < sim->setup().steps) {
    sim->step();
    if (sim->state().t < w.from) continue;
    sum += -m.beads()[0].hydro_torque.y() / exact;
    ++count;
    if (nshell == 0 || sim->state().step % 10 != 0) continue;
    const auto& q = m.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.bead[i] >= 0) continue;
      const Vec3 r(sph::PeriodicBox::image(q.x[i] - X.x(), box.L[0], box.inv[0]),
                   sph::PeriodicBox::image(q.y[i] - X.y(), box.L[1], box.inv[1]),
                   sph::PeriodicBox::image(q.z[i] - X.z(), box.L[2], box.inv[2]));
      const double R = r.norm();
      const auto it = std::upper_bound(shell_edges.begin(), shell_edges.end(), R);
      if (it == shell_edges.begin() || it == shell_edges.end()) continue;
      const std::size_t k = static_cast<std::size_t>(it - shell_edges.begin()) - 1;
      const Vec3 t = Vec3(0, 1, 0).cross(r);
      const double g = t.squaredNorm() / (R * R * R);
      num[k] += Vec3(q.vx[i], q.vy[i], q.vz[i]).dot(t) * g;
      den[k] += g * g;
    }
  }
  TurningSphereLoads out;
  out.torque = sum / static_cast<double>(count);
  for (std::size_t k = 0; k < nshell; ++k)
    out.shells.push_back(
        {shell_edges[k], shell_edges[k + 1], den[k] > 0 ? num[k] / den[k] / W : 0});
  return out;
}

inline double torque_over_exact(double dx, double L, LoadWindow w,
                                const Vec3& centre = kGenericPlacement, int threads = 0,
                                const ParamsEdit& edit = {}) {
  return turning_sphere_loads(dx, L, w, centre, threads, edit, {}).torque;
}

// Two spheres approaching along x, each at U = 0.01 (relative speed 0.02, Re = 0.05),
// from a gap of 1.2 a, centred on offset + the box centre, with the lubrication
// correction on. At each of the gaps (descending) the first step at or below it gives
// the SPH force (the pair's mean, along the line of centres), the correction, and the
// exact squeeze force in unbounded fluid and in the periodic box (Stokesian-dynamics
// image correction, engine/hydrodynamic_reference.hpp). The run stops at a gap of
// 0.009 a. Throws what the engine throws if the run goes unstable.
struct SqueezeProbe {
  double gap = 0, sph = 0, correction = 0, exact_free = 0, exact_box = 0;
  double speed = 0;    // the relative speed of approach
  LubricationLaw law;  // the run's correction (cut-off lubrication.sph_cutoff, shifted)
  double ratio() const { return (sph + correction) / exact_box; }
  // The ratio had the correction been cut off at `cutoff` instead: the beads' motion is
  // prescribed, so the correction does not act back on the SPH force.
  double ratio_with_cutoff(double cutoff) const {
    LubricationLaw other = law;
    other.cutoff = cutoff;
    return (sph + other.resistance(gap, 1, 1).normal * speed) / exact_box;
  }
};

inline std::vector<SqueezeProbe> squeeze_probes(double dx, const Vec3& box, const Vec3& offset,
                                                const std::vector<double>& gaps, int threads = 0,
                                                const ParamsEdit& edit = {}) {
  const double U = 0.01, s0 = 1.2, eta = 0.2;
  const Vec3 half(1 + s0 / 2, 0, 0);
  Params p = sph_beads(box.x(), box.y(), box.z(), dx, (s0 - 0.009) / (2 * U),
                       {offset - half, offset + half});
  p.lubrication.enabled = true;
  p.fluid.threads = threads;
  if (edit) edit(p);
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  m.prescribe_bead(0, Vec3(U, 0, 0), Vec3::Zero(), false);
  m.prescribe_bead(1, Vec3(-U, 0, 0), Vec3::Zero(), false);
  std::vector<SqueezeProbe> out;
  while (sim->state().step < sim->setup().steps && out.size() < gaps.size()) {
    sim->step();
    const double s = m.bead_separation(1, 0).norm() - 2;
    if (s > gaps[out.size()]) continue;
    SqueezeProbe q;
    q.gap = s;
    q.sph = 0.5 * (m.beads()[1].hydro_force.x() - m.beads()[0].hydro_force.x());
    q.correction = m.lubrication_resistance(0, 1).normal * 2 * U;
    q.speed = 2 * U;
    q.law = m.lubrication_law();
    q.exact_free = reference::approach_force(s, 1, eta, 2 * U);
    q.exact_box = q.exact_free * reference::approach_lambda_periodic(s, 1, box, Vec3(1, 0, 0)) /
                  reference::approach_lambda(s, 1);
    out.push_back(q);
  }
  return out;
}

// The squeeze runs over placements of the pair on the lattice: its centre shifted along x
// by k dx/x_steps (k = 0 .. x_steps - 1, a lattice period) and across by four fixed
// offsets (the first, (0, 0.013, 0.021), was the single placement of earlier versions'
// test). Shifts s and dx - s are mirror images (the spheres swap places on the lattice)
// and give the same forces, so the 16 runs of x_steps = 4 hold 12 distinct placements
// sampling the period uniformly.
// A run that goes unstable or ends early is left out and named in `failures`.
struct SqueezePlacements {
  std::vector<Vec3> offsets;
  std::vector<std::vector<SqueezeProbe>> runs;  // runs[r][g]: placement r at gaps[g]
  std::vector<std::string> failures;
  // Every placement's ratio at gaps[g], with the correction cut off at `cutoff`, ascending.
  std::vector<double> sorted_ratios(std::size_t g, double cutoff) const {
    std::vector<double> v;
    for (const auto& run : runs) v.push_back(run[g].ratio_with_cutoff(cutoff));
    std::sort(v.begin(), v.end());
    return v;
  }
  static double median_of_sorted(const std::vector<double>& v) {
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  }
  // The median over the placements of each gap's ratio.
  std::vector<double> median_ratios(double cutoff) const {
    std::vector<double> out;
    for (std::size_t g = 0; !runs.empty() && g < runs.front().size(); ++g)
      out.push_back(median_of_sorted(sorted_ratios(g, cutoff)));
    return out;
  }
};

inline const std::vector<double>& squeeze_gaps() {
  static const std::vector<double> gaps{1.0, 0.7,  0.5, 0.4,  0.3,  0.25,
                                        0.2, 0.15, 0.1, 0.05, 0.02, 0.01};
  return gaps;
}

inline SqueezePlacements squeeze_placements(double dx, const Vec3& box, int x_steps,
                                            int threads = 0, const ParamsEdit& edit = {}) {
  const Vec3 across[] = {{0, 0.013, 0.021}, {0, 0.1, 0.05}, {0, 0.167, 0.167}, {0, 0.07, 0.12}};
  const auto& gaps = squeeze_gaps();
  SqueezePlacements out;
  for (const Vec3& c : across)
    for (int k = 0; k < x_steps; ++k) {
      const Vec3 offset = c + Vec3(k * dx / x_steps, 0, 0);
      char where[96];
      std::snprintf(where, sizeof where, "offset (%.3f, %.3f, %.3f): ", offset.x(), offset.y(),
                    offset.z());
      try {
        auto got = squeeze_probes(dx, box, offset, gaps, threads, edit);
        if (got.size() != gaps.size()) {
          out.failures.push_back(where + std::string("the run ended before the last gap"));
          continue;
        }
        out.offsets.push_back(offset);
        out.runs.push_back(std::move(got));
      } catch (const std::exception& e) {  // an unstable run
        out.failures.push_back(where + std::string(e.what()));
      }
    }
  return out;
}

}  // namespace magchain::scenes
