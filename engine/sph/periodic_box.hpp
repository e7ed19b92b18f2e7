// The periodic box [0, L) in each direction: minimum-image differences and wrapping.
#pragma once
#include <cmath>

#include "engine/vec.hpp"

namespace magchain::sph {

struct PeriodicBox {
  Vec3 L;
  Vec3 inv;

  explicit PeriodicBox(const Vec3& lengths) : L(lengths), inv(lengths.cwiseInverse()) {}

  // Minimum image of a difference along one axis (antisymmetric: f(-d) = -f(d)). Within
  // half a length, the usual case, nearbyint(d / len) is 0 and the image is d itself: the
  // rounding (a call into libm where SSE4.1 is not assumed) is skipped.
  static double image(double d, double len, double inv_len) {
    const double t = d * inv_len;
    return std::abs(t) <= 0.5 ? d : d - len * std::nearbyint(t);
  }
  double wrap(double x, int k) const { return x - L[k] * std::floor(x * inv[k]); }
};

}  // namespace magchain::sph
