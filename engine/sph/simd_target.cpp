#include "engine/sph/simd_target.hpp"

#include <hwy/highway.h>

#include <stdexcept>

namespace magchain::sph {

namespace {

struct Named {
  SimdTarget bit;
  const char* name;
};

// Best first. "scalar" is Highway's portable target (EMU128: plain C++ on 16-byte
// "vectors", or HWY_SCALAR where EMU128 is unavailable).
constexpr Named kNames[] = {
    {HWY_AVX3, "avx512"}, {HWY_AVX2, "avx2"}, {HWY_SSE4, "sse4"},     {HWY_SVE2, "sve2"},
    {HWY_SVE, "sve"},     {HWY_NEON, "neon"}, {HWY_EMU128, "scalar"}, {HWY_SCALAR, "scalar"},
};

}  // namespace

std::vector<SimdTarget> compiled_simd_targets() {
  std::vector<SimdTarget> out;
  for (const auto& n : kNames)
    if ((HWY_TARGETS & n.bit) != 0) out.push_back(n.bit);
  return out;
}

std::vector<SimdTarget> available_simd_targets() {
  const std::int64_t supported = hwy::SupportedTargets();
  std::vector<SimdTarget> out;
  for (const SimdTarget t : compiled_simd_targets())
    if ((supported & t) != 0 || t == HWY_EMU128 || t == HWY_SCALAR) out.push_back(t);
  return out;
}

SimdTarget best_simd_target() { return available_simd_targets().front(); }

SimdTarget resolve(SimdTarget t) { return t == kSimdAuto ? best_simd_target() : t; }

std::string simd_target_name(SimdTarget t) {
  for (const auto& n : kNames)
    if (n.bit == t) return n.name;
  return hwy::TargetName(t);
}

std::string available_simd_names() {
  std::string s;
  for (const SimdTarget t : available_simd_targets())
    s += (s.empty() ? "" : ", ") + simd_target_name(t);
  return s;
}

std::vector<std::string> simd_key_choices() {
  return {"auto", "scalar", "sse4", "avx2", "avx512", "neon", "sve", "sve2"};
}

SimdTarget simd_target_from_name(const std::string& name) {
  if (name == "auto") return best_simd_target();
  for (const SimdTarget t : available_simd_targets())
    if (simd_target_name(t) == name) return t;
  bool known = false;
  for (const auto& n : kNames) known = known || name == n.name;
  throw std::invalid_argument(
      (known ? "\"" + name + "\" is not available on this CPU or in this build"
             : "unknown SIMD target \"" + name + "\"") +
      "; this CPU runs: auto, " + available_simd_names());
}

}  // namespace magchain::sph
