// `magchain sweep SCENARIO --n 4..11 [--csv]`: the simulated critical frequency w_c(N)
// by bisection on omega (engine/critical_frequency.hpp). Bead counts run in parallel
// on worker threads; each bisection is serial, so results do not depend on the
// thread count.
#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/report/frequency_charts.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/critical_frequency.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

namespace magchain {

namespace {
bool parse_range(const std::string& text, int& lo, int& hi) {
  try {
    const auto dots = text.find("..");
    std::size_t used = 0;
    if (dots == std::string::npos) {
      lo = hi = std::stoi(text, &used);
      return used == text.size();
    }
    lo = std::stoi(text.substr(0, dots), &used);
    if (used != dots) return false;
    const std::string rest = text.substr(dots + 2);
    hi = std::stoi(rest, &used);
    return used == rest.size();
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

int cmd_sweep(const SweepOptions& o) {
  int n_lo = 0, n_hi = 0;
  if (!parse_range(o.n_range, n_lo, n_hi) || n_lo < 2 || n_hi < n_lo || n_hi > 1000) {
    fmt::print(stderr, "error: --n {}: expected A..B with 2 <= A <= B <= 1000\n", o.n_range);
    return kExitBadInput;
  }
  if (!(o.lo < o.hi)) {
    fmt::print(stderr, "error: --lo {} must be below --hi {}\n", o.lo, o.hi);
    return kExitBadInput;
  }
  if (!o.plot.empty()) {
    if (const std::string problem = chart_request_problem(o.plot, o.plot_size); !problem.empty()) {
      fmt::print(stderr, "error: {}\n", problem);
      return kExitBadInput;
    }
  }
  Scenario sc;
  try {
    sc = load_scenario(resolve_scenario_path(o.scenario), o.overrides);
    Params probe = sc.params;
    probe.beads.count = n_lo;
    probe.field.omega_is_ratio = true;
    probe.field.omega_ratio = 1;
    resolve_run(probe);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", m);
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}: {}\n", sc.source, e.what());
    return kExitBadInput;
  }

  CriticalSweepOptions opt;
  opt.lo = o.lo;
  opt.hi = o.hi;
  opt.tolerance = o.tolerance;
  opt.rotations = o.rotations;
  // A trial of an SPH sweep can run for many minutes: each one is reported on stderr as
  // it ends (stdout keeps only the table or the CSV).
  std::mutex report;
  const auto start = std::chrono::steady_clock::now();
  opt.on_trial = [&](const SweepTrial& t) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::lock_guard<std::mutex> lock(report);
    fmt::print(stderr, "sweep: N = {}, trial {}: omega/w_c(Eq. 27) = {:.6f} {} ({:.1f} s)\n",
               t.N, t.trial, t.ratio, t.broke ? "breaks" : "follows", s);
    std::fflush(stderr);
  };
  std::vector<int> ns;
  for (int n = n_lo; n <= n_hi; ++n) ns.push_back(n);
  std::vector<CriticalSweepResult> results(ns.size());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = std::min<unsigned>(o.threads > 0 ? static_cast<unsigned>(o.threads) : cores,
                                              static_cast<unsigned>(ns.size()));
  if (!o.csv)
    fmt::print("Sweep of {}: bisection on omega/w_c(Eq. 27) from [{}, {}] to a relative width of "
               "{}; a trial breaks when a bond gap reaches {} x the equilibrium gap within {} "
               "field rotations from the straight chain; {} threads\n",
               sc.source, o.lo, o.hi, o.tolerance, sc.params.diagnostics.breakup_factor,
               o.rotations, threads);
  // Larger N run longest: hand them out first.
  std::atomic<int> next{static_cast<int>(ns.size()) - 1};
  auto worker = [&] {
    for (int i = next--; i >= 0; i = next--) results[i] = find_critical_frequency(sc.params, ns[i], opt);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  int failures = 0;
  if (o.csv) fmt::print("N,wc_sim,wc_eq27,ratio,ratio_lo,ratio_hi,trials\n");
  else fmt::print("{:>4} {:>12} {:>12} {:>8} {:>17} {:>6}\n", "N", "wc_sim", "wc_eq27", "ratio", "bracket", "trials");
  for (const auto& r : results) {
    if (!r.error.empty()) {
      ++failures;
      fmt::print(stderr, "error: N = {}: {}\n", r.N, r.error);
    }
    const double ratio = r.omega_c_sim / r.omega_c_eq27;
    if (o.csv)
      fmt::print("{},{:.8g},{:.8g},{:.6f},{:.6f},{:.6f},{}\n", r.N, r.omega_c_sim, r.omega_c_eq27,
                 ratio, r.lo, r.hi, r.trials);
    else
      fmt::print("{:>4} {:>12.5e} {:>12.5e} {:>8.4f}  [{:.4f}, {:.4f}] {:>6}\n", r.N, r.omega_c_sim,
                 r.omega_c_eq27, ratio, r.lo, r.hi, r.trials);
  }
  if (!o.plot.empty()) {
    const std::string subtitle = fmt::format("{}, {} model", sc.params.name, sc.params.fluid.model);
    std::fflush(stdout);  // the table first
    try {
      write_chart(sweep_chart(results, subtitle), o.plot_size, o.plot);
      fmt::print(stderr, "plot: {} ({})\n", o.plot, o.plot_size);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --plot {}: {}\n", o.plot, e.what());
      return kExitFailure;
    }
  }
  return failures ? kExitFailure : kExitOk;
}

}  // namespace magchain
