// Ewald sum of the Rotne-Prager tensor in a periodic box (see the header).
//
// The split is Hasimoto's: the wave-space part carries S(k) = (1 + k^2/(4 xi^2))
// exp(-k^2/(4 xi^2)), so that 1 - S = O(k^4) and the real-space part decays like a
// Gaussian. In real space that part is (-I lap + grad grad) f with
//   f = B - B_g - erf(xi r)/(16 pi xi^2 r),   B = -r/(8 pi),
// B_g the biharmonic potential smeared by the Gaussian exp(-xi^2 r^2) (normalised), and
//   h = lap f = -erfc(xi r)/(4 pi r) + xi exp(-xi^2 r^2)/(4 pi^1.5)
// for the a^2/3 lap term. For a radial g, (-I lap + grad grad) g
//   = -(g'' + g'/r) I + (g'' - g'/r) rhat rhat.
#include "engine/reference/periodic_mobility.hpp"

#include <cmath>
#include <stdexcept>

namespace magchain::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Radial {
  double d1, d2;  // g', g''
};

Mat3 radial_tensor(const Radial& g, const Vec3& r) {
  const double n = r.norm();
  const Vec3 e = r / n;
  return -(g.d2 + g.d1 / n) * Mat3::Identity() + (g.d2 - g.d1 / n) * (e * e.transpose());
}

// The real-space Rotne-Prager kernel (eta = 1): (1 + a^2/3 lap) of the screened Stokeslet.
Mat3 real_space(const Vec3& r, double a, double xi) {
  const double n = r.norm(), rho = xi * n;
  const double erfc_ = std::erfc(rho), erf_ = std::erf(rho), g = std::exp(-rho * rho);
  const double sp = std::sqrt(kPi);
  // B - B_g: -(1/8pi) [r erfc - exp/(xi sqrt pi) - erf/(2 xi^2 r)]; its derivative.
  const double phi1 = erfc_ + erf_ / (2 * xi * xi * n * n) - g / (xi * n * sp);
  // q = erf(xi r)/(4 pi r) and its derivative.
  const double q1 = (2 * xi / sp * g / n - erf_ / (n * n)) / (4 * kPi);
  const double nn = xi * g / (4 * kPi * sp);  // the Gaussian term of h
  const double h = -erfc_ / (4 * kPi * n) + nn;
  const double h1 = (erfc_ / (n * n) + 2 * xi * g / (sp * n)) / (4 * kPi) - 2 * xi * xi * n * nn;
  const double h2 =
      (-2 * erfc_ / (n * n * n) - 4 * xi * g / (sp * n * n) - 4 * xi * xi * xi * g / sp) /
          (4 * kPi) +
      (-2 * xi * xi + 4 * xi * xi * xi * xi * n * n) * nn;
  const double f1 = -phi1 / (8 * kPi) - q1 / (4 * xi * xi);
  const double f2 = h - 2 * f1 / n;
  return radial_tensor({f1, f2}, r) + a * a / 3 * radial_tensor({h1, h2}, r);
}

// Sum over the lattice of images n (all, or all but n = 0) of real_space(r + n L).
Mat3 real_sum(const Vec3& r, double a, const Vec3& L, double xi, bool skip_origin) {
  Mat3 s = Mat3::Zero();
  int m[3];
  for (int k = 0; k < 3; ++k) m[k] = static_cast<int>(std::ceil(6.5 / (xi * L[k]))) + 1;
  for (int i = -m[0]; i <= m[0]; ++i)
    for (int j = -m[1]; j <= m[1]; ++j)
      for (int k = -m[2]; k <= m[2]; ++k) {
        if (skip_origin && i == 0 && j == 0 && k == 0) continue;
        const Vec3 d = r + Vec3(i * L[0], j * L[1], k * L[2]);
        if (xi * d.norm() > 7) continue;  // erfc(7) ~ 4e-23
        s += real_space(d, a, xi);
      }
  return s;
}

// (1/V) sum_{k != 0} (I - k k/k^2)(1 - a^2 k^2/3) S(k)/k^2 cos(k.r).
Mat3 wave_sum(const Vec3& r, double a, const Vec3& L, double xi) {
  const double V = L[0] * L[1] * L[2], kmax = 2 * xi * 7.5;  // k^2/(4 xi^2) up to 56
  int m[3];
  for (int k = 0; k < 3; ++k) m[k] = static_cast<int>(std::ceil(kmax * L[k] / (2 * kPi)));
  Mat3 s = Mat3::Zero();
  for (int i = -m[0]; i <= m[0]; ++i)
    for (int j = -m[1]; j <= m[1]; ++j)
      for (int k = -m[2]; k <= m[2]; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const Vec3 kv(2 * kPi * i / L[0], 2 * kPi * j / L[1], 2 * kPi * k / L[2]);
        const double k2 = kv.squaredNorm(), x = k2 / (4 * xi * xi);
        if (x > 60) continue;
        const double w = (1 + x) * std::exp(-x) / k2 * (1 - a * a * k2 / 3) * std::cos(kv.dot(r));
        s += w * (Mat3::Identity() - kv * kv.transpose() / k2);
      }
  return s / V;
}

double default_xi(const Vec3& L) { return std::sqrt(kPi) / std::cbrt(L[0] * L[1] * L[2]); }

void check(double a, const Vec3& L, double xi) {
  if (!(a > 0 && xi > 0 && L.minCoeff() >= 4 * a))
    throw std::invalid_argument(
        "periodic mobility: need radius > 0, xi > 0 and box sides >= 4 radii");
}

}  // namespace

Mat3 periodic_pair_mobility(const Vec3& r, double a, const Vec3& L, double xi) {
  check(a, L, xi);
  return 6 * kPi * a * (real_sum(r, a, L, xi, false) + wave_sum(r, a, L, xi));
}

Mat3 periodic_self_mobility(double a, const Vec3& L, double xi) {
  check(a, L, xi);
  // The smooth part of the sphere's own kernel at r = 0: (2/3)(1/2 pi^2) int S (1 - a^2 k^2/3) dk.
  const double sp = std::sqrt(kPi);
  const double own = xi / (2 * kPi * sp) - 5 * a * a * xi * xi * xi / (9 * kPi * sp);
  const Vec3 o = Vec3::Zero();
  return Mat3::Identity() +
         6 * kPi * a *
             (real_sum(o, a, L, xi, true) - own * Mat3::Identity() + wave_sum(o, a, L, xi));
}

Mat3 periodic_pair_mobility(const Vec3& r, double a, const Vec3& L) {
  return periodic_pair_mobility(r, a, L, default_xi(L));
}

Mat3 periodic_self_mobility(double a, const Vec3& L) {
  return periodic_self_mobility(a, L, default_xi(L));
}

Mat3 free_pair_mobility(const Vec3& r, double a) {
  const double n = r.norm();
  const Vec3 e = r / n;
  const double c = 0.75 * a / n, d = a * a / (n * n);
  return c * ((1 + 2 * d / 3) * Mat3::Identity() + (1 - 2 * d) * (e * e.transpose()));
}

}  // namespace magchain::reference
