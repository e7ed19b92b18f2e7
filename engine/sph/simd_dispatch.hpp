// Run-time choice among the Highway targets a pass was compiled for. Included by the
// pass files (density_eos.cpp, forces_eq28.cpp, neighbour_list.cpp) in their HWY_ONCE
// part, after hwy/foreach_target.h and hwy/highway.h have compiled the pass for every
// target. Unlike HWY_DYNAMIC_DISPATCH, which always takes the best target, this takes
// the one asked for (fluid.simd), so one binary can run and compare them all.
#pragma once
#include <hwy/highway.h>

#include <stdexcept>
#include <string>

#include "engine/sph/simd_target.hpp"

namespace magchain::sph {

template <class F>
struct SimdEntry {
  SimdTarget target;
  F* fn;  // null when this target was not compiled
};

// The entry of `target` (kSimdAuto: the best available).
template <class F, std::size_t N>
F* pick_simd(SimdTarget target, const SimdEntry<F> (&table)[N]) {
  const SimdTarget t = resolve(target);
  for (const auto& e : table)
    if (e.target == t && e.fn != nullptr) return e.fn;
  throw std::invalid_argument("SIMD target " + simd_target_name(t) +
                              " is not compiled into this pass");
}

}  // namespace magchain::sph

#if HWY_TARGETS & HWY_EMU128
#define MAGCHAIN_SIMD_FALLBACK HWY_EMU128
#elif HWY_TARGETS & HWY_SCALAR
#define MAGCHAIN_SIMD_FALLBACK HWY_SCALAR
#else
#define MAGCHAIN_SIMD_FALLBACK HWY_STATIC_TARGET
#endif

// The table of FUNC (a function of the per-target namespaces) over the targets
// simd_target.cpp names.
#define MAGCHAIN_SIMD_TABLE(FUNC)                                             \
  {                                                                           \
    {HWY_AVX3, HWY_CHOOSE_AVX3(FUNC)}, {HWY_AVX2, HWY_CHOOSE_AVX2(FUNC)},     \
        {HWY_SSE4, HWY_CHOOSE_SSE4(FUNC)}, {HWY_SVE2, HWY_CHOOSE_SVE2(FUNC)}, \
        {HWY_SVE, HWY_CHOOSE_SVE(FUNC)}, {HWY_NEON, HWY_CHOOSE_NEON(FUNC)},   \
        {MAGCHAIN_SIMD_FALLBACK, HWY_CHOOSE_FALLBACK(FUNC)},                  \
  }
