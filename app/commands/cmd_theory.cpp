// `magchain theory [SCENARIO] [--set k=v]... [--csv]`: w_c(N) of every model at the
// scenario's parameters (Eqs. 21, 27, 33-37), at the equilibrium gap of the scenario's
// repulsion and dipole strength.
#include <fmt/core.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "app/commands/commands.hpp"
#include "app/report/frequency_charts.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/io/output_file.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"
#include "engine/theory.hpp"
#include "engine/units.hpp"

namespace magchain {

namespace {

// --ode FILE: Eq. 24 (lubrication friction of Eq. 25), overdamped, from the chain along
// the field, as CSV; a line on stderr. Returns the exit code.
int write_ode(const TheoryOptions& o, const Params& p, const RunSetup& s, double dbar) {
  const double a = p.beads.radius;
  theory::ChainOdeParams op;
  op.N = p.beads.count;
  op.F0 = p.magnetic.F0;
  op.eta = p.fluid.viscosity;
  op.a = a;
  op.dbar = dbar;
  op.omega = s.omega;
  op.phase = p.field.phase;
  const double period = s.omega > 0 ? 2 * M_PI / s.omega : s.t_end;
  const auto samples = theory::integrate_chain_ode(op, s.t_end, period / 2000, 10);
  std::FILE* f = nullptr;
  try {  // (a FIFO, socket, device or folder there is refused by name)
    f = open_output_file(o.ode, OutputMode::Truncate);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: --ode {}\n", e.what());
    return kExitBadInput;
  }
  bool written = true;
  try {
    fmt::print(f, "t,psi,chi,lag\n");
    for (const auto& x : samples)
      fmt::print(f, "{:.10g},{:.10g},{:.10g},{:.10g}\n", x.t, x.psi, x.chi, x.lag);
  } catch (const std::system_error&) {
    written = false;
  }
  written = std::fflush(f) == 0 && !std::ferror(f) && written;
  if (std::fclose(f) != 0 || !written) {
    fmt::print(stderr, "error: --ode {}: cannot write: {}\n", o.ode, std::strerror(errno));
    return kExitFailure;
  }
  const double lag = samples.back().lag;
  fmt::print(stderr,
             "Eq. 24 for N = {} at omega = {:.6g} ({:.3g} w_c): lag at t = {:.6g} is {:.4f} rad "
             "(Eq. 20 steady lag: {:.4f} rad); {} rows in {}\n",
             op.N, s.omega, s.omega / s.omega_c_eq27, s.t_end, lag,
             theory::steady_phase_lag(s.omega, s.omega_c_eq27), samples.size(), o.ode);
  return kExitOk;
}

// The table of w_c(N) of every model, with the parameters it is for.
void print_table(const std::vector<theory::CriticalFrequencies>& rows, const Scenario& sc,
                 const RunSetup& s, double dbar) {
  const Params& p = sc.params;
  const double a = p.beads.radius;
  fmt::print("Critical frequencies w_c(N) for {} (dimensionless angular frequencies)\n", sc.source);
  fmt::print("  F0 = {:g}, eta = {:g}, a = {:g}; repulsion F = {:g}, 1/tau = {:g}{}\n",
             p.magnetic.F0, p.fluid.viscosity, a, p.repulsion.F, p.repulsion.range,
             p.repulsion.shifted ? " (shifted)" : "");
  fmt::print("  equilibrium gap s = {:.6g} a (repulsion = aligned-pair attraction), d/a = {:.8g}\n",
             s.equilibrium_gap, dbar);
  if (dbar >= 3)
    fmt::print(
        "  the gap is a or more: Eq. 27's lubrication term (near contact, Eqs. 22-25) is "
        "zero there, so Eq. 27 equals Eq. 21\n");
  fmt::print("  mu0 M^2/eta = 3 F0/(4 pi a^2 eta) = {:.6g}\n\n",
             theory::mu0M2_from_F0(p.magnetic.F0, a) / p.fluid.viscosity);
  fmt::print("{:>4} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n", "N", "Eq.21 drag", "Eq.27/37 lub",
             "Eq.33 Franke", "Eq.34 Gao", "Eq.35 Petous", "Eq.36 d=2a");
  for (const auto& r : rows)
    fmt::print("{:>4} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e}\n", r.N, r.eq21,
               r.eq27, r.eq33, r.eq34, r.eq35, r.eq36);
}

// The same in physical units (Hz), when the scenario gives them ([units]).
void print_physical(const std::vector<theory::CriticalFrequencies>& rows, const Params& p) {
  const units::Physical phys{p.units.B0, p.units.a, p.units.chi, p.units.f, p.units.eta};
  const auto c = units::convert(phys, p.magnetic.F0, p.fluid.viscosity);
  fmt::print(
      "\nPhysical units: B0 = {:g} T, a = {:g} m, chi = {:g} (chi_p = {:.6g}), f = {:g}, "
      "eta = {:g} Pa s\n",
      p.units.B0, p.units.a, p.units.chi, units::effective_susceptibility(p.units.chi), p.units.f,
      p.units.eta);
  fmt::print("  F0 = {:.6g} N, M = {:.6g} A/m, one time unit = {:.6g} s\n", c.F0_N, c.M,
             c.time_unit_s);
  fmt::print("{:>4} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}   [Hz]\n", "N", "Eq.21", "Eq.27",
             "Eq.33", "Eq.34", "Eq.35", "Eq.36");
  for (const auto& r : rows)
    fmt::print("{:>4} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>12.5g}\n", r.N,
               units::to_hz(r.eq21, c), units::to_hz(r.eq27, c), units::to_hz(r.eq33, c),
               units::to_hz(r.eq34, c), units::to_hz(r.eq35, c), units::to_hz(r.eq36, c));
}

}  // namespace

int cmd_theory(const TheoryOptions& o) {
  if (o.n_min > o.n_max) {
    fmt::print(stderr, "error: --n-min {} is above --n-max {}\n", o.n_min, o.n_max);
    return kExitBadInput;
  }
  if (!o.plot.empty()) {
    if (const std::string problem = chart_request_problem(o.plot, o.plot_size); !problem.empty()) {
      fmt::print(stderr, "error: {}\n", problem);
      return kExitBadInput;
    }
  }
  Scenario sc;
  RunSetup s;
  try {
    sc = o.scenario.empty() ? default_scenario(o.overrides)
                            : load_scenario(resolve_scenario_path(o.scenario), o.overrides);
    s = resolve_run(sc.params);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", m);
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}: {}\n", sc.source, e.what());
    return kExitBadInput;
  }
  const Params& p = sc.params;
  if (!std::isfinite(s.equilibrium_gap)) {
    fmt::print(stderr,
               "error: {}: the theory needs the equilibrium gap (magnetic and repulsion "
               "enabled, F0 > 0, repulsion.F > 0)\n",
               sc.source);
    return kExitBadInput;
  }
  const double a = p.beads.radius;
  const double dbar = (2 * a + s.equilibrium_gap) / a;
  std::vector<theory::CriticalFrequencies> rows;
  for (int n = o.n_min; n <= o.n_max; ++n)
    rows.push_back(theory::all_critical_frequencies(n, p.magnetic.F0, p.fluid.viscosity, a, dbar));

  if (!o.plot.empty()) {
    const std::string subtitle = fmt::format("F0 = {:g}, eta = {:g}, gap {:.3g} a", p.magnetic.F0,
                                             p.fluid.viscosity, s.equilibrium_gap);
    try {
      write_chart(theory_chart(rows, subtitle), o.plot_size, o.plot);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --plot {}: {}\n", o.plot, e.what());
      return kExitFailure;
    }
    fmt::print(stderr, "plot: {} (N = {}..{}, {})\n", o.plot, o.n_min, o.n_max, o.plot_size);
  }

  if (!o.ode.empty())
    if (const int code = write_ode(o, p, s, dbar); code != kExitOk) return code;

  if (o.csv) {
    fmt::print("N,eq21,eq27,eq33,eq34,eq35,eq36\n");
    for (const auto& r : rows)
      fmt::print("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", r.N, r.eq21, r.eq27,
                 r.eq33, r.eq34, r.eq35, r.eq36);
    return kExitOk;
  }

  print_table(rows, sc, s, dbar);
  if (p.units.given) print_physical(rows, p);
  return kExitOk;
}

}  // namespace magchain
