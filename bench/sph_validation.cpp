// The table of errors of the SPH viscous flows against their analytic solutions, as dx
// decreases, for the paper's h = dx and for h = 1.5 dx (issue 3):
//   Kolmogorov flow: amplitude of u_x against F/(nu k^2) after 3 decay times from the
//   steady profile; Taylor-Green (2D) vortex: amplitude after one decay time against
//   U exp(-2 nu k^2 t). One wavelength of 12 a, eta0 = 0.2, rho0 = 1, cs = 2, U = 0.05.
// --viscous-operator paper,espanol_revenga,morris gives the table of each
// (fluid.viscous_operator, docs/viscous-operators.md).
//   ./build/bench/sph_validation [--dx 0.5,0.3333333333333333,0.25] [--h-over-dx 1,1.5]
//                                [--viscous-operator paper,espanol_revenga,morris]
#include <fmt/core.h>

#include <chrono>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "engine/models/sph_model.hpp"
#include "tests/support/sph_checks.hpp"

using namespace magchain;

int main(int argc, char** argv) {
  std::vector<double> dxs = {0.5, 1.0 / 3.0, 0.25}, ratios = {1.0, 1.5};
  std::vector<std::string> ops = {"paper"};
  CLI::App app{"Viscous SPH flows against their analytic solutions: errors against dx"};
  bench::add_list(app, "--dx", dxs, "lattice spacings", CLI::Range(0.05, 2.0));
  bench::add_list(app, "--h-over-dx", ratios, "kernel h / dx", CLI::Range(0.5, 4.0));
  app.add_option("--viscous-operator", ops, "fluid.viscous_operator values")
      ->delimiter(',')
      ->check(CLI::IsMember({"paper", "espanol_revenga", "morris"}));
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  fmt::print("{:>16} {:>8} {:>5} {:>16} {:>16} {:>9}\n", "operator", "dx", "h/dx", "Kolmogorov err",
             "TaylorGreen err", "seconds");
  for (const std::string& op : ops)
    for (double ratio : ratios)
      for (double dx : dxs) {
        const auto t0 = std::chrono::steady_clock::now();
        const double ek = test::kolmogorov_error(dx, ratio, 12, op),
                     et = test::taylor_green_error(dx, ratio, 12, op);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("{:>16} {:>8.4f} {:>5.1f} {:>+15.3f}% {:>+15.3f}% {:>9.1f}\n", op, dx, ratio,
                   100 * ek, 100 * et, s);
        std::fflush(stdout);
      }
  return 0;
}
