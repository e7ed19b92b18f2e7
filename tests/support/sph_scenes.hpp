// Small SPH scenes shared by the tests and the benchmarks.
#pragma once
#include <cmath>

#include "engine/params.hpp"

namespace magchain::scenes {

// A fluid-only SPH box at the paper's fluid parameters (rho0 = 1, eta0 = 0.2, cs = 2).
inline Params sph_box(double lx, double ly, double lz, double dx, double duration) {
  Params p;
  p.name = "sph_box";
  p.beads.count = 0;
  p.fluid.model = "sph";
  p.fluid.dx = dx;
  p.fluid.viscosity = 0.2;
  p.fluid.density = 1.0;
  p.fluid.sound_speed = 2.0;
  p.box = {lx, ly, lz};
  p.field.omega_is_ratio = false;
  p.field.omega = 0;
  p.time.duration = duration;
  p.time.samples_per_rotation = 10;
  return p;
}

// The thinnest box side that holds 3 cut-offs (3 h each) in whole lattice spacings.
inline double thin_side(double dx, double h_over_dx) { return std::ceil(9 * h_over_dx) * dx; }

// Kolmogorov flow: body force F sin(k y) along x, steady u_x = F/(nu k^2) sin(k y), here
// with U = F/(nu k^2). The box is thin in x and z (the flow does not depend on them) and
// one wavelength ly in y. from_steady: start at the steady profile instead of at rest.
inline Params kolmogorov(double dx, double ly, double U, double duration,
                         double h_over_dx = 1.0, bool from_steady = false) {
  const double t = thin_side(dx, h_over_dx);
  Params p = sph_box(t, ly, t, dx, duration);
  p.fluid.h_over_dx = h_over_dx;
  if (from_steady) {
    p.flow.initial = "kolmogorov";
    p.flow.velocity = U;
  }
  const double k = 2 * M_PI / ly, nu = p.fluid.viscosity / p.fluid.density;
  p.flow.body_force = "kolmogorov";
  p.flow.force = U * nu * k * k;
  return p;
}

// 2D Taylor-Green vortex in x-y, u = U sin kx cos ky, v = -U cos kx sin ky, decaying as
// exp(-2 nu k^2 t); one wavelength L across x and y, 9 dx thick in z.
inline Params taylor_green_2d(double dx, double L, double U, double duration,
                              double h_over_dx = 1.0) {
  Params p = sph_box(L, L, thin_side(dx, h_over_dx), dx, duration);
  p.fluid.h_over_dx = h_over_dx;
  p.flow.initial = "taylor_green_2d";
  p.flow.velocity = U;
  return p;
}

}  // namespace magchain::scenes

namespace magchain::scenes {

// Beads of radius 1 at the given centres (relative to the box centre) in a fluid box at
// the paper's fluid parameters, with no bead-bead forces unless switched on.
inline Params sph_beads(double lx, double ly, double lz, double dx, double duration,
                        const Vec3s& centres) {
  Params p = sph_box(lx, ly, lz, dx, duration);
  p.beads.count = static_cast<int>(centres.size());
  p.beads.layout = "positions";
  p.beads.positions = centres;
  p.magnetic.enabled = false;
  p.repulsion.enabled = false;
  p.lubrication.enabled = false;
  return p;
}

// The SPH chain benchmark's case (issue 4): the N = 7 chain at 1.6 w_c (Eq. 27) with the
// paper's Sec. IV parameters in a box (32 x 16 x 32 at dx = a/2: 131 k particles), one
// field rotation.
inline Params sph_chain(double lx, double ly, double lz, double dx, int threads) {
  Params p = sph_box(lx, ly, lz, dx, 1.0);  // the paper's fluid
  p.name = "bench_sph_chain";
  p.beads.count = 7;
  p.beads.layout = "straight";
  p.fluid.threads = threads;
  p.magnetic.F0 = 1.63;
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = 1.6;
  p.repulsion.F = 0.02115;
  p.repulsion.range = 0.001;
  p.time.duration = 0;
  p.time.rotations = 1;
  return p;
}

}  // namespace magchain::scenes
