// The drag and torque of one SPH bead against the exact values, over resolutions and
// placements of the sphere on the lattice: the drag and torque table of docs/validation.md
// (tests/support/bead_hydrodynamics.hpp does the measuring; the tests assert on a subset
// of it).
//
//   bead_hydrodynamics [--dx-over-a 2,3,4] [--placements generic,cell,site,face,quarter]
//                      [--rule default|curvature|authors] [--drag-window 100,300]
//                      [--torque-window 78.54,157.08] [--box 8] [--threads 0]
//                      [--min-distance D] [--only drag|torque] [--flow 1,1.2,1.4,1.7,2,2.5]
//                      [--stream U] [--bead-particles lattice|shells|cell_pattern|quarter_pattern]
//
// --flow: the turning sphere's flow fitted to a rotlet in shells between the given radii
// (tests/support/bead_hydrodynamics.hpp, turning_sphere_loads), printed below each torque:
// whether the fluid itself turns as much as the torque read-out says.
// --stream U: the turning sphere with the fluid driven past it at U along x (as in the
// drag's set-up), so that fresh fluid particles pass its surface; in Stokes flow the
// torque does not change.
//
// The torque's default window is the second quarter turn of the sphere (why:
// tests/support/bead_hydrodynamics.hpp, quarter_turn_window).
#include "tests/support/bead_hydrodynamics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "engine/param_schema.hpp"

using namespace magchain;

int main(int argc, char** argv) {
  CLI::App app{"Drag and torque of one SPH bead against Hasimoto and 8 pi eta a^3 Omega"};
  std::vector<int> resolutions{2, 3, 4};
  std::vector<std::string> placements{"generic", "cell", "site"};
  std::string rule = "default";
  const scenes::LoadWindow quarter = scenes::quarter_turn_window();
  std::vector<double> drag_window{100, 300}, torque_window{quarter.from, quarter.to};
  double box = 8, min_distance = -1;
  int threads = 0;
  std::string only;
  std::vector<double> flow_edges;
  double stream = 0;
  std::string bead_particles = Params().fluid.bead_particles;
  std::string viscous_operator = Params().fluid.viscous_operator;
  bench::add_list(app, "--dx-over-a", resolutions, "a/dx of each run", bench::kCount);
  bench::add_list(
      app, "--placements", placements,
      "sphere centre: generic (the tests'), cell (the centre of a lattice cell), "
      "site (on a lattice site), face (the centre of a cell's face), quarter (dx/4 along each "
      "axis from a cell's centre)",
      CLI::IsMember({"generic", "cell", "site", "face", "quarter"}));
  app.add_option("--rule", rule,
                 "no-slip rule: default (this program's, with the curvature term), linear "
                 "(the default without it: fluid.no_slip_curvature = false) or authors "
                 "(docs/physics.md, *The authors' code*)")
      ->check(CLI::IsMember({"default", "linear", "authors"}));
  bench::add_list(app, "--drag-window", drag_window, "drag averaged over t in [from, to]",
                  bench::kNonNegative)
      ->expected(2);
  bench::add_list(app, "--torque-window", torque_window, "torque averaged over t in [from, to]",
                  bench::kNonNegative)
      ->expected(2);
  app.add_option("--box", box, "side of the periodic cube, in radii")->check(CLI::Range(4.0, 40.0));
  app.add_option("--threads", threads, "OpenMP threads; 0 = all cores")->check(CLI::Range(0, 1024));
  app.add_option("--min-distance", min_distance,
                 "fluid.no_slip_min_distance (the bound of d_f, in dx) instead of the rule's")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--only", only, "measure only the drag or only the torque")
      ->check(CLI::IsMember({"drag", "torque"}));
  bench::add_list(app, "--flow", flow_edges,
                  "shell radii (in a, ascending) for the rotlet fit of the turning sphere's flow",
                  bench::kNonNegative);
  app.add_option("--stream", stream,
                 "drive the fluid past the turning sphere at this speed along x (torque only)")
      ->check(CLI::Range(0.0, 0.1));
  app.add_option("--bead-particles", bead_particles,
                 "fluid.bead_particles (the bead's construction)")
      ->check(CLI::IsMember(find_param("fluid.bead_particles")->choices));
  app.add_option("--viscous-operator", viscous_operator, "fluid.viscous_operator (Eq. 28's term)")
      ->check(CLI::IsMember(find_param("fluid.viscous_operator")->choices));
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  if (drag_window[0] >= drag_window[1] || torque_window[0] >= torque_window[1]) {
    fmt::print(stderr, "--drag-window, --torque-window: from must be below to\n");
    return 2;
  }
  if (flow_edges.size() == 1 || !std::is_sorted(flow_edges.begin(), flow_edges.end()) ||
      std::adjacent_find(flow_edges.begin(), flow_edges.end()) != flow_edges.end()) {
    fmt::print(stderr, "--flow: give at least two shell radii, strictly ascending\n");
    return 2;
  }
  scenes::ParamsEdit edit;
  if (rule == "authors") {
    edit = [](Params& p) {
      p.fluid.no_slip_reference = "surface";
      p.fluid.no_slip_curvature = false;
      p.fluid.no_slip_min_distance = 0;
      p.fluid.no_slip_beta_max = 1.5;
    };
  }
  if (rule == "linear") edit = [](Params& p) { p.fluid.no_slip_curvature = false; };
  if (min_distance >= 0) {
    edit = [rule_edit = edit, min_distance](Params& p) {
      if (rule_edit) rule_edit(p);
      p.fluid.no_slip_min_distance = min_distance;
    };
  }
  edit = [rule_edit = edit, bead_particles, viscous_operator](Params& p) {
    if (rule_edit) rule_edit(p);
    p.fluid.bead_particles = bead_particles;
    p.fluid.viscous_operator = viscous_operator;
  };
  fmt::print(
      "box {}^3, phi = {:.5f}, rule {}{}, bead particles {}, viscous operator {}; drag averaged "
      "over t = {:g}-{:g}, torque over {:g}-{:g}\n",
      box, 4.0 / 3.0 * M_PI / (box * box * box), rule,
      min_distance >= 0 ? fmt::format(", d_min {:g} dx", min_distance) : "", bead_particles,
      viscous_operator,
      drag_window[0], drag_window[1], torque_window[0], torque_window[1]);
  fmt::print("{:>6} {:>9} {:>10} {:>10} {:>9}\n", "a/dx", "placement", "drag/K", "torque",
             "wall s");
  try {
    for (int n : resolutions) {
      const double dx = 1.0 / n;
      for (const auto& name : placements) {
        Vec3 c = scenes::kGenericPlacement;
        if (name == "cell") c = Vec3(0, 0, 0);
        if (name == "site") c = Vec3(dx, dx, dx) / 2;
        if (name == "face") c = Vec3(dx / 2, 0, 0);
        if (name == "quarter") c = Vec3(dx, dx, dx) / 4;
        const auto t0 = std::chrono::steady_clock::now();
        std::string drag = "-", torque = "-";
        if (only != "torque")
          drag = fmt::format(
              "{:.4f}", scenes::drag_over_hasimoto(dx, box, {drag_window[0], drag_window[1]}, c,
                                                   threads, edit));
        std::vector<scenes::RotletShell> shells;
        if (only != "drag") {
          scenes::ParamsEdit torque_edit = edit;
          if (stream > 0)
            torque_edit = [&edit, stream, box](Params& p) {
              if (edit) edit(p);
              scenes::drive_fluid_past_sphere(p, stream, box, p.fluid.viscosity);
            };
          const auto loads = scenes::turning_sphere_loads(
              dx, box, {torque_window[0], torque_window[1]}, c, threads, torque_edit, flow_edges);
          torque = fmt::format("{:.4f}", loads.torque);
          shells = loads.shells;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("{:>6} {:>9} {:>10} {:>10} {:>9.1f}\n", n, name, drag, torque, wall);
        if (!shells.empty()) {
          fmt::print("{:>17}", "rotlet A/W a^3:");
          for (const auto& sh : shells)
            fmt::print("  [{:g}, {:g}) {:.4f}", sh.r0, sh.r1, sh.amplitude);
          fmt::print("\n");
        }
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {  // a set-up the engine refuses, or an unstable run
    fmt::print(stderr, "bead_hydrodynamics: {}\n", e.what());
    return 1;
  }
  return 0;
}
