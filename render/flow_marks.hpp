// Marks of the flow on the Fig. 2 view (render.arrows, render.flow_lines), as geometry in
// world units of the x-z plane for the renderer to draw: velocity arrows on a coarse grid,
// and flow lines in the chain's frame, the streamlines of the in-plane velocity minus the
// rigid rotation at the field's rate omega about the chain's centre,
//   u'(x) = u(x) - omega e_y x (x - c)   (in x-z components: u - omega (-(z - c_z), x - c_x)),
// so that a chain following the field sees the liquid's circulation around itself.
#pragma once
#include <functional>
#include <vector>

#include "engine/vec.hpp"

namespace magchain {

// The velocity at (x, y0, z) of the slice, or false where there is none (inside a bead, no
// fluid within reach).
using PlaneVelocity = std::function<bool(double x, double z, Vec3& u)>;

struct FlowView {
  double x0 = 0, z0 = 0, x1 = 1, z1 = 1;  // the visible rectangle
  double cx = 0, cz = 0;                  // the chain's centre (the frame's axis)
  double omega = 0;                       // the frame's rotation rate (0: the lab frame)
};

struct Segment {
  double x0, z0, x1, z1;
};

// Arrows of the in-plane velocity (u_x, u_z) at the centres of cells of side `spacing`; the
// largest speed among them, or vmax when > 0, draws `spacing` long. Each arrow is a shaft
// and two head strokes.
std::vector<Segment> velocity_arrows(const PlaneVelocity& u, const FlowView& v, double spacing,
                                     double vmax);

// Flow lines of u' seeded at the centres of cells of side `spacing`, traced both ways by
// second-order Runge-Kutta steps of length `step` along the direction of u' until they leave
// the view, reach a point without velocity, fall below 1e-3 of the largest seed speed in the
// lab frame, close on themselves (a vortex) or
// reach `max_length` each way. A cell a line has passed through seeds no other line, so the
// lines spread over the view instead of piling up. Each line is a polyline (y = 0).
std::vector<std::vector<Vec3>> flow_lines(const PlaneVelocity& u, const FlowView& v, double spacing,
                                          double step, double max_length);

}  // namespace magchain
