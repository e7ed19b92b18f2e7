// The fluid velocity of an SPH snapshot on the view's slice plane y = y0, as the Fig. 2 view
// draws it with render.fluid = "field": the normalised SPH interpolant with the model's own
// quintic kernel (engine/sph/kernel_quintic.hpp, support 3h),
//   u(x) = sum_j V_j v_j W(|x - x_j|, h) / sum_j V_j W(|x - x_j|, h),
// the denominator being the Shepard sum (about 1 in the bulk), so a uniform flow is
// reproduced exactly and the field stays right next to beads and slab edges where the
// kernel's support is only partly filled. The stream keeps positions and velocities, not
// densities, so every particle has the lattice volume V_j = dx^3; with the density within
// a few per cent of rho0 (summary.json's density_error_max) the weights differ from
// m_j / rho_j by as much.
//
// The grid is sampled at cell centres, (x0 + (i + 0.5) s, y0, z0 + (k + 0.5) s), row k = 0
// first; the periodic box (lengths > 0) wraps the particles, so a view larger than the box
// shows the periodic continuation. Samples inside a bead, or where the Shepard sum is below
// kMinShepard (no fluid within 3h), are flagged and carry zero velocity.
#pragma once
#include <vector>

#include "engine/snapshot.hpp"

namespace magchain {

struct SliceGrid {
  double x0 = 0, z0 = 0, y0 = 0;  // the grid's corner and plane
  double spacing = 1;             // s, world units between samples
  int nx = 0, nz = 0;
};

struct SliceField {
  std::vector<Vec3> u;                  // interpolated velocity, nx * nz
  std::vector<double> shepard;          // sum_j V_j W: 1 in the bulk of a uniform lattice
  std::vector<unsigned char> no_fluid;  // 1 inside a bead or with no fluid within reach
};

constexpr double kMinShepard = 0.05;

// The grid that covers a w x h pixel view centred at (cx, cz) on the plane y0, at ppu pixels
// per world unit: a sample every `px_per_sample` pixels, but no finer than h/4 (the field
// has no detail below h).
SliceGrid view_slice_grid(double cx, double cz, double y0, double ppu, int w, int h,
                          int px_per_sample, double smoothing_length);

// box: the periodic lengths (a zero component: not periodic along it); h the smoothing
// length, dx the lattice spacing (V_j = dx^3). Every sample summed over its particles.
SliceField sph_slice_field(const FluidState& fluid, const BeadState& beads, const Vec3& box,
                           double h, double dx, const SliceGrid& grid);

// The coarsest spacing, in units of h, at which the sums are taken for the refined field.
constexpr double kMaxRefinedSpacing = 0.5;

// The same field, what the renderer draws: where twice the grid's spacing is at most
// kMaxRefinedSpacing h, the four kernel sums (the Shepard sum and the three of V W v:
// smooth functions of the place, sums of a C4 kernel) are taken at every second sample
// along both axes and the others are the midpoints of the six around them (along x, then
// z: an error of 5/1024 (2 s)^6 f^(6)), then divided and flagged as above. A quarter of the
// samples summed; the speed differs from sph_slice_field's by at most 0.5 % of its largest
// value (1.3 levels of the automatic colour scale; tests/render/test_sph_slice_field.cpp,
// and bench_render prints it for the live benchmark's SPH chain). Coarser grids are
// summed at every sample.
SliceField sph_slice_field_refined(const FluidState& fluid, const BeadState& beads, const Vec3& box,
                                   double h, double dx, const SliceGrid& grid);

// The field at (x, z) of the plane, bilinear between the four samples around it; false
// when one of them has no fluid or the point is outside the grid's sample centres.
bool sample_slice_field(const SliceField& f, const SliceGrid& g, double x, double z, Vec3& u);

}  // namespace magchain
