// The SIMD targets of the SPH pair passes (engine/sph/simd_target.hpp): every target
// compiled into this binary that this CPU runs gives the portable ("scalar") target's
// density, forces and neighbour list, on a random particle set and on a jittered lattice
// with two beads; each target gives the same bits for 1 and 2 threads; fluid.simd values
// this CPU or build cannot run are refused naming the key and the CPU's targets. Run on
// any machine, this checks the best target ("auto") against the scalar one in one binary.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cmath>
#include <random>

#include "engine/models/sph_model.hpp"
#include "engine/param_schema.hpp"
#include "engine/sph/density_eos.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "engine/sph/simd_target.hpp"
#include "tests/support/sph_checks.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
using namespace magchain::sph;

namespace {

struct Set {
  std::string name;
  PeriodicBox box;
  Particles q;
};

// Random positions in a 3 x 3.2 x 3.4 box, random velocities, at dx = 1/3 density.
Set random_set() {
  Set s{"random", PeriodicBox(Vec3(3, 3.2, 3.4)), {}};
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 0.1);
  const std::size_t n = 27 * 3 * 3 * 4;
  s.q.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.q.x[i] = 3 * u(rng);
    s.q.y[i] = 3.2 * u(rng);
    s.q.z[i] = 3.4 * u(rng);
    s.q.vx[i] = g(rng);
    s.q.vy[i] = g(rng);
    s.q.vz[i] = g(rng);
  }
  return s;
}

// The model's lattice with two beads (their frozen particles included), each particle
// moved by up to 0.1 dx and given a random velocity.
Set lattice_with_beads() {
  Params p = scenes::sph_beads(6, 6, 6, 1.0 / 3.0, 1, {Vec3(-1.2, 0, 0), Vec3(1.2, 0, 0)});
  auto sim = make_simulation(p);
  Set s{"lattice with beads", PeriodicBox(Vec3(6, 6, 6)),
        dynamic_cast<SphModel&>(*sim).particles()};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    s.q.x[i] = s.box.wrap(s.q.x[i] + 0.1 / 3 * u(rng), 0);
    s.q.y[i] = s.box.wrap(s.q.y[i] + 0.1 / 3 * u(rng), 1);
    s.q.z[i] = s.box.wrap(s.q.z[i] + 0.1 / 3 * u(rng), 2);
    s.q.vx[i] = 0.1 * u(rng);
    s.q.vy[i] = 0.1 * u(rng);
    s.q.vz[i] = 0.1 * u(rng);
  }
  return s;
}

struct Result {
  std::vector<std::int32_t> list;  // rows: the far entries' count, the entries, then -1
  std::vector<double> d, ax, ay, az;
};

Result passes(const Set& s, SimdTarget t, int threads, ViscousOperator op) {
  Particles q = s.q;
  const QuinticKernel kernel(1.0 / 3.0);
  // The model's list: rows that start with their entries beyond 2h.
  NeighbourList nl(s.box, kernel.rcut, 0.1 / 3, threads, t, 2 * kernel.h);
  nl.build(q.x, q.y, q.z);
  Result r;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto ii = static_cast<std::int64_t>(i);
    r.list.push_back(static_cast<std::int32_t>(nl.far_end(ii) - nl.begin(ii)));
    for (std::int64_t k = nl.begin(ii); k < nl.end(ii); ++k) r.list.push_back(nl.neighbours()[k]);
    r.list.push_back(-1);
  }
  compute_density(q, nl, s.box, kernel, threads, t);
  compute_pressure(q, 1.0 / 27.0, EquationOfState{1.0, 2.0, 7.0, 0.5}, threads);
  compute_accelerations(q, q.vx, q.vy, q.vz, nl, s.box, kernel, 0.2, 1.0 / 27.0, threads, nullptr,
                        t, op);
  r.d = q.d;
  r.ax = q.ax;
  r.ay = q.ay;
  r.az = q.az;
  return r;
}

SimdTarget scalar_target() { return available_simd_targets().back(); }

constexpr ViscousOperator kOperators[] = {ViscousOperator::Paper, ViscousOperator::EspanolRevenga,
                                          ViscousOperator::Morris};

}  // namespace

TEST(SphSimd, TheScalarTargetIsAlwaysAvailableAndAutoIsTheBest) {
  const auto targets = available_simd_targets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(simd_target_name(targets.back()), "scalar");
  EXPECT_EQ(best_simd_target(), targets.front());
  EXPECT_EQ(simd_target_from_name("auto"), targets.front());
  for (const SimdTarget t : targets) EXPECT_EQ(simd_target_from_name(simd_target_name(t)), t);
  std::printf("SIMD targets this CPU runs: %s\n", available_simd_names().c_str());
}

// Tolerances: the targets differ in the order of each row's sum (2, 4 or 8 partial sums)
// and in fused multiply-adds, so each value moves by a few units of the last place of the
// row's largest terms: relative 1e-13 for the density (a sum of positive terms), 1e-10 of
// the set's largest acceleration for the forces (whose terms cancel). The list is exact.
TEST(SphSimd, EveryTargetGivesTheScalarTargetsDensityForcesAndList) {
  const SimdTarget scalar = scalar_target();
  for (const Set& s : {random_set(), lattice_with_beads()}) {
    for (const ViscousOperator op : kOperators) {
      const Result ref = passes(s, scalar, 2, op);
      double amax = 0;
      for (std::size_t i = 0; i < ref.ax.size(); ++i)
        amax = std::max({amax, std::abs(ref.ax[i]), std::abs(ref.ay[i]), std::abs(ref.az[i])});
      ASSERT_GT(amax, 1e-3) << s.name;
      for (const SimdTarget t : available_simd_targets()) {
        if (t == scalar) continue;
        SCOPED_TRACE(s.name + ", " + simd_target_name(t) + ", operator " +
                     std::to_string(static_cast<int>(op)));
        const Result r = passes(s, t, 2, op);
        ASSERT_EQ(r.list, ref.list);
        double dworst = 0, aworst = 0;
        for (std::size_t i = 0; i < ref.d.size(); ++i) {
          dworst = std::max(dworst, std::abs(r.d[i] - ref.d[i]) / ref.d[i]);
          aworst = std::max({aworst, std::abs(r.ax[i] - ref.ax[i]), std::abs(r.ay[i] - ref.ay[i]),
                             std::abs(r.az[i] - ref.az[i])});
        }
        EXPECT_LT(dworst, 1e-13);
        EXPECT_LT(aworst, 1e-10 * amax);
        if (op == ViscousOperator::Paper)
          std::printf(
              "%s, %s against scalar: density %.2e (relative), acceleration %.2e (of max %.3g)\n",
              s.name.c_str(), simd_target_name(t).c_str(), dworst, aworst / amax, amax);
      }
    }
  }
}

TEST(SphSimd, EachTargetGivesTheSameBitsForOneAndTwoThreads) {
  for (const Set& s : {random_set(), lattice_with_beads()})
    for (const SimdTarget t : available_simd_targets()) {
      SCOPED_TRACE(s.name + ", " + simd_target_name(t));
      const Result a = passes(s, t, 1, ViscousOperator::EspanolRevenga);
      const Result b = passes(s, t, 2, ViscousOperator::EspanolRevenga);
      EXPECT_EQ(a.list, b.list);
      EXPECT_EQ(a.d, b.d);
      EXPECT_EQ(a.ax, b.ax);
      EXPECT_EQ(a.ay, b.ay);
      EXPECT_EQ(a.az, b.az);
    }
}

TEST(SphSimd, AForcedTargetRunsTheModelAndIsNamedInItsDescription) {
  // Every available target through the model (fluid.simd), a few steps with 1 and 2
  // threads: the same bits, and the description (the run header) names the target.
  for (const SimdTarget t : available_simd_targets()) {
    Params p = scenes::taylor_green_2d(1.0 / 3.0, 3, 0.1, 1.0);
    p.fluid.simd = simd_target_name(t);
    const auto [a, b] = test::run_on_1_and_2_threads(p, 10);
    EXPECT_NE(a->describe().find("simd " + simd_target_name(t)), std::string::npos);
    EXPECT_EQ(a->fluid_summary()->simd, simd_target_name(t));
    const auto &qa = dynamic_cast<SphModel&>(*a).particles(),
               &qb = dynamic_cast<SphModel&>(*b).particles();
    EXPECT_EQ(qa.vx, qb.vx) << simd_target_name(t);
    EXPECT_EQ(qa.d, qb.d) << simd_target_name(t);
  }
}

TEST(SphSimd, BadValuesOfFluidSimdAreRefused) {
  {
    Params p = scenes::taylor_green_2d(1.0 / 3.0, 3, 0.1, 1.0);
    // Not a target at all: the schema refuses it (its choices), and validate() names the key.
    const ParamSpec* spec = find_param("fluid.simd");
    ASSERT_NE(spec, nullptr);
    EXPECT_NE(check_value(*spec, ParamValue(std::string("avx1024"))), "");
    EXPECT_EQ(check_value(*spec, ParamValue(std::string("scalar"))), "");
    p.fluid.simd = "avx1024";
    bool named = false;
    for (const auto& e : validate(p)) named = named || e.key == "fluid.simd";
    EXPECT_TRUE(named);
  }
  EXPECT_THROW(simd_target_from_name("avx1024"), std::invalid_argument);
  // A CPU without AVX-512 or AVX2 (Highway's mock of the CPU's targets): "avx512" and
  // "avx2" are refused naming what this CPU runs, and "auto" falls back to SSE4 or below.
  hwy::SetSupportedTargetsForTest(HWY_SSE4 | HWY_EMU128 | HWY_SCALAR);
  std::string error;
  try {
    simd_target_from_name("avx512");
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  const std::string names = available_simd_names();
  const std::string best = simd_target_name(best_simd_target());
  EXPECT_THROW(simd_target_from_name("avx2"), std::invalid_argument);
  Params p = scenes::taylor_green_2d(1.0 / 3.0, 3, 0.1, 1.0);
  p.fluid.simd = "avx2";
  std::string model_error;
  try {
    make_simulation(p);
  } catch (const std::exception& e) {
    model_error = e.what();
  }
  hwy::SetSupportedTargetsForTest(0);  // back to the real CPU
  EXPECT_NE(error.find("not available on this CPU"), std::string::npos) << error;
  EXPECT_NE(error.find(names), std::string::npos) << error;
  EXPECT_EQ(names.find("avx"), std::string::npos) << names;
  EXPECT_TRUE(best == "sse4" || best == "scalar") << best;
  EXPECT_NE(model_error.find("fluid.simd"), std::string::npos) << model_error;
}
