// SPH chain benchmark (issue 4): the N = 7 chain at 1.6 w_c (Eq. 27) with the paper's
// Sec. IV parameters in a 32 x 16 x 32 box at dx = a/2 (131 k particles), dt from the
// paper's rule (0.25 h/cs). Times --steps steps after 10 warm-up steps (or, with
// --rotation, one whole field rotation) and prints particle-steps per second, the wall
// time of one field rotation (measured, or extrapolated from the measured step rate),
// what the authors' code would need at its measured 130 k particle-steps/s
// (docs/physics.md, *The authors' code*),
// and where the time goes (phases of SphModel::timings()).
// --simd all runs every SIMD target this CPU has (engine/sph/simd_target.hpp), one after
// the other for each thread count.
//   ./build/bench/bench_sph_chain [--steps 1500 | --rotation] [--threads 1,2]
//                                 [--box 32,16,32] [--dx 0.5] [--skin S (in dx)]
//                                 [--simd auto|all|avx2,scalar,...]
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "bench/simd_choice.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/sph/simd_target.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;

namespace {

Params chain_case(const std::vector<double>& box, double dx, int threads) {
  return scenes::sph_chain(box[0], box[1], box[2], dx, threads);
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 1500;
  bool rotation_only = false;
  std::vector<int> threads = {1, 2};
  std::vector<double> box = {32, 16, 32};
  double dx = 0.5, skin = -1;
  CLI::App app{"SPH chain benchmark: the N = 7 chain at 1.6 w_c (issue 4)"};
  app.add_option("--steps", steps, "timed steps after 10 warm-up steps")->check(bench::kCount);
  app.add_flag("--rotation", rotation_only, "time one whole field rotation instead of --steps");
  bench::add_list(app, "--threads", threads, "thread counts", bench::kCount);
  bench::add_list(app, "--box", box, "box Lx,Ly,Lz in bead radii", bench::kLength)->expected(3);
  app.add_option("--dx", dx, "lattice spacing in bead radii")->check(bench::kLength);
  app.add_option("--skin", skin, "neighbour-list skin in dx (default: the model's)")
      ->check(bench::kNonNegative);
  std::string simd_arg = "auto";
  app.add_option("--simd", simd_arg,
                 "SIMD targets: auto, all (every one this CPU runs), or a comma-separated list");
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  const std::vector<std::string> simds = bench::simd_choice(simd_arg);
  for (int th : threads)
    for (const std::string& simd : simds) {
      Params p = chain_case(box, dx, th);
      p.fluid.simd = simd;
      if (skin >= 0) p.fluid.skin = skin;
      std::unique_ptr<Simulation> sim;
      try {
        sim = make_simulation(p);
      } catch (const std::exception& e) {
        fmt::print(stderr, "bench_sph_chain: {}\n", e.what());
        return 2;
      }
      auto& m = dynamic_cast<SphModel&>(*sim);
      const std::int64_t per_rotation = sim->setup().steps;
      if (rotation_only) steps = static_cast<int>(per_rotation);
      const auto n = static_cast<double>(m.particles().size());
      for (int k = 0; k < 10; ++k) sim->step();
      const SphModel::Timings t0 = m.timings();
      const std::int64_t builds0 = m.list_builds();
      const auto c0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) sim->step();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      const SphModel::Timings& t1 = m.timings();
      const double rate = steps / wall;
      const double rotation = static_cast<double>(per_rotation) / rate;
      fmt::print(
          "N = 7 chain, 1.6 w_c, box {}x{}x{}, dx = {}: {} particles ({} beads of {}), {} no-slip "
          "rows, dt = {:.4g}, {} steps per rotation, skin {} dx, {} list builds in the timed "
          "steps\n",
          box[0], box[1], box[2], dx, n, m.beads().size(), m.beads()[0].members.size(),
          m.no_slip_row_count(), sim->setup().dt, per_rotation, p.fluid.skin,
          m.list_builds() - builds0);
      fmt::print(
          "  {} threads, simd {}: {:.1f} steps/s, {:.3f} M particle-steps/s; one rotation: {:.0f} "
          "s ({:.1f} min, {} {} steps)\n",
          th, sph::simd_target_name(m.simd()), rate, rate * n / 1e6, rotation, rotation / 60,
          rotation_only ? "measured over its" : "extrapolated from", steps);
      const double authors = static_cast<double>(per_rotation) * n / 130e3;
      fmt::print(
          "  the authors' code at 130 k particle-steps/s: {:.0f} s ({:.1f} h); ratio {:.1f}\n",
          authors, authors / 3600, authors / rotation);
      const double total = t1.total - t0.total;
      auto pct = [&](double a, double b) { return 100 * (a - b) / total; };
      fmt::print(
          "  time: fluid forces {:.1f} %, density + EOS {:.1f} %, no-slip rows {:.1f} %, list + "
          "reorder {:.1f} %, bead terms + sweep {:.1f} %, rest (kick, drift, checks) {:.1f} %\n",
          pct(t1.forces, t0.forces), pct(t1.density, t0.density), pct(t1.no_slip, t0.no_slip),
          pct(t1.list, t0.list), pct(t1.beads, t0.beads),
          100 - pct(t1.forces, t0.forces) - pct(t1.density, t0.density) -
              pct(t1.no_slip, t0.no_slip) - pct(t1.list, t0.list) - pct(t1.beads, t0.beads));
    }
  return 0;
}
