// SPH particle storage, structure of arrays. Fluid particles (bead = -1) and the frozen
// particles of the rigid beads (bead = its index, moving rigidly; in a pair with a fluid
// particle they carry the artificial no-slip velocity) live in the same arrays and
// take part in the same sums.
#pragma once
#include <cstdint>
#include <vector>

namespace magchain::sph {

struct Particles {
  std::vector<double> x, y, z;      // positions, wrapped into the box
  std::vector<double> vx, vy, vz;   // velocities
  std::vector<double> ax, ay, az;   // accelerations of the last force pass
  std::vector<double> d;            // number density d_i = sum_j W(r_ij) (self included)
  std::vector<double> p;            // pressure
  std::vector<std::int32_t> id;     // index at creation (stable across reordering)
  std::vector<std::int32_t> bead;   // -1: fluid; else the bead this particle belongs to
  std::vector<double> bx, by, bz;   // bead particles: position in the bead's body frame,
                                    // relative to the bead's centre of mass

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Reorders every array: new particle k is old particle order[k] (order may be shorter:
  // the particles it leaves out are removed).
  void permute(const std::vector<std::int32_t>& order);
};

}  // namespace magchain::sph
