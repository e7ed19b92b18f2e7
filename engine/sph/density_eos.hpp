// Number density and equation of state (paper Sec. III A):
//   d_i = sum_j W(r_ij)  (self term included, as in the authors' code),  rho_i = m d_i,
//   P_i = p0 ((rho_i/rho0)^gamma - 1) + pb,  cs = sqrt(gamma p0/rho0).
#pragma once
#include "engine/sph/kernel_quintic.hpp"
#include "engine/sph/neighbour_list.hpp"
#include "engine/sph/particles.hpp"
#include "engine/sph/pass_buffers.hpp"
#include "engine/sph/simd_target.hpp"

namespace magchain::sph {

struct EquationOfState {
  double rho0, cs, gamma, pb;
  double p0() const { return rho0 * cs * cs / gamma; }
  double pressure(double rho) const;
};

// simd: the instruction set of the pass (engine/sph/simd_target.hpp; auto = the best);
// buffers: kept arrays for the pass (engine/sph/pass_buffers.hpp), or null.
void compute_density(Particles& p, const NeighbourList& nl, const PeriodicBox& box,
                     const QuinticKernel& kernel, int threads, SimdTarget simd = kSimdAuto,
                     PassBuffers* buffers = nullptr);

void compute_pressure(Particles& p, double mass, const EquationOfState& eos, int threads);

}  // namespace magchain::sph
