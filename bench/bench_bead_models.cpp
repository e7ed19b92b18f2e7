// Throughput of the bead-level models: steps per second and field rotations per second
// for the paper's chain at 1.6 times its Eq. 27 frequency (it breaks and re-attaches, so
// the solver sees both close and open pairs), N = 7, 11 and 20, in `stokes` (overdamped
// and inertial) and `rpy` (RPY far field + near field, a dense Cholesky per velocity
// evaluation); and the time of one critical-frequency bisection (4 rotations a trial,
// 1 %) for N = 7 and 11, serially. Prints figures; asserts nothing.
//   ./build/bench/bench_bead_models [--benchmark_filter=rpy]
// The sweep of N = 4..11 as users run it (parallel trials) is timed with the command:
//   time ./build/app/magchain sweep fig5_sweep --n 4..11 --set fluid.model=rpy
#include <benchmark/benchmark.h>

#include <cmath>

#include "engine/critical_frequency.hpp"
#include "engine/simulation.hpp"
#include "tests/support/scenes.hpp"

using namespace magchain;

namespace {

Params chain(const char* model, const char* dynamics, int n, double ratio, double rotations) {
  Params p = scenes::model_chain(model, n, ratio, rotations);
  p.fluid.dynamics = dynamics;
  return p;
}

void BM_ChainSteps(benchmark::State& state, const char* model, const char* dynamics) {
  auto sim = make_simulation(chain(model, dynamics, static_cast<int>(state.range(0)), 1.6, 1000.0));
  for (int k = 0; k < 200; ++k) sim->step();  // warm-up
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim->step();
    ++steps;
  }
  const double steps_per_rotation = 2 * M_PI / sim->setup().omega / sim->setup().dt;
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["rotations/s"] = benchmark::Counter(
      static_cast<double>(steps) / steps_per_rotation, benchmark::Counter::kIsRate);
  state.counters["steps/rotation"] = steps_per_rotation;
  state.counters["dt"] = sim->setup().dt;
}

void BM_CriticalFrequencyBisection(benchmark::State& state, const char* model) {
  const int n = static_cast<int>(state.range(0));
  CriticalSweepOptions o;
  o.tolerance = 0.01;
  o.rotations = 4;
  double ratio = 0;
  int trials = 0;
  for (auto _ : state) {
    const auto r = find_critical_frequency(chain(model, "overdamped", n, 1, 1), n, o);
    ratio = r.omega_c_sim / r.omega_c_eq27;
    trials = r.trials;
  }
  state.counters["wc_sim/wc_eq27"] = ratio;
  state.counters["trials"] = trials;
}

}  // namespace

BENCHMARK_CAPTURE(BM_ChainSteps, stokes_overdamped, "stokes", "overdamped")
    ->Arg(7)
    ->Arg(11)
    ->Arg(20);
BENCHMARK_CAPTURE(BM_ChainSteps, stokes_inertial, "stokes", "inertial")->Arg(7)->Arg(11)->Arg(20);
BENCHMARK_CAPTURE(BM_ChainSteps, rpy, "rpy", "overdamped")->Arg(7)->Arg(11)->Arg(20);
BENCHMARK_CAPTURE(BM_CriticalFrequencyBisection, stokes, "stokes")
    ->Arg(7)
    ->Arg(11)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_CriticalFrequencyBisection, rpy, "rpy")
    ->Arg(7)
    ->Arg(11)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

BENCHMARK_MAIN();
