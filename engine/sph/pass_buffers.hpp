// The arrays the SPH passes fill at every step (and how they share their rows among
// threads), kept by their owner (SphModel) from one
// step to the next, so that a step allocates and zero-fills nothing: at the paper's box
// (1.69 M particles) the force pass's records alone are 108 MB, which a fresh vector at
// every step takes from the system (page faults) and clears before the pass writes it.
// A pass given no buffers makes its own.
#pragma once
#include <cstddef>
#include <new>
#include <vector>

#include "engine/sph/balanced_rows.hpp"

namespace magchain::sph {

// Storage that starts on a cache line (64 bytes), so that a pass's 64-byte record of a
// particle is one line and no load of a record or of half of one straddles two.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlign); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const {
    return false;
  }
};

// The records the pair passes read their neighbours from.
using RecordVector = std::vector<double, CacheLineAllocator<double>>;

struct PassBuffers {
  RecordVector positions;     // compute_density: x, y, z, 0 per particle
  RecordVector records;       // compute_accelerations: 8 doubles per particle
  std::vector<double> gamma;  // compute_no_slip_accelerations: 1 except during it
  // How the density and force passes share their rows among the threads (learnt).
  BalancedRows density_rows, force_rows;
};

}  // namespace magchain::sph
