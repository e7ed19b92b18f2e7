// The squeeze force of two SPH spheres approaching each other, over placements of the
// pair on the lattice and lubrication cut-offs: the SPH force plus the correction over
// the exact force in the same periodic box, at each probe gap (tests/support/
// bead_hydrodynamics.hpp does the measuring; the tests assert on the medians).
// The squeeze force table of docs/validation.md.
//
//   squeeze_force [--dx-over-a 3] [--box 10,7,7] [--cutoffs <default for dx>] [--x-steps 4]
//                 [--stiffness-max <default>] [--curvature] [--threads 0] [--runs]
//                 [--bead-particles lattice|shells|cell_pattern|quarter_pattern]
//
// The placements are scenes::squeeze_placements' (tests/support/bead_hydrodynamics.hpp).
// It prints, for each cut-off, the mean, median, lowest and highest ratio at each gap
// and, last, each cut-off's worst median error: the figure lubrication.sph_cutoff's
// default (default_sph_cutoff, engine/param_schema.hpp) was fitted by.
#include "tests/support/bead_hydrodynamics.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_cli.hpp"
#include "engine/param_schema.hpp"

using namespace magchain;

int main(int argc, char** argv) {
  CLI::App app{"Squeeze force of two approaching SPH spheres against the exact one in the box"};
  int n = 3, x_steps = 4, threads = 0;
  std::vector<double> box{10, 7, 7}, cutoffs;
  bool runs = false, curvature = Params().fluid.no_slip_curvature;
  std::string bead_particles = Params().fluid.bead_particles;
  double stiffness_max = Params().fluid.no_slip_stiffness_max;
  app.add_option("--dx-over-a", n, "a/dx")->check(CLI::Range(2, 8));
  bench::add_list(app, "--box", box, "box sides in radii", bench::kNonNegative)->expected(3);
  bench::add_list(app, "--cutoffs", cutoffs,
                 "lubrication.sph_cutoff values (default: the default one for this dx; 0 = no correction)",
                 bench::kNonNegative);
  app.add_option("--x-steps", x_steps, "shifts along x per lattice spacing")->check(CLI::Range(1, 16));
  app.add_option("--threads", threads, "OpenMP threads; 0 = all cores")->check(CLI::Range(0, 1024));
  app.add_option("--stiffness-max", stiffness_max,
                 "fluid.no_slip_stiffness_max (the no-slip stability limiter; 0 = off)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_flag("--curvature,!--linear", curvature,
               "fluid.no_slip_curvature: the second-order term (the default) or the linear rule");
  app.add_option("--bead-particles", bead_particles,
                 "fluid.bead_particles (the beads' construction)")
      ->check(CLI::IsMember(find_param("fluid.bead_particles")->choices));
  app.add_flag("--runs", runs, "print every run's ratios, not only the summary");
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  const double dx = 1.0 / n;
  const auto& gaps = scenes::squeeze_gaps();
  const Vec3 L(box[0], box[1], box[2]);
  if (cutoffs.empty()) cutoffs.push_back(default_sph_cutoff(dx, 1.0));
  fmt::print(
      "dx = a/{}, box {} x {} x {}, no-slip limiter {}, curvature term {}, bead "
      "particles {}; (SPH + correction) / exact force in the box\n",
      n, box[0], box[1], box[2], stiffness_max, curvature ? "on" : "off", bead_particles);
  // The beads' motion is prescribed, so the correction does not act back on the SPH
  // force: the runs are made once and every cut-off is evaluated on them.
  const auto t0 = std::chrono::steady_clock::now();
  const scenes::SqueezePlacements got = scenes::squeeze_placements(
      dx, L, x_steps, threads, [stiffness_max, curvature, bead_particles](Params& p) {
        p.fluid.no_slip_stiffness_max = stiffness_max;
        p.fluid.no_slip_curvature = curvature;
        p.fluid.bead_particles = bead_particles;
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& f : got.failures) fmt::print("{}\n", f);
  fmt::print("{} runs, {} unstable, {:.0f} s\n", got.runs.size(), got.failures.size(), wall);
  if (got.runs.empty()) return 1;
  std::vector<std::pair<double, double>> worst;  // cut-off, worst |median - 1|
  for (double cut : cutoffs) {
    if (runs)
      for (std::size_t r = 0; r < got.runs.size(); ++r) {
        fmt::print("cut-off {} offset ({:.3f}, {:.3f}, {:.3f}):", cut, got.offsets[r].x(),
                   got.offsets[r].y(), got.offsets[r].z());
        for (const auto& q : got.runs[r]) fmt::print(" {:.3f}", q.ratio_with_cutoff(cut));
        fmt::print("\n");
      }
    fmt::print("cut-off {} a = {:.3f} dx\n", cut, cut / dx);
    fmt::print("{:>6} {:>7} {:>7} {:>7} {:>7}\n", "gap/a", "mean", "median", "min", "max");
    double w = 0;
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      const std::vector<double> v = got.sorted_ratios(g, cut);
      const double median = scenes::SqueezePlacements::median_of_sorted(v);
      double sum = 0;
      for (double r : v) sum += r;
      w = std::max(w, std::abs(median - 1));
      fmt::print("{:>6.2f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f}\n", gaps[g],
                 sum / static_cast<double>(v.size()), median, v.front(), v.back());
    }
    worst.emplace_back(cut, w);
  }
  fmt::print("worst |median - 1| over the gaps 1-0.01 a:");
  for (const auto& [cut, w] : worst) fmt::print("  {} a: {:.3f}", cut, w);
  fmt::print("\n");
  return 0;
}
