#include "render/implied_flow.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "engine/hydro/rpy_mobility.hpp"

namespace magchain {

Vec3 stokes_implied_velocity(const BeadState& b, const Vec3& x) {
  const double a = b.radius;
  Vec3 u = Vec3::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec3 r = x - b.x[i];
    const double r2 = r.squaredNorm();
    const Vec3 V = i < b.v.size() ? b.v[i] : Vec3::Zero();
    const Vec3 W = i < b.w.size() ? b.w[i] : Vec3::Zero();
    if (r2 < a * a) return V + W.cross(r);
    const double rn = std::sqrt(r2);
    u += (0.75 * a) * (V / rn + r * (r.dot(V) / (r2 * rn)));
    u += (a * a * a / (r2 * rn)) * W.cross(r);
  }
  return u;
}

BeadLoads rpy_bead_loads(const BeadState& b) {
  const std::size_t n = b.size();
  Eigen::VectorXd uw = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(6 * n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(6 * i);
    if (i < b.v.size()) uw.segment<3>(k) = b.v[i];
    if (i < b.w.size()) uw.segment<3>(k + 3) = b.w[i];
  }
  Eigen::MatrixXd M;
  hydro::rpy_grand_mobility(b.x, b.radius, 1.0, M);
  const Eigen::VectorXd ft = M.llt().solve(uw);
  BeadLoads loads;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(6 * i);
    loads.force.emplace_back(ft.segment<3>(k));
    loads.torque.emplace_back(ft.segment<3>(k + 3));
  }
  return loads;
}

Vec3 rpy_implied_velocity(const BeadState& b, const BeadLoads& loads, const Vec3& x) {
  const double a = b.radius;
  Vec3 u = Vec3::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec3 r = x - b.x[i];
    const double r2 = r.squaredNorm();
    if (r2 < a * a) {
      const Vec3 V = i < b.v.size() ? b.v[i] : Vec3::Zero();
      const Vec3 W = i < b.w.size() ? b.w[i] : Vec3::Zero();
      return V + W.cross(r);
    }
    const double rn = std::sqrt(r2), q = a * a / r2;
    const Vec3 e = r / rn, F = loads.force[i];
    u += ((1 + q / 3) * F + (1 - q) * e * e.dot(F)) / (8 * M_PI * rn);
    u += loads.torque[i].cross(r) / (8 * M_PI * r2 * rn);
  }
  return u;
}

std::function<Vec3(const Vec3&)> implied_velocity(const BeadState& beads, ImpliedFlow law) {
  if (law == ImpliedFlow::rotne_prager && beads.size() > 0)
    return [&beads, loads = rpy_bead_loads(beads)](const Vec3& x) {
      return rpy_implied_velocity(beads, loads, x);
    };
  return [&beads](const Vec3& x) { return stokes_implied_velocity(beads, x); };
}

std::vector<float> stokes_speed_grid(const BeadState& beads, double x0, double z0, double y0,
                                     double h, int nx, int nz, std::vector<unsigned char>* inside) {
  return speed_grid(
      beads, [&](const Vec3& p) { return stokes_implied_velocity(beads, p); }, x0, z0, y0, h, nx,
      nz, inside);
}

std::vector<float> speed_grid(const BeadState& beads, const std::function<Vec3(const Vec3&)>& u,
                              double x0, double z0, double y0, double h, int nx, int nz,
                              std::vector<unsigned char>* inside) {
  std::vector<float> speed(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
  if (inside) inside->assign(speed.size(), 0);
  const double a2 = beads.radius * beads.radius;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const Vec3 p(x0 + (i + 0.5) * h, y0, z0 + (k + 0.5) * h);
      const std::size_t idx = static_cast<std::size_t>(k) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
      speed[idx] = static_cast<float>(u(p).norm());
      if (inside)
        for (const auto& c : beads.x)
          if ((p - c).squaredNorm() < a2) (*inside)[idx] = 1;
    }
  return speed;
}

}  // namespace magchain
