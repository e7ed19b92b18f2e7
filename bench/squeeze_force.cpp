// The squeeze force of two SPH spheres approaching each other, over placements of the
// pair on the lattice and lubrication cut-offs: the SPH force plus the correction over
// the exact force in the same periodic box, at each probe gap (tests/support/
// bead_hydrodynamics.hpp does the measuring; the test asserts on its first placement).
// The table of the README's "Hydrodynamics against exact results".
//
//   squeeze_force [--dx-over-a 3] [--box 10,7,7] [--cutoffs 0.125] [--x-steps 4]
//                 [--stiffness-max <default>] [--curvature] [--threads 0] [--runs]
//
// The placements: the pair's centre is shifted along x by k dx/x-steps (k = 0 ..
// x-steps - 1, a lattice period) and across by four fixed offsets, the test's first.
// Shifts s and dx - s are mirror images of each other (the two spheres swap places on
// the lattice), so they give the same forces: the 16 default runs hold 12 distinct
// placements, and the mean is that of a uniform sampling of the period.
#include "tests/support/bead_hydrodynamics.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"

using namespace magchain;

int main(int argc, char** argv) {
  CLI::App app{"Squeeze force of two approaching SPH spheres against the exact one in the box"};
  int n = 3, x_steps = 4, threads = 0;
  std::vector<double> box{10, 7, 7}, cutoffs{0.125};
  bool runs = false, curvature = false;
  double stiffness_max = Params().fluid.no_slip_stiffness_max;
  app.add_option("--dx-over-a", n, "a/dx")->check(CLI::Range(2, 8));
  bench::add_list(app, "--box", box, "box sides in radii", bench::kNonNegative)->expected(3);
  bench::add_list(app, "--cutoffs", cutoffs, "lubrication.sph_cutoff values", bench::kNonNegative);
  app.add_option("--x-steps", x_steps, "shifts along x per lattice spacing")->check(CLI::Range(1, 16));
  app.add_option("--threads", threads, "OpenMP threads; 0 = all cores")->check(CLI::Range(0, 1024));
  app.add_option("--stiffness-max", stiffness_max,
                 "fluid.no_slip_stiffness_max (the no-slip stability limiter; 0 = off)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_flag("--curvature", curvature, "fluid.no_slip_curvature = true (the second-order term)");
  app.add_flag("--runs", runs, "print every run's ratios, not only the summary");
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  const double dx = 1.0 / n;
  const std::vector<double> gaps{1.0, 0.7, 0.5, 0.4, 0.3, 0.25, 0.2, 0.15, 0.1, 0.05, 0.02, 0.01};
  const Vec3 across[] = {{0, 0.013, 0.021}, {0, 0.1, 0.05}, {0, 0.167, 0.167}, {0, 0.07, 0.12}};
  const Vec3 L(box[0], box[1], box[2]);
  fmt::print("dx = a/{}, box {} x {} x {}, no-slip limiter {}, curvature term {}; (SPH + "
             "correction) / exact force in the box\n", n, box[0], box[1], box[2], stiffness_max,
             curvature ? "on" : "off");
  for (double cut : cutoffs) {
    std::vector<std::vector<double>> ratio(gaps.size());
    int failed = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Vec3& c : across)
      for (int k = 0; k < x_steps; ++k) {
        const Vec3 offset = c + Vec3(k * dx / x_steps, 0, 0);
        std::vector<scenes::SqueezeProbe> got;
        try {
          got = scenes::squeeze_probes(dx, L, offset, gaps, threads,
                                       [cut, stiffness_max, curvature](Params& p) {
                                         p.lubrication.sph_cutoff = cut;
                                         p.fluid.no_slip_stiffness_max = stiffness_max;
                                         p.fluid.no_slip_curvature = curvature;
                                       });
        } catch (const std::exception& e) {  // an unstable run: reported, left out
          fmt::print("cut-off {} offset ({:.3f}, {:.3f}, {:.3f}): {}\n", cut, offset.x(),
                     offset.y(), offset.z(), e.what());
          ++failed;
          continue;
        }
        if (runs) {
          fmt::print("cut-off {} offset ({:.3f}, {:.3f}, {:.3f}):", cut, offset.x(), offset.y(),
                     offset.z());
          for (const auto& q : got) fmt::print(" {:.3f}", q.ratio());
          fmt::print("\n");
        }
        for (std::size_t g = 0; g < got.size(); ++g) ratio[g].push_back(got[g].ratio());
        std::fflush(stdout);
      }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("cut-off {} a: {} runs, {} unstable, {:.0f} s\n", cut, ratio[0].size(), failed, wall);
    fmt::print("{:>6} {:>7} {:>7} {:>7} {:>7}\n", "gap/a", "mean", "median", "min", "max");
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      auto v = ratio[g];
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      double sum = 0;
      for (double r : v) sum += r;
      fmt::print("{:>6.2f} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f}\n", gaps[g], sum / static_cast<double>(v.size()),
                 v[v.size() / 2], v.front(), v.back());
    }
  }
  return 0;
}
