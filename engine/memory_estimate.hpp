// The memory a run will need, estimated from its parameters before anything is
// allocated, against the memory this process can have: a scenario that cannot fit is
// refused at once, naming the key that drives the estimate (beads.count; the box and
// fluid.dx), instead of ending in std::bad_alloc, or in the kernel's out-of-memory
// killer, after a long set-up.
#pragma once
#include <string>

#include "engine/params.hpp"

namespace magchain {

struct MemoryEstimate {
  double bytes = 0;   // the peak, from the terms below
  std::string key;    // the key that drives it (named by the refusal)
  std::string terms;  // how it was counted ("144 N^2 bytes: ...")
};

// The bound on what this process may allocate: the least of the machine's physical
// memory (sysconf), the control group's memory.max and the address-space and data limits
// (ulimit -v, -d), with which of them it is.
struct MemoryBound {
  double bytes = 0;
  std::string what;  // "the machine's physical memory", "ulimit -v", ...
};
MemoryBound memory_bound();

// Estimates of the two kinds of model, for their rows in engine/model_traits.cpp.
// Bead models with a dense 3N x 3N system (overdamped lubrication: the resistance matrix
// and its Cholesky factor; inertial with lubrication.solver = "direct": the matrix and
// its factor), else terms linear in N.
MemoryEstimate dense_bead_memory(const Params& p);
// Bead models with a dense 6N x 6N grand mobility (rpy): the mobility, the resistance, their
// factors and the products of a step, seven such matrices of doubles.
MemoryEstimate dense_mobility_memory(const Params& p);
// Fluid particles on a lattice filling the box: box volume / dx^3 particles at the bytes
// per particle measured at the paper's box (docs/paper-box.md: 1,474 at the first
// neighbour-list build), its neighbour-list share scaled with the cut-off's volume.
MemoryEstimate lattice_particle_memory(const Params& p);

// "14.4 GB" (decimal units, as the measurements in docs/ give them).
std::string format_bytes(double bytes);

// Throws ParamException naming the estimate's key, the estimate and the bound when the
// estimate of the run's model exceeds memory_bound(); nothing for a model without one.
void check_memory(const Params& p);
// The same against a given bound (the tests).
void check_memory(const Params& p, const MemoryBound& bound);

}  // namespace magchain
