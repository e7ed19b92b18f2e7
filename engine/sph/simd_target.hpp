// The SIMD instruction sets of the SPH pair passes (density, forces, the neighbour
// list's distance filter). Each pass is written once with Google Highway and compiled
// for every target of this architecture (x86: scalar (Highway's EMU128), SSE4, AVX2,
// AVX-512; Arm: NEON, SVE); the passes take a target, and "auto" picks the best one the
// running CPU has (docs/simd.md). Within one target the sums are in a fixed order, so
// the thread count does not change the bits; between targets they differ by rounding.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace magchain::sph {

// A Highway target bit (HWY_AVX3, HWY_AVX2, ...), or kSimdAuto.
using SimdTarget = std::int64_t;
inline constexpr SimdTarget kSimdAuto = 0;

// The targets compiled into this binary, best first (the portable one last).
std::vector<SimdTarget> compiled_simd_targets();
// The compiled targets this CPU can run, best first.
std::vector<SimdTarget> available_simd_targets();
// The best available target (what "auto" means).
SimdTarget best_simd_target();
// kSimdAuto -> best_simd_target(); any other target as it is.
SimdTarget resolve(SimdTarget t);
// The key's name of a target: "scalar", "sse4", "avx2", "avx512", "neon", "sve", ...
std::string simd_target_name(SimdTarget t);
// The names of the available targets, best first, comma-separated.
std::string available_simd_names();
// The names fluid.simd accepts (besides "auto").
std::vector<std::string> simd_key_choices();
// The target of a fluid.simd value: "auto" gives the best available one. Throws
// std::invalid_argument, naming the CPU's targets, for an unknown name or a target this
// binary or CPU cannot run.
SimdTarget simd_target_from_name(const std::string& name);

}  // namespace magchain::sph
