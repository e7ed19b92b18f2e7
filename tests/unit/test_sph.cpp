// The SPH fluid (paper Sec. III A, Eq. 28): kernel, neighbour search against brute force,
// rest state, viscous flows against their analytic solutions, conservation, thread
// independence and a brute-force serial force oracle, and the refusal of bad set-ups.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>

#include "engine/chain_run.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/param_schema.hpp"
#include "engine/reference/sph_brute_force.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "tests/support/sph_checks.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
using namespace magchain::sph;

namespace {

SphModel& as_sph(Simulation& s) { return dynamic_cast<SphModel&>(s); }

using test::kolmogorov_error;
using test::run_to_end;
using test::taylor_green_error;

}  // namespace

TEST(SphKernel, IntegratesToOneWithCompactSupport) {
  for (double h : {0.25, 1.0 / 3.0, 1.0}) {
    const QuinticKernel k(h);
    // Radial integral of 4 pi r^2 W(r) by Simpson's rule on the support.
    const int n = 20000;
    const double R = 3 * h, step = R / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double r = i * step;
      const double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += wgt * 4 * M_PI * r * r * k.w(r);
    }
    EXPECT_NEAR(sum * step / 3, 1.0, 1e-10) << h;
    EXPECT_EQ(k.w(3 * h), 0.0);
    EXPECT_EQ(k.dw(3 * h), 0.0);
    EXPECT_EQ(k.w(3.5 * h), 0.0);
    EXPECT_GT(k.w(2.99 * h), 0.0);
    EXPECT_NEAR(k.w(0), 66.0 / (120 * M_PI * h * h * h), 1e-12 / (h * h * h));
    // dW/dr is the derivative of W (and smooth across q = 1, 2).
    for (double q : {0.3, 0.999, 1.0, 1.5, 2.0, 2.7}) {
      const double r = q * h, e = 1e-7 * h;
      EXPECT_NEAR(k.dw(r), (k.w(r + e) - k.w(r - e)) / (2 * e), 1e-5 * std::abs(k.w(0) / h));
    }
  }
}

TEST(SphKernel, LatticeSumsNormaliseAndGradientsVanish) {
  const double dx = 1.0 / 3.0;
  const QuinticKernel k(dx);
  double wsum = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        const Vec3 r = dx * Vec3(i, j, l) + Vec3(0.1, -0.05, 0.02) * dx;  // off-lattice centre
        const double rn = r.norm();
        wsum += k.w(rn);
      }
  EXPECT_NEAR(wsum * dx * dx * dx, 1.0, 2e-3);  // the lattice quadrature of the integral
  // On the lattice itself the gradient sum vanishes by symmetry (to round-off).
  Vec3 g0 = Vec3::Zero();
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        const Vec3 r = dx * Vec3(i, j, l);
        if (r.norm() > 0) g0 += k.dw(r.norm()) * r / r.norm();
      }
  EXPECT_LT(g0.norm(), 1e-10 * std::abs(k.dw(dx)));
}

TEST(SphNeighbourList, MatchesBruteForceOnRandomAndEdgeParticles) {
  const PeriodicBox box(Vec3(3.0, 3.3, 4.2));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(0, 3.0), uy(0, 3.3), uz(0, 4.2), edge(0, 0.05);
  std::vector<double> x, y, z;
  for (int i = 0; i < 1500; ++i) {
    x.push_back(ux(rng));
    y.push_back(uy(rng));
    z.push_back(uz(rng));
  }
  for (int i = 0; i < 300; ++i) {  // hugging the faces and corners
    x.push_back(i % 2 ? edge(rng) : 3.0 - edge(rng) * 1e-3);
    y.push_back(i % 3 ? 3.3 - edge(rng) : edge(rng));
    z.push_back(i % 5 ? edge(rng) * 1e-6 : 4.2 - edge(rng));
  }
  for (double skin : {0.0, 0.1}) {
    NeighbourList nl(box, 1.0, skin, 1);
    nl.build(x, y, z);
    // The build shares its work among threads in pieces that depend on their number; the
    // rows are the same, entry for entry.
    for (int threads : {2, 3}) {
      NeighbourList other(box, 1.0, skin, threads);
      other.build(x, y, z);
      for (std::size_t i = 0; i < x.size(); ++i)
        ASSERT_TRUE(std::equal(nl.neighbours().begin() + nl.begin(i),
                               nl.neighbours().begin() + nl.padded_end(i),
                               other.neighbours().begin() + other.begin(i),
                               other.neighbours().begin() + other.padded_end(i)))
            << "row " << i << " on " << threads << " threads";
    }
    // Every pair within the list radius, and none beyond it by more than the single-
    // precision filter's rounding (NeighbourList::build: 2e-6 here; allowed 1e-5).
    const double r2 = nl.radius() * nl.radius();
    const double r2_beyond = (nl.radius() + 1e-5) * (nl.radius() + 1e-5);
    std::int64_t extra = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::set<int> brute, near_brute, listed;
      for (std::size_t j = 0; j < x.size(); ++j) {
        if (j == i) continue;
        const double dx = PeriodicBox::image(x[i] - x[j], 3.0, 1 / 3.0);
        const double dy = PeriodicBox::image(y[i] - y[j], 3.3, 1 / 3.3);
        const double dz = PeriodicBox::image(z[i] - z[j], 4.2, 1 / 4.2);
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < r2) brute.insert(static_cast<int>(j));
        if (d2 < r2_beyond) near_brute.insert(static_cast<int>(j));
      }
      for (auto k = nl.begin(i); k < nl.end(i); ++k)
        listed.insert(NeighbourList::index_of(nl.neighbours()[k]));
      ASSERT_EQ(listed.size(), static_cast<std::size_t>(nl.count(i))) << "duplicates for " << i;
      for (auto k = nl.end(i); k < nl.padded_end(i); ++k)  // padded with the row's own entry
        ASSERT_EQ(nl.neighbours()[k], NeighbourList::entry_of(static_cast<std::int32_t>(i)));
      ASSERT_TRUE(std::includes(listed.begin(), listed.end(), brute.begin(), brute.end()))
          << "particle " << i << " skin " << skin << ": a pair within the radius is missing";
      ASSERT_TRUE(std::includes(near_brute.begin(), near_brute.end(), listed.begin(), listed.end()))
          << "particle " << i << " skin " << skin << ": an entry beyond the radius";
      extra += static_cast<std::int64_t>(listed.size() - brute.size());
    }
    // Those in the band beyond the radius: one entry in 10 000 at most (a few here).
    std::printf("skin %g: %lld entries, %lld of them beyond the radius\n", skin,
                static_cast<long long>(nl.pairs()), static_cast<long long>(extra));
    EXPECT_LE(extra, nl.pairs() / 10000) << "skin " << skin;
  }
  // With an inner radius, each row the same entries, its first ones (whole vectors) at least
  // inner + skin away, and fewer than a vector of such ones left in the rest.
  // (A box a little longer in x and y, so that the skin is not cut to fit.)
  const PeriodicBox longer(Vec3(3.6, 3.6, 4.2));
  for (double& v : x) v *= 1.2;
  for (double& v : y) v *= 3.6 / 3.3;
  const double inner = 0.6, skin = 0.1;
  NeighbourList plain(longer, 1.0, skin), split(longer, 1.0, skin, 0, kSimdAuto, inner);
  plain.build(x, y, z);
  split.build(x, y, z);
  ASSERT_EQ(split.inner(), inner);
  ASSERT_EQ(split.skin(), skin);
  std::int64_t far_entries = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto row = [&](const NeighbourList& nl) {
      return std::multiset<int>(nl.neighbours().begin() + nl.begin(i),
                                nl.neighbours().begin() + nl.end(i));
    };
    ASSERT_EQ(row(split), row(plain)) << "particle " << i;
    const std::int64_t far = split.far_end(i) - split.begin(i);
    ASSERT_EQ(far % NeighbourList::kRowPad, 0);
    far_entries += far;
    int beyond_in_rest = 0;
    for (auto k = split.begin(i); k < split.end(i); ++k) {
      const auto j = static_cast<std::size_t>(NeighbourList::index_of(split.neighbours()[k]));
      const double dx = PeriodicBox::image(x[i] - x[j], 3.6, 1 / 3.6);
      const double dy = PeriodicBox::image(y[i] - y[j], 3.6, 1 / 3.6);
      const double dz = PeriodicBox::image(z[i] - z[j], 4.2, 1 / 4.2);
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (k < split.far_end(i))
        ASSERT_GE(r, inner + skin) << "particle " << i << ", far entry " << j;
      else
        beyond_in_rest += r > (inner + skin) * (1 + 1e-8);
    }
    ASSERT_LT(beyond_in_rest, NeighbourList::kRowPad) << "particle " << i;
  }
  EXPECT_GT(far_entries, plain.pairs() / 2);  // most entries are far ones
  EXPECT_THROW(NeighbourList(PeriodicBox(Vec3(2.9, 3, 3)), 1.0, 0.0), std::invalid_argument);
}

TEST(SphNeighbourList, InteriorRowsNeedNoImageWhileParticlesMoveLessThanHalfTheSkin) {
  // The pair passes take x_i - x_j without the minimum image for the rows the list flags
  // interior (NeighbourList::interior). The promise behind it: after every particle has
  // moved by less than skin/2 (and been wrapped into the box), the plain difference of
  // such a row's entries is still the minimum image, bit for bit. Random particles in a
  // box that has both kinds of row; the moves of up to 0.49 skin along random directions.
  const Vec3 L(6.0, 5.0, 7.0);
  const PeriodicBox box(L);
  const double rcut = 1.0, skin = 0.2;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0, 1), dir(-1, 1);
  std::vector<double> x, y, z;
  for (int i = 0; i < 3000; ++i) {
    x.push_back(L.x() * u(rng));
    y.push_back(L.y() * u(rng));
    z.push_back(L.z() * u(rng));
  }
  NeighbourList nl(box, rcut, skin);
  nl.build(x, y, z);
  int interior = 0, wrapped_elsewhere = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool flagged = nl.interior()[i];
    interior += flagged;
    // Flagged exactly when radius + skin from every face.
    const double m = nl.radius() + skin;
    const bool inside = x[i] >= m && x[i] <= L.x() - m && y[i] >= m && y[i] <= L.y() - m &&
                        z[i] >= m && z[i] <= L.z() - m;
    ASSERT_EQ(flagged, inside) << "particle " << i;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {  // the moves
    Vec3 d(dir(rng), dir(rng), dir(rng));
    d *= 0.49 * skin / std::max(d.norm(), 1e-12);
    x[i] = box.wrap(x[i] + d.x(), 0);
    y[i] = box.wrap(y[i] + d.y(), 1);
    z[i] = box.wrap(z[i] + d.z(), 2);
  }
  const double* c[3] = {x.data(), y.data(), z.data()};
  for (std::size_t i = 0; i < x.size(); ++i)
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = static_cast<std::size_t>(NeighbourList::index_of(nl.neighbours()[k]));
      bool plain_is_image = true;
      for (int a = 0; a < 3; ++a) {
        const double diff = c[a][i] - c[a][j];
        plain_is_image = plain_is_image && diff == PeriodicBox::image(diff, L[a], 1 / L[a]);
      }
      if (nl.interior()[i])
        ASSERT_TRUE(plain_is_image) << "interior row " << i << ", entry " << j;
      else
        wrapped_elsewhere += !plain_is_image;
    }
  std::printf("%d of %zu rows interior; %d entries of the other rows need the image\n", interior,
              x.size(), wrapped_elsewhere);
  EXPECT_GT(interior, 200);
  EXPECT_GT(wrapped_elsewhere, 1000);  // the flag is not for rows that would pass anyway
}

TEST(SphFluid, AtRestStaysAtRest) {
  auto sim = make_simulation(scenes::sph_box(3, 3, 3, 1.0 / 3.0, 1.0));
  ASSERT_EQ(std::string(sim->model_name()), "sph");
  for (int k = 0; k < 1000; ++k) sim->step();
  const auto f = sim->fluid_summary();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->particles, 729);
  EXPECT_LT(f->max_speed, 1e-6 * 2.0);  // 1e-6 cs
}

// A background pressure stiffens the particle arrangement like a sound speed of
// sqrt(pb/rho0): at 0.25 h/cs a fluid at rest with pb = 100 (cs = 2) blew up after 26
// steps (Mach 0.88). With pb in the acoustic limit it stays at rest, and the old step
// is refused up front naming time.dt.
TEST(SphFluid, ABackgroundPressureEntersTheAcousticLimit) {
  Params p = scenes::sph_box(4, 4, 4, 1.0 / 3.0, 5.0);
  p.fluid.background_pressure = 100;
  auto sim = make_simulation(p);
  const double limit =
      0.25 * (1.0 / 3.0) / std::sqrt(4.0 + 100.0);  // 0.25 h / sqrt(cs^2 + pb/rho0)
  EXPECT_LE(sim->setup().dt, limit);
  EXPECT_GT(sim->setup().dt, 0.99 * limit);  // (the duration in whole steps)
  while (sim->state().step < sim->setup().steps) sim->step();
  EXPECT_LT(sim->fluid_summary()->max_speed, 1e-9);
  p.time.dt = 0.25 * (1.0 / 3.0) / 2.0;
  try {
    make_simulation(p);
    FAIL() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "time.dt");
  }
}

// The lowest fluid.h_over_dx the loader takes (0.75): the density pass on the lattice at
// rest gives the brute-force lattice sum of the kernel, within 1 % of rho0.
TEST(SphFluid, TheNarrowestKernelAllowedGivesTheRestDensityWithinOnePercent) {
  const double dx = 1.0 / 3.0, h_over_dx = 0.75;
  Params p = scenes::sph_box(3, 3, 3, dx, 1.0);
  p.fluid.h_over_dx = h_over_dx;
  auto sim = make_simulation(p);
  sim->step();
  const QuinticKernel k(h_over_dx * dx);
  double wsum = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int l = -3; l <= 3; ++l) wsum += k.w(dx * Vec3(i, j, l).norm());
  const double lattice_error = std::abs(wsum * dx * dx * dx - 1);
  const auto f = sim->fluid_summary();
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->density_error_max, lattice_error, 1e-6);
  EXPECT_LT(f->density_error_max, 0.01);
}

// With the paper's h = dx, Eq. 28's central viscous term underestimates the shear
// response of a lattice: the discrete operator applied to u = sin(k y) x, in the
// long-wave limit, is a fraction of nu k^2 that this test computes independently by
// direct lattice summation of the kernel; the model's force pass reproduces it. (The
// standard Morris Laplacian gives 1.001 on the same lattice: the deficit belongs to the
// central form at h = dx, not to the code.)
TEST(SphViscousOperator, ShearResponseOnTheLatticeMatchesTheLatticeSum) {
  for (double ratio : {1.0, 1.5}) {
    const double dx = 1.0 / 3.0, L = 60;  // long wave: no smoothing error
    Params p = scenes::kolmogorov(dx, L, 1e-3, 1.0, ratio, true);
    p.flow.body_force = "none";     // the viscous response alone
    auto sim = make_simulation(p);  // the force pass at t = 0 is done at construction
    const auto& q = as_sph(*sim).particles();
    const double k = 2 * M_PI / L, nu = 0.2;
    // The model's response: a_x = -c nu k^2 u_x; fit c over the particles.
    double num = 0, den = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      num += q.ax[i] * q.vx[i];
      den += q.vx[i] * q.vx[i];
    }
    const double c_model = -num / den / (nu * k * k);
    // Oracle: 10 dx^3 sum_j (-W'(r)/r) e_x^2 (1 - cos(k y_j)) / k^2 over the lattice.
    const QuinticKernel w(ratio * dx);
    double c_lattice = 0;
    const int n = static_cast<int>(3 * ratio) + 1;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l) {
          const Vec3 r = dx * Vec3(i, j, l);
          const double rn = r.norm();
          if (rn == 0 || rn >= w.rcut) continue;
          c_lattice += -10 * dx * dx * dx * w.dw(rn) / rn * std::pow(r.x() / rn, 2) *
                       (1 - std::cos(k * r.y())) / (k * k);
        }
    std::printf("h/dx = %.1f: shear response / nu k^2 = %.4f (model), %.4f (lattice sum)\n", ratio,
                c_model, c_lattice);
    EXPECT_NEAR(c_model, c_lattice, 2e-3 * c_lattice);
    if (ratio == 1.0) {
      EXPECT_NEAR(c_lattice, 0.882, 0.002);
    } else {
      EXPECT_NEAR(c_lattice, 0.985, 0.002);
    }
  }
}

// The flows of the issue, at dx = a/3 with one wavelength of 12 a: errors against the
// analytic solutions shrink as h/dx grows, and are below 2.5 % at h = 1.5 dx. At the
// paper's h = dx they are 8-17 % (the lattice deficit above); see docs/validation.md.
// error(dx, h/dx, L) at dx = 1/3, L = 12 for h = dx and 1.5 dx: under 2.5 % at 1.5 dx and
// at most half the error at h = dx.
void expect_better_at_wider_kernel(const char* what,
                                   double (*error)(double, double, double, const std::string&)) {
  const double e1 = error(1.0 / 3.0, 1.0, 12, "paper"), e15 = error(1.0 / 3.0, 1.5, 12, "paper");
  std::printf("%s (dx = 1/3, L = 12): h = dx: %+.3f%%, h = 1.5 dx: %+.3f%%\n", what, 100 * e1,
              100 * e15);
  EXPECT_LT(std::abs(e15), 0.025);
  EXPECT_LT(std::abs(e15), 0.5 * std::abs(e1));
}

TEST(SphFlow, KolmogorovFlowApproachesItsSteadyProfileAsHOverDxGrows) {
  expect_better_at_wider_kernel("Kolmogorov amplitude error", kolmogorov_error);
}

TEST(SphFlow, TaylorGreenVortexDecaysAtTheViscousRateAsHOverDxGrows) {
  expect_better_at_wider_kernel("Taylor-Green amplitude error after one decay time",
                                taylor_green_error);
}

TEST(SphFluid, LinearMomentumIsConservedToRoundOff) {
  Params p = scenes::taylor_green_2d(1.0 / 3.0, 3, 0.1, 2.0);
  p.box = {3, 3, 3};
  p.time.dt = 0.01;  // 100 steps = t 1: about one viscous decay time, the flow is still there
  auto sim = make_simulation(p);
  const auto f0 = sim->fluid_summary();
  double scale = 0;
  for (int k = 0; k < 100; ++k) sim->step();
  const auto f1 = sim->fluid_summary();
  const auto& q = as_sph(*sim).particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    scale += as_sph(*sim).particle_mass() * std::abs(q.vx[i]);
  EXPECT_GT(scale, 0.01);
  EXPECT_LT((f1->momentum - f0->momentum).norm(), 1e-13 * scale);
}

TEST(SphFluid, PairForcesAreCentralSoAngularMomentumIsConserved) {
  // A blob of particles with random velocities far from the periodic faces: the sum of
  // m a and of r x m a over one force pass vanish to round-off.
  const PeriodicBox box(Vec3(12, 12, 12));
  const QuinticKernel kernel(1.0 / 3.0);
  Particles q = test::random_blob(4);
  NeighbourList nl(box, kernel.rcut, 0.0);
  nl.build(q.x, q.y, q.z);
  compute_density(q, nl, box, kernel, 2);
  const EquationOfState eos{1.0, 2.0, 7.0, 0.5};
  compute_pressure(q, 1.0 / 27.0, eos, 2);
  compute_accelerations(q, q.vx, q.vy, q.vz, nl, box, kernel, 0.2, 1.0 / 27.0, 2);
  const test::MomentumSums m = test::momentum_sums(q);
  EXPECT_GT(m.force_scale, 0);
  EXPECT_LT(m.force.norm(), 1e-13 * m.force_scale);
  EXPECT_LT(m.torque.norm(), 1e-13 * m.torque_scale);
}

TEST(SphFluid, OneAndTwoThreadsGiveTheSameBits) {
  Params p = scenes::taylor_green_2d(1.0 / 3.0, 6, 0.1, 1.0);
  const auto [a, b] = test::run_on_1_and_2_threads(p, 40);
  EXPECT_EQ(as_sph(*b).threads(), 2);
  const auto &qa = as_sph(*a).particles(), &qb = as_sph(*b).particles();
  ASSERT_EQ(qa.size(), qb.size());
  for (std::size_t i = 0; i < qa.size(); ++i) {
    ASSERT_EQ(qa.id[i], qb.id[i]);
    ASSERT_EQ(qa.x[i], qb.x[i]) << i;
    ASSERT_EQ(qa.vx[i], qb.vx[i]) << i;
    ASSERT_EQ(qa.vy[i], qb.vy[i]) << i;
    ASSERT_EQ(qa.d[i], qb.d[i]) << i;
  }
  EXPECT_GT(as_sph(*a).list_builds(), 1);  // rebuilds and reorders happened
}

TEST(SphFluid, ThreadedForcePassMatchesABruteForceSerialReference) {
  Params p = scenes::taylor_green_2d(1.0 / 3.0, 3, 0.1, 1.0);
  p.box = {3, 3, 3.3333333333333335};
  auto sim = make_simulation(p);
  for (int k = 0; k < 20; ++k) sim->step();
  const SphModel& m = as_sph(*sim);
  const auto& q = m.particles();
  const QuinticKernel w(1.0 / 3.0);
  const Vec3 L(3, 3, 3.3333333333333335);
  const std::size_t n = q.size();
  // Reference (engine/reference/sph_brute_force): O(N^2) over all pairs with the minimum
  // image, Eq. 28 term by term, at the current positions and the velocities the model used
  // (its last predicted velocities are not exposed, so the comparison uses a fresh pass on
  // both sides with the same inputs).
  const EquationOfState eos{1.0, 2.0, 7.0, 0.0};
  const std::vector<double> d = reference::sph_number_density(q, L, w);
  const std::vector<double> P = reference::sph_pressure(d, m.particle_mass(), eos);
  const Vec3s a = reference::sph_accelerations(q, L, w, d, P, 0.2, m.particle_mass());
  // The fast path on a copy, 2 threads: rows as they come, and rows that start with their
  // entries beyond 2h (the model's), where the passes take the kernel's outer bracket alone.
  for (const double inner : {0.0, 2 * w.h}) {
    SCOPED_TRACE("inner radius " + std::to_string(inner));
    Particles c = q;
    const PeriodicBox box(L);
    NeighbourList nl(box, w.rcut, 0.1, 2, kSimdAuto, inner);
    nl.build(c.x, c.y, c.z);
    compute_density(c, nl, box, w, 2);
    compute_pressure(c, m.particle_mass(), eos, 2);
    compute_accelerations(c, c.vx, c.vy, c.vz, nl, box, w, 0.2, m.particle_mass(), 2);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(c.d[i], d[i], 1e-12 * d[i]);
      worst =
          std::max(worst, (Vec3(c.ax[i], c.ay[i], c.az[i]) - a[i]).norm() / (a[i].norm() + 1e-3));
    }
    EXPECT_LT(worst, 1e-9);
  }
}

TEST(SphFluid, TheEquationOfStateMatchesTheTaitFormula) {
  // Whole exponents go by repeated squaring, others by std::pow: both against
  // p0 ((rho/rho0)^gamma - 1) + pb computed here with std::pow.
  for (const double gamma : {1.0, 2.0, 7.0, 7.5}) {
    const EquationOfState eos{1.3, 2.0, gamma, 0.25};
    for (const double rho : {0.9, 1.3, 1.31, 1.7}) {
      const double exact = 1.3 * 4.0 / gamma * (std::pow(rho / 1.3, gamma) - 1) + 0.25;
      EXPECT_NEAR(eos.pressure(rho), exact, 1e-14 * (std::abs(exact) + 1)) << gamma << " " << rho;
    }
  }
}

TEST(SphFluid, BadSetUpsAreRefusedNamingTheKey) {
  auto key_of = [](const Params& p) {
    for (const auto& e : validate(p)) return e.key + ": " + e.message;
    return std::string();
  };
  Params p = scenes::sph_box(2, 3, 3, 1.0 / 3.0, 1.0);  // 2 < 3 cut-offs
  EXPECT_EQ(key_of(p).rfind("fluid.dx: gives fewer than 3 cells across box.lx", 0), 0u)
      << key_of(p);
  p = scenes::sph_box(3, 3, 3.1, 1.0 / 3.0, 1.0);
  EXPECT_EQ(key_of(p).rfind("box.lz: must be a whole number of lattice spacings", 0), 0u)
      << key_of(p);
  p = scenes::taylor_green_2d(1.0 / 3.0, 6, 0.3, 1.0);  // U = 0.3 > 0.1 cs
  EXPECT_EQ(key_of(p).rfind("fluid.sound_speed: too low for this flow", 0), 0u) << key_of(p);
  p = scenes::kolmogorov(1.0 / 3.0, 6, 0.5, 1.0);
  EXPECT_EQ(key_of(p).rfind("fluid.sound_speed", 0), 0u) << key_of(p);
  p = scenes::taylor_green_2d(1.0 / 3.0, 6, 0.05, 1.0);
  p.box.ly = 5;  // not a whole number of wavelengths: the field would jump at the wrap
  EXPECT_EQ(key_of(p).rfind("box.ly: the Taylor-Green field", 0), 0u) << key_of(p);
  p = scenes::kolmogorov(1.0 / 3.0, 6, 0.01, 1.0);
  p.flow.wavenumber = 1.5;
  EXPECT_EQ(key_of(p).rfind("flow.wavenumber: flow.wavenumber 1.5 gives", 0), 0u) << key_of(p);
  p = scenes::sph_box(3, 3, 3, 1.0 / 3.0, 1.0);
  p.beads.count = 3;  // a chain of length 6 in a box of 3
  EXPECT_EQ(key_of(p).rfind("box.lx: the chain of 3 beads", 0), 0u) << key_of(p);
  EXPECT_NE(key_of(p).find("needs box.lx and box.lz of at least"), std::string::npos)
      << key_of(p);  // what fits
  // Stream quanta too fine for any value to fit 2^31 of them: refused up front, not
  // after the run has started writing (cs = 2: velocities need quanta of 9.3e-10 or more).
  p = scenes::sph_box(3, 3, 3, 1.0 / 3.0, 1.0);
  p.output.stream_quantum_v = 1e-300;
  EXPECT_EQ(key_of(p).rfind(
                "output.stream_quantum_v: stores velocities (below the speed of sound) up to 2 "
                "in more than 2^31 quanta of 1e-300; use at least 9.31323e-10",
                0),
            0u)
      << key_of(p);
  p.output.stream_quantum_v = 1e-9;
  EXPECT_EQ(key_of(p), "");
  p.output.stream_quantum_x = 1e-12;
  EXPECT_EQ(key_of(p).rfind("output.stream_quantum_x: stores positions up to 3", 0), 0u)
      << key_of(p);
  p.output.stream_fluid = "none";  // nothing quantised
  EXPECT_EQ(key_of(p), "");
  // A chain whose beads would move faster than 0.1 cs (here omega R = 0.05 x 2 against
  // cs = 1e-3): refused up front, not stopped as unstable at its first step.
  p = scenes::sph_box(12, 6, 12, 0.5, 10.0);
  p.beads.count = 2;
  p.field.omega = 0.05;
  p.fluid.sound_speed = 1e-3;
  try {
    make_simulation(p);
    FAIL() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "fluid.sound_speed");
    EXPECT_NE(std::string(e.what()).find("too low for this chain: its beads move at about 0.1 "),
              std::string::npos)
        << e.what();
  }
  p.fluid.sound_speed = 2;
  EXPECT_NO_THROW(make_simulation(p));
  p = scenes::sph_box(3, 3, 3, 1.0 / 3.0, 1.0);
  p.time.dt = 0.1;  // above the acoustic limit 0.25 dx/cs = 0.0417
  try {
    make_simulation(p);
    FAIL() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "time.dt");
  }
  EXPECT_NE(check_value(*find_param("fluid.viscosity"), ParamValue(-0.1)), "");
  EXPECT_NE(check_value(*find_param("fluid.density"), ParamValue(0.0)), "");
  EXPECT_NE(check_value(*find_param("fluid.dx"), ParamValue(-1.0)), "");
}

// A non-finite velocity (here planted in one particle; its neighbours catch it in the
// force pass) stops the step naming a particle; the check rides along the step's parallel
// kick on every thread count.
TEST(SphFlow, ANonFiniteParticleStopsTheRunNamingIt) {
  for (const int threads : {1, 2}) {
    Params p = scenes::sph_box(3, 3, 3, 1.0 / 3.0, 1.0);
    p.fluid.threads = threads;
    auto sim = make_simulation(p);
    auto& q = const_cast<sph::Particles&>(as_sph(*sim).particles());
    const std::size_t k = q.size() - 3;  // in the second thread's rows
    q.vx[k] = std::numeric_limits<double>::quiet_NaN();
    try {
      sim->step();
      FAIL() << "stepped on with a NaN velocity, " << threads << " threads";
    } catch (const SimulationError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("step 0 (t = 0): fluid particle "), std::string::npos) << what;
      EXPECT_NE(what.find(" has a non-finite velocity or density"), std::string::npos) << what;
    }
  }
}

// A time step far beyond the acoustic limit (CFL 1 instead of 0.25) blows the fluid up;
// the run must stop with an error naming the cause, not carry on with a wrong fluid.
TEST(SphFlow, AnUnstableRunStopsWithAnErrorInsteadOfRunningOnSilently) {
  Params p = scenes::kolmogorov(0.25, 12, 0.05, 30, 1.0, true);
  p.fluid.dt_acoustic = 1.0;
  p.fluid.dt_viscous = 1.0;
  auto sim = make_simulation(p);
  const ChainRunResult r = run_chain(*sim, ChainRunOptions{});
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find("the fluid reached Mach"), std::string::npos) << r.error;
  // The default limits (the authors' 0.25 h/cs and 0.125 rho0 h^2/eta0) hold over the run.
  p.fluid.dt_acoustic = 0.25;
  p.fluid.dt_viscous = 0.125;
  auto ok = make_simulation(p);
  const ChainRunResult r2 = run_chain(*ok, ChainRunOptions{});
  EXPECT_TRUE(r2.completed) << r2.error;
  EXPECT_LT(ok->fluid_summary()->max_speed, 0.06);
}
