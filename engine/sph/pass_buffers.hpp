// The arrays the SPH passes fill at every step (and how they share their rows among
// threads), kept by their owner (SphModel) from one
// step to the next, so that a step allocates and zero-fills nothing: at the paper's box
// (1.69 M particles) the force pass's records alone are 108 MB, which a fresh vector at
// every step takes from the system (page faults) and clears before the pass writes it.
// A pass given no buffers makes its own.
#pragma once
#include <vector>

#include "engine/sph/balanced_rows.hpp"

namespace magchain::sph {

struct PassBuffers {
  std::vector<double> positions;  // compute_density: x, y, z, 0 per particle
  std::vector<double> records;    // compute_accelerations: 8 doubles per particle
  std::vector<double> gamma;      // compute_no_slip_accelerations: 1 except during it
  // How the density and force passes share their rows among the threads (learnt).
  BalancedRows density_rows, force_rows;
};

}  // namespace magchain::sph
