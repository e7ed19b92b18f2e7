// The rotational friction of a straight chain of beads: the exact Stokes value (rigid
// multiblob, engine/reference/rigid_multiblob.hpp) against Eq. 25's C, for N = 2..N_max, and,
// with --sph, the SPH's own torque on the same chain held turning in a scenario's box
// (docs/validation.md, *Chain friction*). Eq. 27 balances Eq. 25's C against the
// magnetic torque, so C_exact / C_Eq25 is the factor by which a chain's true critical
// frequency sits below (above, if < 1) Eq. 27 in this respect.
//
//   chain_friction [--nmax 11] [--level 2] [--gap 0.005] [--box 20,8,20] [--csv]
//                  [--sph] [--scenario sph_fig3_0.4w] [--from 700] [--set KEY=VALUE ...]
//                  [--threads 0]
//
// --sph runs the scenario (a chain following the field) and reads its friction from the
// run itself: the hydrodynamic torque on the chain over its angular velocity (run_sph).
// A chain held in place with the velocities of a rigid rotation would not do: its beads'
// surfaces would push fluid at their front without moving (SPH is not quasi-static, and
// a turning frame has no Galilean shortcut); measured that way the torque read 0.64 of
// the multiblob value.
#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/scenario/scenario_loader.hpp"
#include "bench/bench_cli.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/reference/rigid_multiblob.hpp"
#include "engine/theory.hpp"

using namespace magchain;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --csv: N, the frictions / (pi eta a^3) (spins locked, free; Eq. 25) and their ratios,
// unbounded fluid only.
void print_csv(int nmax, int level, double gap) {
  const double d = 2 + gap;
  fmt::print("N,locked,free,eq25,locked_over_eq25,free_over_eq25\n");
  for (int N = 2; N <= nmax; ++N) {
    const Vec3s c = reference::straight_chain(N, d);
    const Eigen::MatrixXd R = reference::multiblob_resistance(c, 1, 1, level);
    const auto f = reference::turning_friction(R, c, Vec3::Zero(), Vec3(0, 1, 0));
    const double c25 = theory::chain_friction_eq25(N, 1, 1, d, true);
    fmt::print("{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", N, f.spin_locked / M_PI,
               f.free_spin / M_PI, c25 / M_PI, f.spin_locked / c25, f.free_spin / c25);
    std::fflush(stdout);
  }
}

void print_table(int nmax, int level, double gap, const Vec3& box) {
  const double d = 2 + gap;
  fmt::print("Rotational friction / (pi eta a^3) of N beads at spacing {:.4f} a about the normal "
             "through the centre; multiblob level {} ({} blobs per sphere)\n",
             d, level, reference::multiblob_shell(level).points.size());
  fmt::print("free spin: every bead torque-free (the chain's beads); locked: turning as one "
             "body; box {} x {} x {}: with the images (Stokesian dynamics)\n",
             box.x(), box.y(), box.z());
  fmt::print("{:>3} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12} {:>12} {:>7}\n", "N", "locked", "free",
             "box free", "Eq. 25", "Eq. 16", "free/Eq.25", "box/Eq.25", "wall s");
  for (int N = 2; N <= nmax; ++N) {
    const auto t0 = std::chrono::steady_clock::now();
    const Vec3s c = reference::straight_chain(N, d);
    const Eigen::MatrixXd R = reference::multiblob_resistance(c, 1, 1, level);
    const auto f = reference::turning_friction(R, c, Vec3::Zero(), Vec3(0, 1, 0));
    const bool fits = (N - 1) * d + 2 < box.x() - 2;  // the chain and its x images apart
    double boxed = 0;
    if (fits) {
      const Eigen::MatrixXd Rb = reference::with_periodic_images(R, c, 1, 1, box);
      boxed = reference::turning_friction(Rb, c, Vec3::Zero(), Vec3(0, 1, 0)).free_spin;
    }
    const double c25 = theory::chain_friction_eq25(N, 1, 1, d, true);
    const double c16 = theory::chain_friction_eq25(N, 1, 1, d, false);
    fmt::print("{:>3} {:>9.2f} {:>9.2f} {:>9} {:>9.2f} {:>9.2f} {:>12.4f} {:>12} {:>7.1f}\n", N,
               f.spin_locked / M_PI, f.free_spin / M_PI,
               fits ? fmt::format("{:.2f}", boxed / M_PI) : "-", c25 / M_PI, c16 / M_PI,
               f.free_spin / c25, fits ? fmt::format("{:.4f}", boxed / c25) : "-",
               seconds_since(t0));
  }
}

struct SphOptions {
  std::string scenario = "sph_fig3_0.4w";
  std::vector<std::string> overrides;
  double from = 700;
  int threads = 0, level = 2;
};

// Torque about `pivot` (along y) that the lubrication correction exerts on the beads:
// -(A (V.e) e + B (V - (V.e) e)) on bead i from each pair within the cut-off, V = V_i - V_j.
double lubrication_torque(const SphModel& m, const Vec3& pivot) {
  if (!m.params().lubrication.enabled) return 0;
  const auto& beads = m.beads();
  double t = 0;
  for (std::size_t i = 0; i < beads.size(); ++i)
    for (std::size_t j = i + 1; j < beads.size(); ++j) {
      const auto res = m.lubrication_resistance(static_cast<int>(i), static_cast<int>(j));
      if (res.normal == 0 && res.tangential == 0) continue;
      const Vec3 e = m.bead_separation(static_cast<int>(i), static_cast<int>(j)).normalized();
      const Vec3 V = beads[i].centre_velocity() - beads[j].centre_velocity();
      const Vec3 Vn = V.dot(e) * e;
      const Vec3 F = -(res.normal * Vn + res.tangential * (V - Vn));  // on i; -F on j
      t += (beads[i].centre() - pivot).cross(F).y() - (beads[j].centre() - pivot).cross(F).y();
    }
  return t;
}

// The scenario's chain run as it is (following the field below w_c): from `from` on, the
// SPH's torque on the chain about its centre (Eq. 29 summed over the beads) and the
// lubrication correction's, each over the chain's angular velocity (sum r x v / sum r^2
// over the beads, r from the chain's centre); against the multiblob value for the
// chain's shape at each report in the window, in the same box, the beads free to spin
// (as they are in the run).
int run_sph(const SphOptions& o) {
  std::vector<std::string> set = o.overrides;
  set.push_back(fmt::format("fluid.threads={}", o.threads));
  Params p = load_scenario(resolve_scenario_path(o.scenario), set).params;
  auto sim = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*sim);
  const auto& beads = m.beads();
  const std::size_t n = beads.size();
  const double eta = p.fluid.viscosity, a = p.beads.radius;
  const Vec3 box(p.box.lx, p.box.ly, p.box.lz);
  const double d = m.bead_separation(1, 0).norm();
  fmt::print("SPH: {} ({} beads at spacing {:.5f}, box {} x {} x {}, dx = {}, {} steps); "
             "torques averaged from t = {}\n",
             o.scenario, n, d, box.x(), box.y(), box.z(), p.fluid.dx, sim->setup().steps, o.from);
  fmt::print("{:>8} {:>12} {:>12} {:>12} {:>12} {:>14} {:>12}\n", "t", "chain w", "w/field w",
             "C_SPH/Eq.25", "C_lub/Eq.25", "multiblob/Eq.25", "SPH/multi");
  const double c25 = theory::chain_friction_eq25(static_cast<int>(n), eta, a, d / a, true);
  const auto t0 = std::chrono::steady_clock::now();
  // Sums over the window (from `from` on) and over the current report block.
  struct Sums {
    double sph = 0, lub = 0, w = 0;
    long count = 0;
  } window, block;
  double exact_sum = 0, locked_sum = 0, ratio_sum = 0;
  int exact_count = 0;
  const double report_every = 0.05 * sim->setup().t_end;
  double next_report = report_every;
  while (sim->state().step < sim->setup().steps) {
    sim->step();
    Vec3 pivot = Vec3::Zero();
    for (const auto& B : beads) pivot += B.centre();
    pivot /= static_cast<double>(n);
    double sph = 0, num = 0, den = 0;
    for (const auto& B : beads) {
      const Vec3 r = B.centre() - pivot;
      sph += (B.com - pivot).cross(B.hydro_force).y() + B.hydro_torque.y();
      num += r.cross(B.centre_velocity()).y();
      den += r.squaredNorm();
    }
    const double lub = lubrication_torque(m, pivot), w = num / den;
    if (sim->state().t >= o.from && window.count == 0) block = Sums{};  // blocks start at `from`
    for (Sums* s : {&block, &window}) {
      if (s == &window && sim->state().t < o.from) continue;
      s->sph += sph;
      s->lub += lub;
      s->w += w;
      ++s->count;
    }
    if (sim->state().t < next_report && sim->state().step < sim->setup().steps) continue;
    next_report += report_every;
    const double w_mean = block.w / static_cast<double>(block.count);
    const double c_sph = -block.sph / block.w / c25, c_lub = -block.lub / block.w / c25;
    std::string exact_text = "-", ratio_text = "-";
    if (sim->state().t >= o.from) {
      // The multiblob value for the chain's shape now, in the same box, spins free.
      Vec3s centres;
      for (const auto& B : beads) centres.push_back(B.centre() - pivot);
      const Eigen::MatrixXd R = reference::with_periodic_images(
          reference::multiblob_resistance(centres, a, eta, o.level), centres, a, eta, box);
      const auto f = reference::turning_friction(R, centres, Vec3::Zero(), Vec3(0, 1, 0));
      const double exact = f.free_spin / c25;
      exact_sum += exact;
      locked_sum += f.spin_locked / c25;
      ratio_sum += c_sph / exact;
      ++exact_count;
      exact_text = fmt::format("{:.4f}", exact);
      ratio_text = fmt::format("{:.4f}", c_sph / exact);
    }
    fmt::print("{:>8.1f} {:>12.4e} {:>12.4f} {:>12.4f} {:>12.4f} {:>14} {:>12}\n", sim->state().t,
               w_mean, std::abs(w_mean / sim->setup().omega), c_sph, c_lub, exact_text, ratio_text);
    std::fflush(stdout);
    block = Sums{};
  }
  if (window.count == 0 || exact_count == 0) {
    fmt::print(stderr, "chain_friction: the run ends before --from {}\n", o.from);
    return 2;
  }
  const double c_sph = -window.sph / window.w / c25, c_lub = -window.lub / window.w / c25;
  fmt::print("from t = {}: C_SPH = {:.4f} x Eq. 25, the lubrication correction {:.4f} x Eq. 25 "
             "(total {:.4f}); multiblob {:.4f} x Eq. 25 with the spins free, {:.4f} locked (mean "
             "over {} shapes), SPH / multiblob {:.4f} (mean of the blocks' ratios, spins free); "
             "{:.0f} s\n",
             o.from, c_sph, c_lub, c_sph + c_lub, exact_sum / exact_count,
             locked_sum / exact_count, exact_count, ratio_sum / exact_count, seconds_since(t0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rotational friction of a bead chain: exact Stokes (multiblob) against Eq. 25"};
  int nmax = 11, level = 2;
  double gap = 0.005;
  std::vector<double> box{20, 8, 20};
  bool sph = false, csv = false;
  SphOptions o;
  app.add_option("--nmax", nmax, "largest chain of the table")->check(CLI::Range(2, 30));
  app.add_option("--level", level, "icosphere level: 1..3 = 42, 162, 642 blobs per sphere")
      ->check(CLI::Range(1, 3));
  app.add_option("--gap", gap, "surface gap between neighbours, in radii")
      ->check(CLI::Range(1e-4, 10.0));
  bench::add_list(app, "--box", box, "periodic box of the table's image column", bench::kLength)
      ->expected(3);
  app.add_flag("--csv", csv, "the unbounded-fluid table as CSV (no box column, no --sph)");
  app.add_flag("--sph", sph, "also measure the SPH chain's friction in the scenario's run");
  app.add_option("--scenario", o.scenario, "SPH scenario (name or path)");
  app.add_option("--set", o.overrides, "scenario override KEY=VALUE (repeatable)");
  app.add_option("--from", o.from, "SPH torques averaged from this time on")
      ->check(bench::kNonNegative);
  app.add_option("--threads", o.threads, "OpenMP threads of the SPH run; 0 = all cores")
      ->check(CLI::Range(0, 1024));
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  o.level = level;
  try {
    if (csv) {
      print_csv(nmax, level, gap);
      return 0;
    }
    print_table(nmax, level, gap, Vec3(box[0], box[1], box[2]));
    if (sph) return run_sph(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "chain_friction: {}\n", e.what());
    return 1;
  }
  return 0;
}
