// Quintic spline kernel (Morris, Fox & Zhu 1997, paper ref. 24) with support 3h:
//   W(q) = sigma [ (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5 ],  q = r/h,
// each bracket present only while positive; sigma = 1/(120 pi h^3) in 3D. The paper
// (Sec. III A) and the authors' code use h = dx, so the cut-off is 3 dx.
#pragma once
#include <algorithm>
#include <cmath>

namespace magchain::sph {

struct QuinticKernel {
  double h, rcut, sigma, inv_h;

  explicit QuinticKernel(double h_)
      : h(h_), rcut(3 * h_), sigma(1.0 / (120.0 * M_PI * h_ * h_ * h_)), inv_h(1.0 / h_) {}

  // W(r) for r >= 0.
  double w(double r) const {
    const double q = r * inv_h;
    if (q >= 3) return 0;
    const double a = 3 - q, b = 2 - q, c = 1 - q;
    double s = a * a * a * a * a;
    if (q < 2) s -= 6 * b * b * b * b * b;
    if (q < 1) s += 15 * c * c * c * c * c;
    return sigma * s;
  }

  // dW/dr for r >= 0 (<= 0 inside the support).
  double dw(double r) const {
    const double q = r * inv_h;
    if (q >= 3) return 0;
    const double a = 3 - q, b = 2 - q, c = 1 - q;
    double s = -5 * a * a * a * a;
    if (q < 2) s += 30 * b * b * b * b;
    if (q < 1) s -= 75 * c * c * c * c;
    return sigma * inv_h * s;
  }

  double w0() const { return 66.0 * sigma; }  // W(0): 3^5 - 6 2^5 + 15
};

// 1/sqrt(r2) of the pair passes. r2 below 1e-300 is taken as 1e-300 (coincident
// particles then contribute zero: W'(0) = 0); r2 = NaN gives NaN.
inline double inv_sqrt(double r2) { return 1.0 / std::sqrt(std::max(r2, 1e-300)); }

}  // namespace magchain::sph
