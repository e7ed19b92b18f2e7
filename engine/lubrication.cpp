#include "engine/lubrication.hpp"

#include <algorithm>
#include <cmath>

#include "engine/bead_pairs.hpp"

namespace magchain {

// The log term's coefficient is a_a b (1 + 7b + b^2) / (5 (1 + b)^3), Jeffrey & Onishi's
// (1984) g2 of X11A times a_a. Eq. 31 as printed lacks the factor b: that form is not
// symmetric under exchanging the spheres (the pair's ln(1/s) singularity would differ
// seen from a and from b) and disagrees with Jeffrey & Onishi unless a_a = a_b. For
// equal radii both give 9/40 a, so the paper's equal-bead runs are unchanged.
double lubrication_f(double s, double eta, double a_a, double a_b) {
  const double b = a_b / a_a;
  const double red = a_a * a_b / (a_a + a_b);
  const double log_coeff = a_a * b * (1 + 7 * b + b * b) / (5 * std::pow(1 + b, 3));
  return -6 * M_PI * eta * (red * red / s + log_coeff * std::log(a_a / s));
}

double lubrication_g(double s, double eta, double a_a, double a_b) {
  const double b = a_b / a_a;
  const double coeff = 4 * b * (2 + b + 2 * b * b) / (15 * std::pow(1 + b, 3));
  return -6 * M_PI * eta * a_a * coeff * std::log(a_a / s);
}

LubricationLaw::Resistance LubricationLaw::resistance(double s, double a_a, double a_b) const {
  Resistance r;
  const double h = std::max(s, min_gap), tangential_cut = tangential_reach();
  if (s < cutoff) {
    r.normal = -lubrication_f(h, eta, a_a, a_b);
    if (shifted) r.normal += lubrication_f(cutoff, eta, a_a, a_b);
    r.normal = std::max(r.normal, 0.0);
  }
  if (s < tangential_cut) {
    r.tangential = -lubrication_g(h, eta, a_a, a_b);
    if (shifted) r.tangential += lubrication_g(tangential_cut, eta, a_a, a_b);
    r.tangential = std::max(r.tangential, 0.0);
  }
  return r;
}

Vec3 lubrication_pair_force(const LubricationLaw::Resistance& r, const Vec3& e, const Vec3& v_ab) {
  const Vec3 vn = v_ab.dot(e) * e;
  return -r.normal * vn - r.tangential * (v_ab - vn);
}

void add_lubrication_forces(const Vec3s& x, const Vec3s& v, double a, const LubricationLaw& law,
                            Vec3s& f, PairClamps* clamps) {
  add_pair_forces(x.size(), FreeSeparation{x}, f, LubricationEvaluator{law, a, v, clamps});
}

}  // namespace magchain
