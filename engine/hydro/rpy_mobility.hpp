// The Rotne-Prager-Yamakawa mobility of equal spheres in unbounded fluid, for the `rpy`
// bead model (docs/physics.md, *The rpy model*): the velocity U_i and angular velocity
// W_i of sphere i per force F_j and torque T_j on sphere j (Rotne & Prager 1969,
// Yamakawa 1970; the forms for overlapping spheres are Wajnryb, Zuk, Ekiel-Jezewska &
// Szymczak 2013, J. Fluid Mech. 731, R3). With r = x_i - x_j, e = r/r, radius a:
//
//   r >= 2a:  tt = 1/(8 pi eta r) [ (1 + 2a^2/(3r^2)) I + (1 - 2a^2/r^2) e e ]
//             rr = 1/(16 pi eta r^3) [ 3 e e - I ]
//             rt = -1/(8 pi eta r^2) [e]x          (W_i = rt F_j: (F_j x r)/(8 pi eta r^3))
//   r <  2a:  tt = 1/(6 pi eta a) [ (1 - 9r/(32a)) I + (3r/(32a)) e e ]
//             rr = 1/(8 pi eta a^3) [ (1 - 27r/(32a) + 5r^3/(64a^3)) I
//                                     + (9r/(32a) - 3r^3/(64a^3)) e e ]
//             rt = -1/(16 pi eta a^2) (r/a - 3r^2/(8a^2)) [e]x
//   self:     tt = I/(6 pi eta a) (Eq. 14),  rr = I/(8 pi eta a^3) (Eq. 15),  rt = 0,
//
// [e]x the cross-product matrix ([e]x v = e x v) and tr_ij = rt_ji^T. The overlap forms
// join the far forms with their first derivatives at r = 2a, and the grand mobility
// stays symmetric positive definite for every configuration, overlapping or not (it is
// the mobility of force densities spread on the spheres' surfaces). The paper's
// lubrication (Eqs. 30-31) is not in it: the rpy model adds that near field as a
// resistance (engine/hydro/near_field.hpp).
#pragma once
#include <Eigen/Core>

#include "engine/vec.hpp"

namespace magchain::hydro {

// The blocks of a pair at separation r = x_i - x_j (r != 0): the velocity of i per force
// on j (tt), the angular velocity of i per force on j (rt) and per torque on j (rr).
Mat3 rpy_tt(const Vec3& r, double a, double eta);
Mat3 rpy_rt(const Vec3& r, double a, double eta);
Mat3 rpy_rr(const Vec3& r, double a, double eta);

// The blocks of sphere i per force or torque on sphere j.
struct PairBlocks {
  Mat3 tt, rt, rr;  // U_i per F_j, W_i per F_j, W_i per T_j
};

// The 6N x 6N grand mobility of n spheres, ordered (U_1, W_1, U_2, W_2, ...) per
// (F_1, T_1, F_2, T_2, ...), from the blocks of each pair i < j (pair(i, j), r = x_i - x_j;
// the blocks of j per i are tt, -rt and rr, as tt and rr are even in r and rt odd) and of
// each sphere itself. M is resized.
template <class Pair>
void assemble_grand_mobility(std::size_t n, Pair&& pair, const PairBlocks& self,
                             Eigen::MatrixXd& M) {
  const auto N = static_cast<Eigen::Index>(n);
  M.setZero(6 * N, 6 * N);
  for (Eigen::Index i = 0; i < N; ++i) {
    M.block<3, 3>(6 * i, 6 * i) = self.tt;
    M.block<3, 3>(6 * i + 3, 6 * i) = self.rt;
    M.block<3, 3>(6 * i, 6 * i + 3) = self.rt.transpose();
    M.block<3, 3>(6 * i + 3, 6 * i + 3) = self.rr;
    for (Eigen::Index j = i + 1; j < N; ++j) {
      const PairBlocks b = pair(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
      M.block<3, 3>(6 * i, 6 * j) = b.tt;
      M.block<3, 3>(6 * j, 6 * i) = b.tt.transpose();
      M.block<3, 3>(6 * i + 3, 6 * j + 3) = b.rr;
      M.block<3, 3>(6 * j + 3, 6 * i + 3) = b.rr.transpose();
      M.block<3, 3>(6 * i + 3, 6 * j) = b.rt;
      M.block<3, 3>(6 * j, 6 * i + 3) = b.rt.transpose();
      M.block<3, 3>(6 * j + 3, 6 * i) = -b.rt;
      M.block<3, 3>(6 * i, 6 * j + 3) = -b.rt.transpose();
    }
  }
}

// The far forms (r >= 2a) of the three blocks, evaluated at any r != 0: what an Ewald sum
// holds for a pair whose overlap forms replace them (engine/hydro/periodic_rpy.hpp).
Mat3 rpy_tt_far(const Vec3& r, double a, double eta);
Mat3 rpy_rt_far(const Vec3& r, double a, double eta);
Mat3 rpy_rr_far(const Vec3& r, double a, double eta);
PairBlocks rpy_far_blocks(const Vec3& r, double a, double eta);

// The grand mobility of spheres of radius a at x in unbounded fluid.
void rpy_grand_mobility(const Vec3s& x, double a, double eta, Eigen::MatrixXd& M);

// [v]x: the matrix of v x .
Mat3 cross_matrix(const Vec3& v);

}  // namespace magchain::hydro
