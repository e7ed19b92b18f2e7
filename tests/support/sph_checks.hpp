// Checks of the SPH model shared by its tests (test_sph*.cpp): the Kolmogorov and
// Taylor-Green amplitudes against their analytic solutions, a random blob for the momentum
// sums of one force pass, and one scenario run on 1 and 2 threads.
#pragma once
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "engine/models/sph_model.hpp"
#include "engine/sph/particles.hpp"
#include "engine/vec.hpp"
#include "tests/support/sph_scenes.hpp"

namespace magchain::test {

inline std::unique_ptr<Simulation> run_to_end(const Params& p) {
  auto sim = make_simulation(p);
  while (sim->state().step < sim->setup().steps) sim->step();
  return sim;
}

inline const sph::Particles& fluid_of(const Simulation& s) {
  return dynamic_cast<const SphModel&>(s).particles();
}

// Amplitude of u_x against sin(k y) (Kolmogorov) over all particles.
inline double kolmogorov_amplitude(const sph::Particles& q, double k) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double s = std::sin(k * q.y[i]);
    num += q.vx[i] * s;
    den += s * s;
  }
  return num / den;
}

// Amplitude of the Taylor-Green mode u = A sin kx cos ky, v = -A cos kx sin ky.
inline double taylor_green_amplitude(const sph::Particles& q, double k) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double bu = std::sin(k * q.x[i]) * std::cos(k * q.y[i]);
    const double bv = -std::cos(k * q.x[i]) * std::sin(k * q.y[i]);
    num += q.vx[i] * bu + q.vy[i] * bv;
    den += bu * bu + bv * bv;
  }
  return num / den;
}

// Relative error of the Kolmogorov amplitude (U = 0.05, one wavelength L) after 3 decay
// times from the steady profile, with the viscous operator `op`.
inline double kolmogorov_error(double dx, double h_over_dx, double L,
                               const std::string& op = "paper") {
  const double U = 0.05, k = 2 * M_PI / L, nu = 0.2;
  Params p = scenes::kolmogorov(dx, L, U, 3 / (nu * k * k), h_over_dx, true);
  p.fluid.viscous_operator = op;
  return kolmogorov_amplitude(fluid_of(*run_to_end(p)), k) / U - 1;
}

// Relative error of the Taylor-Green amplitude after one decay time.
inline double taylor_green_error(double dx, double h_over_dx, double L,
                                 const std::string& op = "paper") {
  const double U = 0.05, k = 2 * M_PI / L, nu = 0.2;
  Params p = scenes::taylor_green_2d(dx, L, U, 1 / (2 * nu * k * k), h_over_dx);
  p.fluid.viscous_operator = op;
  const auto sim = run_to_end(p);
  const double t = sim->state().t;
  return taylor_green_amplitude(fluid_of(*sim), k) / (U * std::exp(-2 * nu * k * k * t)) - 1;
}

// 400 particles at random in a ball of radius 1.5 about (6, 6, 6), far from the faces of a
// 12^3 box, with velocities of standard deviation 0.1; every other field zero.
inline sph::Particles random_blob(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::normal_distribution<double> g(0, 0.1);
  sph::Particles q;
  q.resize(0);
  while (q.x.size() < 400) {
    const Vec3 r(u(rng), u(rng), u(rng));
    if (r.norm() > 1.5) continue;
    q.x.push_back(6 + r.x());
    q.y.push_back(6 + r.y());
    q.z.push_back(6 + r.z());
    q.vx.push_back(g(rng));
    q.vy.push_back(g(rng));
    q.vz.push_back(g(rng));
  }
  for (auto* v : {&q.ax, &q.ay, &q.az, &q.d, &q.p}) v->assign(q.x.size(), 0.0);
  return q;
}

// Sums over a blob of the accelerations a, of the torques r x a about (6, 6, 6), and of
// their magnitudes (the scale round-off is measured against).
struct MomentumSums {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  double force_scale = 0, torque_scale = 0;
};
inline MomentumSums momentum_sums(const sph::Particles& q) {
  MomentumSums s;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec3 a(q.ax[i], q.ay[i], q.az[i]), r(q.x[i] - 6, q.y[i] - 6, q.z[i] - 6);
    s.force += a;
    s.torque += r.cross(a);
    s.force_scale += a.norm();
    s.torque_scale += r.cross(a).norm();
  }
  return s;
}

// The same scenario on 1 and on 2 threads (fluid.threads), each run `steps` steps, for the
// tests that the bits do not depend on the thread count.
struct ThreadPair {
  std::unique_ptr<Simulation> one, two;
};
inline ThreadPair run_on_1_and_2_threads(Params p, int steps) {
  ThreadPair r;
  p.fluid.threads = 1;
  r.one = make_simulation(p);
  p.fluid.threads = 2;
  r.two = make_simulation(p);
  for (int k = 0; k < steps; ++k) {
    r.one->step();
    r.two->step();
  }
  return r;
}

}  // namespace magchain::test
