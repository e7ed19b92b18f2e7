// The Rotne-Prager-Yamakawa mobility of equal spheres in a periodic orthorhombic box,
// for the `rpy` model in a box (fluid.rpy_box = "periodic"; docs/physics.md, *The rpy
// model*): each block of the free mobility (engine/hydro/rpy_mobility.hpp) summed over
// all periodic images by Ewald's method, with Hasimoto's convention (1959) that the
// box's mean velocity and angular velocity are zero (no k = 0 term), as in an SPH box
// whose fluid momentum is conserved.
//
// For spheres at least 2a apart every block is a derivative of the Oseen tensor
// G = (-I lap + grad grad) B / eta of the biharmonic B = -r/(8 pi):
//   tt = (1 + a^2/3 lap) G,   rt = (1/2) curl G = -(1/(2 eta)) A'(r) [e]x,
//   rr = (1/4) curl curl G = -(1/(4 eta)) (-I lap A + grad grad A),   A = lap B = -1/(4 pi r).
// Splits (xi the Ewald parameter, x = k^2/(4 xi^2)):
//   tt: Hasimoto's, the wave part weighted (1 + x) exp(-x) (Beenakker 1986, J. Chem.
//       Phys. 85, 1581), so that the real part decays like a Gaussian;
//   rt, rr: a Gaussian screening of A, A_real = -erfc(xi r)/(4 pi r); wave parts
//       (1/V) sum_k exp(-x) [-(1/2) sin(k.r) [k]x / k^2] and [(1/4) cos(k.r) (I - k k/k^2)].
// The self blocks add the sphere's own images to I/(6 pi eta a) and I/(8 pi eta a^3).
// A pair closer than 2a (the nearest image only: sides must be at least 4a) takes the
// overlap forms of the free tensor in place of its far forms. The sums do not depend on
// xi (tested), and tend to the free blocks as the box grows.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "engine/hydro/rpy_mobility.hpp"
#include "engine/vec.hpp"

namespace magchain::hydro {

class PeriodicRpy {
 public:
  // Spheres of radius a in fluid of viscosity eta in the box (sides >= 4a); xi = 0 takes
  // 1.5 sqrt(pi) / V^(1/3) (the fastest of 1 to 4 times sqrt(pi) / V^(1/3), measured on a
  // 32 x 16 x 32 box: 17 us a pair). Throws std::invalid_argument otherwise.
  PeriodicRpy(double a, double eta, const Vec3& box, double xi = 0);

  // The blocks of sphere i per force or torque on sphere j and all its images;
  // r = x_i - x_j (any image: the sums are periodic).
  using Blocks = PairBlocks;
  Blocks pair(const Vec3& r) const;
  // A sphere with its own images.
  const Blocks& self() const { return self_; }
  // The 6N x 6N grand mobility (as rpy_grand_mobility orders it). M is resized.
  void grand_mobility(const Vec3s& x, Eigen::MatrixXd& M) const;
  // The image of r nearest the origin.
  Vec3 nearest_image(const Vec3& r) const;

 private:
  struct Wave {
    Vec3 k;
    double tt, rot;   // 2/V times the weights of the half space's k
    Mat3 transverse;  // I - k k / k^2
    Mat3 curl;        // -(1/2) [k]x / k^2
  };
  Blocks real_space(const Vec3& d) const;  // one image at d (|d| > 0), far forms
  Blocks wave_space(const Vec3& r) const;

  double a_, eta_, xi_;
  Vec3 L_;
  std::vector<Wave> waves_;
  std::vector<Vec3> images_;  // lattice vectors n L within reach of the real-space sum
  Blocks self_;
};

}  // namespace magchain::hydro
