// Pressure and viscous forces of paper Eq. 28 (Espanol & Revenga 2003; Hu & Adams 2006):
//   m dv_i/dt = - sum_j (P_i/d_i^2 + P_j/d_j^2) W'(r_ij) e_ij
//               + sum_j (D+2) eta0 (1/d_i^2 + 1/d_j^2) W'(r_ij) (e_ij . v_ij)/r_ij e_ij
// with D = 3. Both terms are central (along e_ij) and antisymmetric in i, j, so linear
// and angular momentum are conserved. Each particle gathers its own sum over its
// neighbour list, in list order: the result does not depend on the thread count.
//
// fluid.viscous_operator swaps the viscous term (docs/viscous-operators.md); with
// F = (1/d_i^2 + 1/d_j^2) W'(r_ij)/r_ij each is
//   F [A (e_ij . v_ij) e_ij + B v_ij],
//   "paper"            A = (D+2) eta0, B = 0      (Eq. 28: shear eta0, bulk 5/3 eta0)
//   "espanol_revenga"  A = B = 5/6 eta0           (Espanol & Revenga 2003, zeta = 0)
//   "morris"           A = 0, B = eta0            (Morris, Fox & Zhu 1997; not central),
//                      with W'/r as r W'/(r^2 + 0.01 h^2), Morris's regularisation
// In the long-wave limit each gives (A/(D+2) + B) lap u + (2A/(D+2)) grad div u: shear
// viscosity eta0 for all three, bulk viscosity 2A/(D+2) - eta0/3 (5/3 eta0, 0, -1/3 eta0).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/sph/kernel_quintic.hpp"
#include "engine/sph/neighbour_list.hpp"
#include "engine/sph/pair_pass_jobs.hpp"
#include "engine/sph/particles.hpp"
#include "engine/sph/pass_buffers.hpp"
#include "engine/sph/simd_target.hpp"

namespace magchain::sph {

enum class ViscousOperator { Paper, EspanolRevenga, Morris };
// "paper", "espanol_revenga", "morris"; throws std::invalid_argument otherwise.
ViscousOperator viscous_operator_from_name(const std::string& name);

struct ViscousCoefficients {
  double central;      // A
  double velocity;     // B
  double regulariser;  // e: the B term's W'/r is r W'/(r^2 + e h^2) (Morris: 0.01)
};
ViscousCoefficients viscous_coefficients(ViscousOperator op, double eta);

// Accelerations a_i = (1/m) * (the sums above) into p.ax/ay/az, using the velocities
// (vx, vy, vz) (the predicted velocities of the integrator) and p.d, p.p. Rows with
// skip[i] != 0 are left alone (the particles next to beads, which no_slip_forces.hpp
// computes); skip may be null. simd: the instruction set of the pass
// (engine/sph/simd_target.hpp; auto = the best); buffers: kept arrays for the pass
// (engine/sph/pass_buffers.hpp), or null.
void compute_accelerations(Particles& p, const std::vector<double>& vx,
                           const std::vector<double>& vy, const std::vector<double>& vz,
                           const NeighbourList& nl, const PeriodicBox& box,
                           const QuinticKernel& kernel, double eta, double mass, int threads,
                           const std::uint8_t* skip = nullptr, SimdTarget simd = kSimdAuto,
                           ViscousOperator op = ViscousOperator::Paper,
                           PassBuffers* buffers = nullptr);

// The force pass's records (pair_pass_jobs.hpp, ForceJob::rec) of the particles with
// velocities (vx, vy, vz), for the viscous coefficients A = central, B = velocity.
void fill_force_records(const Particles& p, const std::vector<double>& vx,
                        const std::vector<double>& vy, const std::vector<double>& vz,
                        double central, double velocity, int threads, RecordVector& rec);

// The pairs of one no-slip row with fluid particles, vectorised as the force pass, from
// its records (fill_force_records with the same coefficients): for the rows that
// no_slip_forces.cpp computes, whose pairs with bead particles take other velocities.
class PlainPairs {
 public:
  // eps2: the v_ij term's regulariser e h^2 (absolute).
  PlainPairs(const RecordVector& records, const NeighbourList& nl, const PeriodicBox& box,
             const QuinticKernel& kernel, double central, double velocity, double eps2,
             SimdTarget simd);
  // Row i's pairs with the list entries nb[0, count), count a multiple of
  // NeighbourList::kRowPad (padded with i's entry); image: through the periodic box (a row
  // that is not interior()); limiter: also the drag sums (else they are 0).
  PlainPairSums row(std::int32_t i, bool image, const std::int32_t* nb, std::int64_t count,
                    bool limiter) const {
    PlainPairSums out;
    row_(job_, i, image, nb, count, limiter, out);
    return out;
  }

 private:
  PlainPairJob job_;
  void (*row_)(const PlainPairJob&, std::int64_t, bool, const std::int32_t*, std::int64_t, bool,
               PlainPairSums&);
};

}  // namespace magchain::sph
