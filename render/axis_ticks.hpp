// Tick marks of a linear axis, shared by the charts (chart.cpp) and the Fig. 2 view's colour
// bar (renderer.cpp): steps of 1, 2 or 5 times a power of ten.
#pragma once
#include <string>
#include <vector>

namespace magchain {

struct Tick {
  double value;
  std::string label;  // empty: a minor tick
};

// At most about max_ticks ticks over [lo, hi] (integers: steps of at least 1).
std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks, bool integers = false);

}  // namespace magchain
