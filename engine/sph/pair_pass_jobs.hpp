// The inputs of the vectorised SPH pair passes (density_eos.cpp, forces_eq28.cpp), one
// struct per pass, handed to the pass compiled for the chosen SIMD target.
#pragma once
#include <cstdint>

#include "engine/sph/kernel_quintic.hpp"
#include "engine/sph/neighbour_list.hpp"
#include "engine/sph/periodic_box.hpp"

namespace magchain::sph {

// What both passes need to walk the pairs: the list, the periodic box and 1/h (the
// kernel's clamped brackets end it at the cut-off).
struct PairGeometry {
  const NeighbourList* list;
  double L[3], inv_L[3];
  double inv_h;
  // The list's far entries (NeighbourList::far_end) stay beyond 2h, where the kernel's
  // inner brackets (2 - q, 1 - q) are clamped to zero: the passes take the outer one alone
  // there, which gives the same bits.
  bool far_outer;
};

inline PairGeometry pair_geometry(const NeighbourList& nl, const PeriodicBox& box,
                                  const QuinticKernel& kernel) {
  return {&nl,
          {box.L[0], box.L[1], box.L[2]},
          {box.inv[0], box.inv[1], box.inv[2]},
          kernel.inv_h,
          nl.inner() * kernel.inv_h >= 2 * (1 - 1e-12)};
}

// Number density: d_i = w0 + sigma sum_j w(q_ij) over the list row of i.
struct DensityJob {
  const double* pos;  // 4 doubles a particle: x, y, z, unused
  PairGeometry pairs;
  double sigma, w0;
  double* d;  // out
};

// Pair forces of Eq. 28 (and the other viscous operators of fluid.viscous_operator).
struct ForceJob {
  // 8 doubles a particle: x, y, z, vx, vy, vz, P/d^2, A'/d^2 with A' = central when
  // velocity = 0 (the pass then takes the central coefficient from the records), else 1.
  const double* rec;
  PairGeometry pairs;
  const std::uint8_t* skip;  // rows left alone, or null
  double central;            // A, coefficient of (e.v_ij) e_ij W'/r (1/d_i^2 + 1/d_j^2)
  double velocity;           // B, coefficient of v_ij W'/r (1/d_i^2 + 1/d_j^2)
  double eps2;               // that term's W'/r is r W'/(r^2 + eps2) (Morris's regulariser)
  // -5 sigma/(h m): W'(r) = -5 sigma/h s(q), s the brackets' polynomial, so the row sums
  // of s times it are accelerations.
  double scale;
  double *ax, *ay, *az;  // out
};

// The pairs of a no-slip row with fluid particles (no_slip_forces.cpp), from the force
// pass's records (ForceJob::rec): the force pass's terms, and the stability limiter's.
struct PlainPairJob {
  const double* rec;
  PairGeometry pairs;
  double central, velocity, eps2;  // as ForceJob
  double force_scale;              // -5 sigma/h: the sums of s times it are W' terms
  double drag_scale;               // 5 sigma/h: minus that, for the drag tensor
};

// What PlainPairRow gives: f, the sum of the pair forces times m (Eq. 28's terms with
// W'); rrT (xx, yy, zz, xy, xz, yz), the sum of kappa r r^T with kappa = -A (1/d_i^2 +
// 1/d_j^2) W'/r^3, the viscous pairs' drag on v_i; velocity, the sum of the v_ij term's
// coefficient -B (1/d_i^2 + 1/d_j^2) W'/r r^2/(r^2 + e h^2) (its drag times the identity).
struct PlainPairSums {
  double f[3];
  double rrT[6];
  double velocity;
};

}  // namespace magchain::sph
