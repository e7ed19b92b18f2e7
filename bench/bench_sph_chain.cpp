// SPH chain benchmark (issue 4): the N = 7 chain at 1.6 w_c (Eq. 27) with the paper's
// Sec. IV parameters in a 32 x 16 x 32 box at dx = a/2 (131 k particles), dt from the
// paper's rule (0.25 h/cs). Times --steps steps after 10 warm-up steps and prints
// particle-steps per second, the wall time of one field rotation extrapolated from the
// measured step rate, what the authors' code would need at its measured 130 k
// particle-steps/s (SPEC 1.6), and where the time goes (phases of SphModel::timings()).
//   ./build/bench/bench_sph_chain [--steps 300] [--threads 1,2] [--box 32,16,32] [--dx 0.5]
//                                 [--skin S (in dx; default: the model's)]
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "engine/models/sph_model.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;

namespace {

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
  return v;
}

Params chain_case(const std::vector<double>& box, double dx, int threads) {
  return scenes::sph_chain(box[0], box[1], box[2], dx, threads);
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 300;
  std::vector<double> threads = {1, 2}, box = {32, 16, 32};
  double dx = 0.5, skin = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--steps") steps = std::stoi(v);
    else if (a == "--threads") threads = parse_list(v);
    else if (a == "--box") box = parse_list(v);
    else if (a == "--dx") dx = std::stod(v);
    else if (a == "--skin") skin = std::stod(v);
    else {
      fmt::print(stderr, "unknown option {}\n", a);
      return 2;
    }
  }
  for (double th : threads) {
    Params p = chain_case(box, dx, static_cast<int>(th));
    if (skin >= 0) p.fluid.skin = skin;
    auto sim = make_simulation(p);
    auto& m = dynamic_cast<SphModel&>(*sim);
    const std::int64_t per_rotation = sim->setup().steps;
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
    fmt::print("N = 7 chain, 1.6 w_c, box {}x{}x{}, dx = {}: {} particles ({} beads of {}), {} no-slip rows, dt = {:.4g}, {} steps per rotation, skin {} dx, {} list builds in the timed steps\n",
               box[0], box[1], box[2], dx, n, m.beads().size(), m.beads()[0].members.size(),
               m.no_slip_row_count(), sim->setup().dt, per_rotation, p.fluid.skin,
               m.list_builds() - builds0);
    fmt::print("  {} threads: {:.1f} steps/s, {:.3f} M particle-steps/s; one rotation: {:.0f} s ({:.1f} min, extrapolated from {} steps)\n",
               th, rate, rate * n / 1e6, rotation, rotation / 60, steps);
    const double authors = static_cast<double>(per_rotation) * n / 130e3;
    fmt::print("  the authors' code at 130 k particle-steps/s: {:.0f} s ({:.1f} h); ratio {:.1f}\n",
               authors, authors / 3600, authors / rotation);
    const double total = t1.total - t0.total;
    auto pct = [&](double a, double b) { return 100 * (a - b) / total; };
    fmt::print("  time: fluid forces {:.1f} %, density + EOS {:.1f} %, no-slip rows {:.1f} %, list + reorder {:.1f} %, bead terms + sweep {:.1f} %, rest (kick, drift, checks) {:.1f} %\n",
               pct(t1.forces, t0.forces), pct(t1.density, t0.density),
               pct(t1.no_slip, t0.no_slip), pct(t1.list, t0.list), pct(t1.beads, t0.beads),
               100 - pct(t1.forces, t0.forces) - pct(t1.density, t0.density) -
                   pct(t1.no_slip, t0.no_slip) - pct(t1.list, t0.list) -
                   pct(t1.beads, t0.beads));
  }
  return 0;
}
