#include "engine/hydro/near_field.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/hydro/rpy_mobility.hpp"

namespace magchain::hydro {

double squeeze_lambda(double s) {
  const double alpha = std::acosh(1 + s / 2);
  const double sh = std::sinh(alpha), sh2 = std::sinh(2 * alpha);
  double sum = 0;
  for (int n = 1; n < 1000000; ++n) {
    const double k = 2.0 * n + 1;
    if (k * alpha > 600) break;  // the bracket is 0 to double precision (~ e^(-k alpha))
    const double c = std::cosh(0.5 * k * alpha);
    const double bracket = (4 * c * c + k * k * sh * sh) / (2 * std::sinh(k * alpha) - k * sh2) - 1;
    const double term = n * (n + 1.0) / ((2.0 * n - 1) * (2.0 * n + 3)) * bracket;
    sum += term;
    if (std::abs(term) < 1e-15 * std::abs(sum)) break;
  }
  return 4.0 / 3.0 * sh * sum;
}

double squeeze_lambda_rpy(double s) {
  const double R = 2 + s;
  return 1 / (1 - 1.5 / R + 1 / (R * R * R));
}

namespace {

// s (lambda - lambda_rpy) on a uniform grid of ln s.
struct ExcessTable {
  static constexpr int kPoints = 2001;
  double u0, du;
  std::vector<double> q;
  ExcessTable() {
    u0 = std::log(kSqueezeTableMinGap);
    du = (std::log(kSqueezeTableMaxGap) - u0) / (kPoints - 1);
    q.resize(kPoints);
    for (int i = 0; i < kPoints; ++i) {
      const double s = std::exp(u0 + i * du);
      q[static_cast<std::size_t>(i)] = s * (squeeze_lambda(s) - squeeze_lambda_rpy(s));
    }
  }
  double operator()(double s) const {
    const double u = std::clamp(std::log(s), u0, u0 + (kPoints - 1) * du);
    const double t = (u - u0) / du;
    const int i = std::min(static_cast<int>(t), kPoints - 2);
    const double w = t - i;
    const auto k = static_cast<std::size_t>(i);
    return ((1 - w) * q[k] + w * q[k + 1]) / std::exp(u);
  }
};

}  // namespace

double squeeze_excess(double s) {
  static const ExcessTable table;  // built once, thread-safe
  return table(s);
}

LubricationLaw::Resistance NearFieldLaw::resistance(double s) const {
  LubricationLaw::Resistance r = lub.resistance(s, a, a);
  if (exact) {
    r.normal = 0;
    if (s < lub.cutoff)
      r.normal = 3 * M_PI * lub.eta * a * squeeze_excess(std::max(s, lub.min_gap) / a);
  }
  return r;
}

Mat3 NearFieldPair::spin_block() const { return lever * cross_matrix(e); }

}  // namespace magchain::hydro
