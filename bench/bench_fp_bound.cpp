// The arithmetic bound of the SPH pair passes on this machine: for each SIMD target, the
// rates of one core at independent multiply-adds, adds, square roots and divisions (vectors
// of doubles per ns, many independent chains so that latency does not count), and what
// they allow the density and force passes if nothing else (loads, transposes, the list
// build, memory) took time. The operation counts per vector are the ones of
// engine/sph/density_eos.cpp and engine/sph/forces_eq28.cpp (the paper's operator, a row
// that needs no periodic image); docs/simd.md compares the bound with bench_sph_throughput.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <fmt/core.h>
#include <string>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/bench_fp_bound.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "bench/simd_choice.hpp"

HWY_BEFORE_NAMESPACE();
namespace magchain::bench::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Seconds for one of reps x kChains operations kOp (0 multiply-add, 1 add, 2 square root,
// 3 division) on vectors of up to 8 doubles; *lanes: the vector's lanes.
template <int kOp>
double TimeOpsT(std::int64_t reps, int* lanes) {
  const hn::CappedTag<double, 8> d;
  *lanes = static_cast<int>(hn::Lanes(d));
  constexpr int kChains = 12;  // with the three constants, within 16 registers
  hn::Vec<decltype(d)> v[kChains];
  for (int k = 0; k < kChains; ++k) v[k] = hn::Set(d, 1.5 + 0.01 * k);
  const auto a = hn::Set(d, 0.999999), b = hn::Set(d, 1e-7), c = hn::Set(d, 2.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t r = 0; r < reps; ++r) {
    for (int k = 0; k < kChains; ++k) {
      if constexpr (kOp == 0) v[k] = hn::MulAdd(v[k], a, b);
      if constexpr (kOp == 1) v[k] = hn::Add(v[k], b);
      if constexpr (kOp == 2) v[k] = hn::Sqrt(v[k]);
      if constexpr (kOp == 3) v[k] = hn::Div(c, v[k]);
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto sum = v[0];  // the results kept alive
  for (int k = 1; k < kChains; ++k) sum = hn::Add(sum, v[k]);
  volatile double sink = hn::GetLane(sum);
  (void)sink;
  return std::chrono::duration<double>(t1 - t0).count() /
         (static_cast<double>(reps) * kChains);
}

double TimeOps(int op, std::int64_t reps, int* lanes) {
  switch (op) {
    case 0:
      return TimeOpsT<0>(reps, lanes);
    case 1:
      return TimeOpsT<1>(reps, lanes);
    case 2:
      return TimeOpsT<2>(reps, lanes);
    default:
      return TimeOpsT<3>(reps, lanes);
  }
}

}  // namespace magchain::bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/sph/simd_dispatch.hpp"

namespace magchain::bench {

// The target's TimeOps.
auto time_ops(sph::SimdTarget t) {
  using Fn = decltype(HWY_STATIC_DISPATCH(TimeOps));
  static const sph::SimdEntry<Fn> table[] = MAGCHAIN_SIMD_TABLE(TimeOps);
  return sph::pick_simd(t, table);
}

}  // namespace magchain::bench

namespace {

using magchain::sph::SimdTarget;

// Operations a vector of pairs costs (counted in the passes' source): multiplications and
// fused multiply-adds, additions/subtractions/maxima, square roots, divisions.
struct PassOps {
  int fma, add, sqrt, div;
};
constexpr PassOps kDensity{17, 7, 1, 0};  // r^2 3, brackets 3, polynomial 11; differences 3,
                                          // clamps 3, sum 1; the square root
constexpr PassOps kForces{25, 12, 1, 1};  // r^2 3, 1/r 1, brackets 3, s 8, s/r 1, r.v 3,
                                          // coefficient 3, sums 3; differences 6, clamps 4,
                                          // two sums of pairs 2; square root, division
// A vector of far entries (NeighbourList::far_end): the outer bracket alone.
constexpr PassOps kDensityFar{7, 5, 1, 0};  // r^2 3, bracket 1, polynomial 3; differences 3,
                                            // clamp 1, sum 1; the square root
constexpr PassOps kForcesFar{17, 10, 1, 1};  // r^2 3, 1/r 1, bracket 1, s 2, s/r 1, r.v 3,
                                             // coefficient 3, sums 3; differences 6, clamps 2,
                                             // two sums of pairs 2; square root, division

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The arithmetic bound of the SPH pair passes on this machine"};
  std::string simd_arg = "all";
  double neighbours = 122.4, far = 0.721;
  int threads = 2;
  std::int64_t reps = 20'000'000;
  app.add_option("--simd", simd_arg, "SIMD targets: auto, all, or a comma-separated list");
  app.add_option("--neighbours", neighbours,
                 "list entries a particle (bench_sph_throughput's `neigh`; 122.4 at nx = 46)")
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--far", far,
                 "fraction of the entries in far vectors (bench_sph_throughput's `far "
                 "entries`)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--threads", threads, "cores the bound counts (linear in them)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--reps", reps, "repetitions of each timed loop")
      ->check(CLI::Range(std::int64_t{1000}, std::int64_t{1'000'000'000}));
  CLI11_PARSE(app, argc, argv);

  fmt::print(
      "One core, independent chains; vectors of doubles per ns for multiply-add, add, square "
      "root, division; the passes' bound with {} list entries a particle ({} of them in far "
      "vectors) on {} cores, if only this arithmetic took time\n",
      neighbours, far, threads);
  fmt::print("{:>8} {:>5} {:>8} {:>8} {:>8} {:>8} {:>13} {:>13} {:>16}\n", "simd", "lanes", "fma",
             "add", "sqrt", "div", "density ns/v", "forces ns/v", "bound M p-st/s");
  for (const std::string& name : magchain::bench::simd_choice(simd_arg)) {
    SimdTarget t = 0;
    try {
      t = magchain::sph::simd_target_from_name(name);
    } catch (const std::exception& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    }
    const auto fn = magchain::bench::time_ops(t);
    int lanes = 1;
    double rate[4];  // vectors per ns
    for (int op = 0; op < 4; ++op) {
      const std::int64_t n = op < 2 ? reps : reps / 8;
      rate[op] = 1.0 / (fn(op, n, &lanes) * 1e9);
    }
    // A vector's time: the multiply-add and the add units work side by side; the square
    // root and the division share the divider.
    auto ns_a_vector = [&](const PassOps& o) {
      return std::max({o.fma / rate[0], o.add / rate[1], o.sqrt / rate[2] + o.div / rate[3]});
    };
    const auto mix = [&](const PassOps& whole, const PassOps& outer) {
      return far * ns_a_vector(outer) + (1 - far) * ns_a_vector(whole);
    };
    const double dens = mix(kDensity, kDensityFar), forc = mix(kForces, kForcesFar);
    // Each row runs its entries rounded up to whole vectors (half a vector more on average).
    const double vectors = (neighbours + 0.5 * (lanes - 1)) / lanes;
    const double ns_a_particle_step = vectors * (dens + forc);
    fmt::print("{:>8} {:>5} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>13.2f} {:>13.2f} {:>16.2f}\n",
               name, lanes, rate[0], rate[1], rate[2], rate[3], dens, forc,
               1e3 * threads / ns_a_particle_step);
  }
  return 0;
}
#endif  // HWY_ONCE
