#include "render/axis_ticks.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace magchain {

std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks, bool integers) {
  const double raw = (hi - lo) / max_ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  if (integers) step = std::max(1.0, std::round(step));
  std::vector<Tick> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    const double shown = std::abs(v) < 1e-12 * step ? 0.0 : v;
    t.push_back({shown, fmt::format("{:g}", shown)});
  }
  return t;
}

}  // namespace magchain
