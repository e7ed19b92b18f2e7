// The rigid multiblob resistance of spheres (see the header).
#include "engine/reference/rigid_multiblob.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "engine/hydro/rpy_mobility.hpp"
#include "engine/reference/periodic_mobility.hpp"

namespace magchain::reference {
namespace {

// The icosahedron's 12 vertices on the unit sphere, its 20 faces split into 4 at each
// level (edge midpoints projected onto the sphere).
Vec3s icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  Vec3s v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
             {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const int k = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, k);
      return k;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(4 * faces.size());
    for (const auto& f : faces) {
      const int a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      finer.push_back({f[0], a, c});
      finer.push_back({f[1], b, a});
      finer.push_back({f[2], c, b});
      finer.push_back({a, b, c});
    }
    faces = std::move(finer);
  }
  return v;
}

double shortest_edge(const Vec3s& v) {
  double best = 1e300;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j) best = std::min(best, (v[i] - v[j]).norm());
  return best;
}

// The Rotne-Prager-Yamakawa tensor of two blobs of radius b at separation r (the rpy
// model's translational block, engine/hydro/rpy_mobility.hpp), and a blob's own.
Mat3 rpy(const Vec3& r, double b, double eta) {
  if (r.norm() == 0) return Mat3::Identity() / (6 * M_PI * eta * b);
  return hydro::rpy_tt(r, b, eta);
}

// The resistance of spheres whose blobs sit at centre + radius * shell (blob radius b).
Eigen::MatrixXd resistance(const Vec3s& centres, double radius, const Vec3s& shell, double b,
                           double eta) {
  const std::size_t ns = centres.size(), nb = shell.size(), n = ns * nb;
  const auto N = static_cast<Eigen::Index>(n);
  Vec3s x(n);
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t k = 0; k < nb; ++k) x[s * nb + k] = centres[s] + radius * shell[k];
  Eigen::MatrixXd M(3 * N, 3 * N);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      const Mat3 m = rpy(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)], b, eta);
      M.block<3, 3>(3 * i, 3 * j) = m;
      M.block<3, 3>(3 * j, 3 * i) = m.transpose();
    }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * N, 6 * static_cast<Eigen::Index>(ns));
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t k = 0; k < nb; ++k) {
      const auto row = 3 * static_cast<Eigen::Index>(s * nb + k);
      const auto col = 6 * static_cast<Eigen::Index>(s);
      K.block<3, 3>(row, col) = Mat3::Identity();
      K.block<3, 3>(row, col + 3) = -hydro::cross_matrix(radius * shell[k]);  // W x p = -[p]x W
    }
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("multiblob: the blob mobility is not positive definite");
  const Eigen::MatrixXd R = K.transpose() * llt.solve(K);
  return 0.5 * (R + R.transpose());
}

}  // namespace

MultiblobShell multiblob_shell(int level) {
  if (level < 1 || level > 4) throw std::invalid_argument("multiblob_shell: level must be 1..4");
  const Vec3s unit = icosphere(level);
  const double b = 0.5 * shortest_edge(unit);
  // Friction of the unscaled shell: 6 pi eta a_t (eta = 1); scale it to a_t = 1.
  const Eigen::MatrixXd R = resistance({Vec3::Zero()}, 1.0, unit, b, 1.0);
  const double a_t = R(0, 0) / (6 * M_PI);
  MultiblobShell out{unit, b / a_t};
  for (auto& p : out.points) p /= a_t;
  return out;
}

Eigen::MatrixXd multiblob_resistance(const Vec3s& centres, double a, double eta, int level) {
  if (!(a > 0 && eta > 0)) throw std::invalid_argument("multiblob_resistance: a, eta > 0");
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (std::size_t j = i + 1; j < centres.size(); ++j)
      if ((centres[i] - centres[j]).norm() < 2 * a)
        throw std::invalid_argument("multiblob_resistance: spheres overlap");
  const MultiblobShell shell = multiblob_shell(level);
  return resistance(centres, a, shell.points, a * shell.blob_radius, eta);
}

Eigen::MatrixXd with_periodic_images(const Eigen::MatrixXd& R, const Vec3s& centres, double a,
                                     double eta, const Vec3& box) {
  const auto ns = static_cast<Eigen::Index>(centres.size());
  if (R.rows() != 6 * ns || R.cols() != 6 * ns)
    throw std::invalid_argument("with_periodic_images: R does not match the spheres");
  Eigen::MatrixXd Mbox(3 * ns, 3 * ns), Mfree(3 * ns, 3 * ns);
  for (Eigen::Index i = 0; i < ns; ++i)
    for (Eigen::Index j = 0; j < ns; ++j) {
      const std::size_t si = static_cast<std::size_t>(i), sj = static_cast<std::size_t>(j);
      Mbox.block<3, 3>(3 * i, 3 * j) =
          i == j ? periodic_self_mobility(a, box)
                 : periodic_pair_mobility(centres[si] - centres[sj], a, box);
      Mfree.block<3, 3>(3 * i, 3 * j) =
          i == j ? Mat3::Identity() : free_pair_mobility(centres[si] - centres[sj], a);
    }
  // The mobilities are in units of 1/(6 pi eta a).
  const Eigen::MatrixXd D = 6 * M_PI * eta * a * (Mbox.inverse() - Mfree.inverse());
  Eigen::MatrixXd out = R;
  for (Eigen::Index i = 0; i < ns; ++i)
    for (Eigen::Index j = 0; j < ns; ++j)
      out.block<3, 3>(6 * i, 6 * j) += D.block<3, 3>(3 * i, 3 * j);
  return out;
}

TurningFriction turning_friction(const Eigen::MatrixXd& R, const Vec3s& centres, const Vec3& pivot,
                                 const Vec3& axis) {
  const auto ns = static_cast<Eigen::Index>(centres.size());
  if (R.rows() != 6 * ns || R.cols() != 6 * ns)
    throw std::invalid_argument("turning_friction: R does not match the spheres");
  const Vec3 w = axis.normalized();
  Eigen::VectorXd u(6 * ns);
  for (Eigen::Index s = 0; s < ns; ++s) {
    u.segment<3>(6 * s) = w.cross(centres[static_cast<std::size_t>(s)] - pivot);
    u.segment<3>(6 * s + 3) = w;
  }
  const auto torque = [&](const Eigen::VectorXd& v) {
    const Eigen::VectorXd f = R * v;  // force and torque on the fluid
    Vec3 t = Vec3::Zero();
    for (Eigen::Index s = 0; s < ns; ++s)
      t += (centres[static_cast<std::size_t>(s)] - pivot).cross(Vec3(f.segment<3>(6 * s))) +
           Vec3(f.segment<3>(6 * s + 3));
    return w.dot(t);
  };
  TurningFriction out;
  out.spin_locked = torque(u);
  // Free spins: W_s = w + delta_s with every sphere's torque zero, R_ww delta = -T(u).
  std::vector<Eigen::Index> rot;
  for (Eigen::Index s = 0; s < ns; ++s)
    for (int k = 3; k < 6; ++k) rot.push_back(6 * s + k);
  const auto m = static_cast<Eigen::Index>(rot.size());
  Eigen::MatrixXd Rww(m, m);
  Eigen::VectorXd T(m);
  const Eigen::VectorXd f = R * u;
  for (Eigen::Index i = 0; i < m; ++i) {
    T(i) = f(rot[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < m; ++j)
      Rww(i, j) = R(rot[static_cast<std::size_t>(i)], rot[static_cast<std::size_t>(j)]);
  }
  const Eigen::VectorXd delta = Rww.llt().solve(-T);
  Eigen::VectorXd v = u;
  for (Eigen::Index i = 0; i < m; ++i) v(rot[static_cast<std::size_t>(i)]) += delta(i);
  out.free_spin = torque(v);
  return out;
}

Vec3s straight_chain(int N, double d) {
  if (N < 1 || !(d > 0)) throw std::invalid_argument("straight_chain: N >= 1, d > 0");
  Vec3s c;
  for (int i = 0; i < N; ++i) c.emplace_back((i - 0.5 * (N - 1)) * d, 0, 0);
  return c;
}

}  // namespace magchain::reference
