// Semi-implicit integration of the dissipative bead forces (Stokes drag and the
// lubrication of Eqs. 30-31) by the pairwise splitting of Bian & Ellero (2014, paper
// ref. 29), as the authors' code does it (docs/physics.md): after the explicit kick with the
// other forces, the velocities solve the backward-Euler step
//   m_i v_i' = m_i v_i* - h zeta v_i' + h sum_j F^lub_ij(v')         (1)
// with the geometry of the step frozen. Each lubricated pair's relative velocity is
// solved exactly from its own equation, holding the other pairs' forces at their
// latest values,
//   v_ab' = (1 + (h/mu') P)^-1 u_ab,  P = A ee + B (1 - ee),  mu' = m'_a m'_b/(m'_a + m'_b),
// m' = m + h zeta, u the velocities the beads would have without this pair; pairs are
// swept in a fixed order (Gauss-Seidel) until the pair forces stop changing. The pair
// forces are equal and opposite at every stage, so the momentum change is exactly
// that of the drag (none without drag), at any tolerance. Backward Euler makes the
// step unconditionally stable and gives the exact terminal velocity under a steady
// force, for any step.
//
// implicit_dissipation_direct solves (1) at once with a dense Cholesky factorisation:
// the slow, obvious reference the sweep is tested against.
#pragma once
#include <vector>

#include "engine/vec.hpp"

namespace magchain {

struct LubricatedPair {
  int a, b;
  Vec3 e;             // unit vector from b to a
  double normal;      // A >= 0
  double tangential;  // B >= 0
};

struct SweepStats {
  int sweeps = 0;
  double residual = 0;  // last largest change of a pair's velocity, relative
  bool converged = false;
};

// v holds v* on entry and v' on return. drag = zeta (0 for none).
SweepStats lubrication_pair_sweep(const std::vector<LubricatedPair>& pairs,
                                  const std::vector<double>& mass, double drag, double h,
                                  int max_sweeps, double tolerance, Vec3s& v);

void implicit_dissipation_direct(const std::vector<LubricatedPair>& pairs,
                                 const std::vector<double>& mass, double drag, double h, Vec3s& v);

}  // namespace magchain
