// SPH throughput on the case the peers were measured on (issue 3): a periodic unit cube
// with nx^3 lattice particles, 3D Taylor-Green initial velocity
//   u = U sin kx cos ky cos kz, v = -U cos kx sin ky cos kz, w = 0,  k = 2 pi, U = 1,
// c0 = 10 U, nu = 0.01, fixed dt = 0.25 dx/(c0 + U), cut-off 3 dx (h = dx), 5 warm-up and
// 20 timed steps, no output while timing. Prints, per nx and thread count: particle-steps
// per second, neighbour evaluations per second (list entries visited by the density and
// force passes), CPU core-seconds per particle-step, peak memory per particle, and the
// correctness guard: max|u| against exp(-3 nu k^2 t) (must agree within 1 %; else exit 1). Then
// runs the same case in PySPH (bench/pysph_tgv.py, TVF scheme, QuinticSpline h = dx, --openmp) and
// prints the ratio.
// --simd all runs every SIMD target this CPU has (engine/sph/simd_target.hpp) side by
// side, one after the other for each case, so a loaded machine weighs on all alike.
//   ./build/bench/bench_sph_throughput [--nx 31,46,64,100] [--threads 1,2] [--steps 20]
//                                      [--skin S] [--simd auto|all|avx2,scalar,...]
//                                      [--no-pysph]
#include <fmt/core.h>
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "bench/simd_choice.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/sph/simd_target.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;

namespace {

double peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
  return 0;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double g_skin = -1;  // --skin: neighbour-list skin in dx (default: the model's)

Params case_params(int nx, int threads, const std::string& simd) {
  const double dx = 1.0 / nx, U = 1.0, c0 = 10.0;
  Params p = scenes::sph_box(1, 1, 1, dx, 1.0);
  p.fluid.viscosity = 0.01;
  p.fluid.sound_speed = c0;
  p.fluid.threads = threads;
  p.fluid.simd = simd;
  if (g_skin >= 0) p.fluid.skin = g_skin;
  p.flow.initial = "taylor_green_3d";
  p.flow.velocity = U;
  p.flow.wavenumber = 2 * M_PI;
  p.time.dt = 0.25 * dx / (c0 + U);
  p.time.duration = 1000 * p.time.dt;
  return p;
}

struct Result {
  double pps = 0;     // particle-steps per second
  bool guard = true;  // max|u| within 1 % of the analytic decay
};

Result measure(int nx, int threads, int timed, const std::string& simd) {
  const Params p = case_params(nx, threads, simd);
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  const double n = static_cast<double>(m.particles().size());
  for (int k = 0; k < 5; ++k) sim->step();
  double entries = 0;
  const SphModel::Timings t_before = m.timings();
  const std::int64_t builds_before = m.list_builds();
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < timed; ++k) {
    sim->step();
    entries += 2.0 * static_cast<double>(m.neighbour_list().pairs());  // density + forces
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - c0;
  const double k2 = 4 * M_PI * M_PI, nu = 0.01;
  const double expected = std::exp(-3 * nu * k2 * sim->state().t);
  const double umax = sim->fluid_summary()->max_speed;
  const double guard = umax / expected - 1;
  Result r;
  r.pps = n * timed / wall;
  r.guard = std::abs(guard) < 0.01;
  fmt::print(
      "{:>4} {:>9.0f} {:>3} {:>7} {:>10.3f} {:>12.1f} {:>12.3e} {:>8.0f} {:>6.1f} {:>+9.4f}% {}\n",
      nx, n, threads, sph::simd_target_name(m.simd()), r.pps / 1e6, entries / wall / 1e6,
      cpu / (n * timed), peak_rss_bytes() / n, entries / (2 * timed * n), 100 * guard,
      r.guard ? "ok" : "GUARD FAILED");
  // Where the wall time of a step goes (ms a step), and how often the list was rebuilt.
  const SphModel::Timings& t_after = m.timings();
  const double ms = 1e3 / timed;
  const double list = (t_after.list - t_before.list) * ms,
               density = (t_after.density - t_before.density) * ms,
               forces = (t_after.forces - t_before.forces) * ms,
               total = (t_after.total - t_before.total) * ms;
  fmt::print(
      "{:>22} ms a step: list {:.2f} ({} builds in {} steps, {:.2f} ms each), density "
      "{:.2f}, forces {:.2f}, rest {:.2f}; far entries {:.1f} % of the list\n",
      "", list, m.list_builds() - builds_before, timed,
      list / std::max<double>(1.0, static_cast<double>(m.list_builds() - builds_before)) * timed,
      density, forces, total - list - density - forces,
      100.0 * static_cast<double>(m.neighbour_list().far_pairs()) /
          static_cast<double>(m.neighbour_list().pairs()));
  std::fflush(stdout);
  return r;
}

// Runs PySPH's solve() for `steps` steps; returns its wall time (NaN if PySPH is missing).
double pysph_seconds(int nx, int threads, int steps, double* umax) {
  const std::string cmd = fmt::format(
      "OMP_NUM_THREADS={} /usr/bin/python3 {}/bench/pysph_tgv.py --nx {} --steps {} --openmp "
      "2>/dev/null",
      threads, MAGCHAIN_SOURCE_DIR, nx, steps);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return NAN;
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  if (pclose(pipe) != 0) return NAN;
  const auto line = out.substr(out.rfind('{'));
  const auto j = nlohmann::json::parse(line);
  if (umax) *umax = j["max_u"].get<double>();
  return j["solve_seconds"].get<double>() / j["steps"].get<double>();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> nxs = {31, 46, 64, 100}, threads = {1, 2};
  bool no_pysph = false;
  int timed = 20;
  std::string simd_arg = "auto";
  CLI::App app{"SPH throughput on the peers' case: 3D Taylor-Green in a periodic unit cube"};
  bench::add_list(app, "--nx", nxs, "lattice particles across the cube", CLI::Range(9, 1000));
  bench::add_list(app, "--threads", threads, "thread counts", bench::kCount);
  app.add_option("--steps", timed, "timed steps (after 5 warm-up steps)")->check(bench::kCount);
  app.add_option("--skin", g_skin, "neighbour-list skin in dx (default: the model's)")
      ->check(bench::kNonNegative);
  app.add_option("--simd", simd_arg,
                 "SIMD targets: auto, all (every one this CPU runs), or a comma-separated list");
  app.add_flag("--no-pysph", no_pysph, "skip the PySPH comparison");
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  const std::vector<std::string> simds = bench::simd_choice(simd_arg);
  for (const auto& s : simds) {
    try {
      sph::simd_target_from_name(s);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "--simd: {}\n", e.what());
      return 2;
    }
  }
  const bool pysph = !no_pysph;
  fmt::print(
      "magchain SPH, 3D Taylor-Green in a periodic unit cube, c0 = 10, nu = 0.01, h = dx, "
      "cut-off 3 dx, dt = 0.25 dx/(c0+U), 5 warm-up + {} timed steps\n",
      timed);
  fmt::print("{:>4} {:>9} {:>3} {:>7} {:>10} {:>12} {:>12} {:>8} {:>6} {:>10}\n", "nx", "particles",
             "thr", "simd", "Mpart-st/s", "Mneigh-ev/s", "core-s/p-st", "B/part", "neigh", "guard");
  // ours[a][b][s]: nx a, thread count b, SIMD target s.
  std::vector<std::vector<std::vector<double>>> ours(nxs.size());
  bool guards = true;  // a failed guard makes the exit code 1: the figures are not of a valid run
  for (std::size_t a = 0; a < nxs.size(); ++a)
    for (int t : threads) {
      ours[a].emplace_back();
      for (const auto& s : simds) {
        const Result r = measure(nxs[a], t, timed, s);
        ours[a].back().push_back(r.pps);
        guards = guards && r.guard;
      }
    }
  const int code = guards ? 0 : 1;
  if (!pysph) return code;
  fmt::print(
      "\nPySPH (TVF scheme, QuinticSpline h = dx, --openmp; solve() only, after a "
      "compile run)\n");
  fmt::print("{:>4} {:>3} {:>12} {:>10}  magchain/PySPH ({})\n", "nx", "thr", "Mpart-st/s",
             "max|u|", fmt::join(simds, ", "));
  for (std::size_t a = 0; a < nxs.size(); ++a) {
    if (nxs[a] > 64) continue;  // PySPH at 1M particles takes too long here
    for (std::size_t b = 0; b < threads.size(); ++b) {
      double umax = 0;
      pysph_seconds(nxs[a], threads[b], 2, nullptr);  // warm the code cache
      const double s5 = pysph_seconds(nxs[a], threads[b], 5, nullptr);
      const double s25 = pysph_seconds(nxs[a], threads[b], 25, &umax);
      if (std::isnan(s25)) {
        fmt::print("PySPH not available (install python3-pysph: scripts/setup.sh --bench)\n");
        return code;
      }
      // Per-step time without the first 5 steps: (25 s25 - 5 s5) / 20.
      const double per_step = (25 * s25 - 5 * s5) / 20;
      const double pps = std::pow(nxs[a], 3) / per_step;
      std::vector<std::string> ratios;
      for (const double v : ours[a][b]) ratios.push_back(fmt::format("{:.2f}", v / pps));
      fmt::print("{:>4} {:>3} {:>12.3f} {:>10.4f}  {}\n", nxs[a], threads[b], pps / 1e6, umax,
                 fmt::join(ratios, ", "));
      std::fflush(stdout);
    }
  }
  return code;
}
