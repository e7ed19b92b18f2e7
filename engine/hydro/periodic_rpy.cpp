// Ewald sums of the Rotne-Prager-Yamakawa blocks in a periodic box (see the header).
//
// tt, real space: (-I lap + grad grad) f with f = B - B_g - erf(xi r)/(16 pi xi^2 r),
// B_g the biharmonic potential smeared by the Gaussian exp(-xi^2 r^2) (normalised), and
//   h = lap f = -erfc(xi r)/(4 pi r) + xi exp(-xi^2 r^2)/(4 pi^1.5)
// for the a^2/3 lap term. For a radial g, (-I lap + grad grad) g
//   = -(g'' + g'/r) I + (g'' - g'/r) e e.
// rt, rr, real space: A_real = -erfc(xi r)/(4 pi r), with
//   A_real' = erfc(xi r)/(4 pi r^2) + xi exp(-xi^2 r^2)/(2 pi^1.5 r),
//   lap A_real = -xi^3 exp(-xi^2 r^2)/pi^1.5 (r > 0),  A_real'' = lap A_real - 2 A_real'/r,
//   grad grad A = A'' e e + (A'/r)(I - e e).
// The smooth parts' own value at r = 0 (taken off the self blocks):
//   tt: xi/(2 pi^1.5) - 5 a^2 xi^3/(9 pi^1.5),   rr: xi^3/(6 pi^1.5) (A_wave = c0 + c2 r^2,
//   c2 = xi^3/(6 pi^1.5); -(1/4)(-6 c2 + 2 c2) I).
#include "engine/hydro/periodic_rpy.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/hydro/rpy_mobility.hpp"

namespace magchain::hydro {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kReach = 7;       // real space: erfc(7) ~ 4e-23
constexpr double kWaveReach = 60;  // wave space: exp(-60) ~ 9e-27

// -(g'' + g'/r) I + (g'' - g'/r) e e for a radial g with g' = d1, g'' = d2.
Mat3 radial_tensor(double d1, double d2, const Vec3& r) {
  const double n = r.norm();
  const Vec3 e = r / n;
  return -(d2 + d1 / n) * Mat3::Identity() + (d2 - d1 / n) * (e * e.transpose());
}

void add(PeriodicRpy::Blocks& s, const PeriodicRpy::Blocks& b, double c = 1) {
  s.tt += c * b.tt;
  s.rt += c * b.rt;
  s.rr += c * b.rr;
}

}  // namespace

PeriodicRpy::PeriodicRpy(double a, double eta, const Vec3& box, double xi)
    : a_(a), eta_(eta), xi_(xi > 0 ? xi : 1.5 * std::sqrt(kPi) / std::cbrt(box.prod())), L_(box) {
  if (!(a > 0 && eta > 0 && xi >= 0 && box.allFinite() && box.minCoeff() >= 4 * a))
    throw std::invalid_argument(
        "periodic RPY mobility: needs radius > 0, viscosity > 0 and box sides of at least 4 "
        "radii");
  // Wave vectors of the half space k > 0 (the first non-zero component positive): each
  // stands for k and -k.
  const double V = L_.prod(), kmax = 2 * xi_ * std::sqrt(kWaveReach);
  int m[3];
  for (int d = 0; d < 3; ++d) m[d] = static_cast<int>(std::ceil(kmax * L_[d] / (2 * kPi)));
  for (int i = 0; i <= m[0]; ++i)
    for (int j = i == 0 ? 0 : -m[1]; j <= m[1]; ++j)
      for (int k = i == 0 && j == 0 ? 1 : -m[2]; k <= m[2]; ++k) {
        const Vec3 kv(2 * kPi * i / L_[0], 2 * kPi * j / L_[1], 2 * kPi * k / L_[2]);
        const double k2 = kv.squaredNorm(), x = k2 / (4 * xi_ * xi_);
        if (x > kWaveReach) continue;
        const double g = std::exp(-x);
        waves_.push_back({kv, 2 / V * (1 + x) * g / k2 * (1 - a * a * k2 / 3), 2 / V * g,
                          Mat3::Identity() - kv * kv.transpose() / k2,
                          (-0.5 / k2) * cross_matrix(kv)});
      }
  // Lattice vectors within reach of any nearest image (|r| <= half the diagonal).
  const double reach = kReach / xi_ + 0.5 * L_.norm();
  int n[3];
  for (int d = 0; d < 3; ++d) n[d] = static_cast<int>(std::ceil(reach / L_[d]));
  for (int i = -n[0]; i <= n[0]; ++i)
    for (int j = -n[1]; j <= n[1]; ++j)
      for (int k = -n[2]; k <= n[2]; ++k) {
        const Vec3 t(i * L_[0], j * L_[1], k * L_[2]);
        if (t.norm() <= reach) images_.push_back(t);
      }
  // Self: the free self blocks, the images in real space, the wave sum at r = 0, less
  // the smooth parts' own value.
  const double sp = kPi * std::sqrt(kPi);
  self_ = wave_space(Vec3::Zero());
  for (const Vec3& t : images_)
    if (t.squaredNorm() > 0) add(self_, real_space(t));
  self_.tt += (1 / (6 * kPi * eta_ * a_) -
               (xi_ / (2 * sp) - 5 * a_ * a_ * xi_ * xi_ * xi_ / (9 * sp)) / eta_) *
              Mat3::Identity();
  self_.rr +=
      (1 / (8 * kPi * eta_ * a_ * a_ * a_) - xi_ * xi_ * xi_ / (6 * sp * eta_)) * Mat3::Identity();
  self_.rt.setZero();  // (odd: the images cancel)
}

PeriodicRpy::Blocks PeriodicRpy::real_space(const Vec3& d) const {
  const double n = d.norm(), xi = xi_, rho = xi * n;
  const double erfc_ = std::erfc(rho), erf_ = std::erf(rho), g = std::exp(-rho * rho);
  const double sp = std::sqrt(kPi);
  // tt: B - B_g = -(1/8pi) [r erfc - exp/(xi sqrt pi) - erf/(2 xi^2 r)] and its derivative.
  const double phi1 = erfc_ + erf_ / (2 * xi * xi * n * n) - g / (xi * n * sp);
  const double q1 = (2 * xi / sp * g / n - erf_ / (n * n)) / (4 * kPi);  // (erf(xi r)/(4 pi r))'
  const double nn = xi * g / (4 * kPi * sp);
  const double h = -erfc_ / (4 * kPi * n) + nn;
  const double h1 = (erfc_ / (n * n) + 2 * xi * g / (sp * n)) / (4 * kPi) - 2 * xi * xi * n * nn;
  const double h2 =
      (-2 * erfc_ / (n * n * n) - 4 * xi * g / (sp * n * n) - 4 * xi * xi * xi * g / sp) /
          (4 * kPi) +
      (-2 * xi * xi + 4 * xi * xi * xi * xi * n * n) * nn;
  const double f1 = -phi1 / (8 * kPi) - q1 / (4 * xi * xi);
  const double f2 = h - 2 * f1 / n;
  Blocks b;
  b.tt = (radial_tensor(f1, f2, d) + a_ * a_ / 3 * radial_tensor(h1, h2, d)) / eta_;
  // rt, rr from A_real.
  const Vec3 e = d / n;
  const Mat3 ee = e * e.transpose();
  const double A1 = erfc_ / (4 * kPi * n * n) + xi * g / (2 * kPi * sp * n);
  const double lapA = -xi * xi * xi * g / (kPi * sp);
  const double A2 = lapA - 2 * A1 / n;
  b.rt = -A1 / (2 * eta_) * cross_matrix(e);
  b.rr = -(-lapA * Mat3::Identity() + A2 * ee + A1 / n * (Mat3::Identity() - ee)) / (4 * eta_);
  return b;
}

PeriodicRpy::Blocks PeriodicRpy::wave_space(const Vec3& r) const {
  Blocks s{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
  for (const Wave& w : waves_) {
    const double phase = w.k.dot(r);
    const double c = std::cos(phase), sn = std::sin(phase);
    s.tt += (w.tt * c) * w.transverse;
    s.rt += (w.rot * sn) * w.curl;
    s.rr += (0.25 * w.rot * c) * w.transverse;
  }
  s.tt /= eta_;
  s.rt /= eta_;
  s.rr /= eta_;
  return s;
}

Vec3 PeriodicRpy::nearest_image(const Vec3& r) const {
  Vec3 d = r;
  for (int k = 0; k < 3; ++k) d[k] -= L_[k] * std::round(d[k] / L_[k]);
  return d;
}

PeriodicRpy::Blocks PeriodicRpy::pair(const Vec3& r) const {
  const Vec3 d = nearest_image(r);
  Blocks s = wave_space(d);
  for (const Vec3& t : images_) {
    const Vec3 x = d + t;
    if (xi_ * x.norm() <= kReach) add(s, real_space(x));
  }
  if (d.norm() < 2 * a_) {  // overlapping: the overlap forms for the far ones
    add(s, rpy_far_blocks(d, a_, eta_), -1);
    add(s, {rpy_tt(d, a_, eta_), rpy_rt(d, a_, eta_), rpy_rr(d, a_, eta_)});
  }
  return s;
}

void PeriodicRpy::grand_mobility(const Vec3s& x, Eigen::MatrixXd& M) const {
  assemble_grand_mobility(
      x.size(), [&](std::size_t i, std::size_t j) { return pair(x[i] - x[j]); }, self_, M);
}

}  // namespace magchain::hydro
