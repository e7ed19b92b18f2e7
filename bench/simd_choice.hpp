// The benches' --simd option: "auto", "all" (every target this CPU runs) or a
// comma-separated list of fluid.simd names.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "engine/sph/simd_target.hpp"

namespace magchain::bench {

inline std::vector<std::string> simd_choice(const std::string& arg) {
  std::vector<std::string> simds;
  if (arg == "all") {
    for (const auto t : sph::available_simd_targets()) simds.push_back(sph::simd_target_name(t));
    return simds;
  }
  for (std::size_t a = 0; a <= arg.size();) {
    const std::size_t b = std::min(arg.find(',', a), arg.size());
    simds.push_back(arg.substr(a, b - a));
    a = b + 1;
  }
  return simds;
}

}  // namespace magchain::bench
