#include "engine/simulation.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "engine/chain_layout.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/model_traits.hpp"
#include "engine/param_schema.hpp"
#include "engine/repulsion.hpp"
#include "engine/theory.hpp"

namespace magchain {

Simulation::Simulation(Params params, RunSetup setup, SimState initial)
    : params_(std::move(params)), setup_(setup), state_(std::move(initial)), omega_(setup.omega) {}

void Simulation::step() {
  pair_clamps_ = {};
  no_slip_limited_ = 0;
  const int n = advance(setup_.dt);
  stats_.substeps += n;
  stats_.max_substeps = std::max(stats_.max_substeps, n);
  ++stats_.counted_steps;
  if (beads_overlap()) ++stats_.overlap_steps;
  if (pair_clamps_.repulsion_overlap) ++stats_.clamp_steps;
  if (pair_clamps_.lubrication_min_gap) ++stats_.min_gap_steps;
  if (no_slip_limited_ > 0) ++stats_.limiter_steps;
  stats_.limited_rows += no_slip_limited_;
  if (n > 1) {
    ++stats_.split_steps;
    stats_.forced_substeps += n - 1;
  }
  state_.t += setup_.dt;
  state_.field_phase += omega_ * setup_.dt;
  state_.step += 1;
}

int Simulation::substeps_within(double dt, double limit) const {
  if (!(dt > limit)) return 1;
  const double need = std::ceil(dt / limit);
  if (need > params_.time.max_substeps) {
    std::ostringstream os;
    os << "step " << state_.step << " (t = " << state_.t << "): the stability limit fell to "
       << limit << ", which would need " << need
       << " substeps (time.max_substeps = " << params_.time.max_substeps << ")";
    throw SimulationError(os.str());
  }
  return static_cast<int>(need);
}

void Simulation::check_beads_finite(bool spin) const {
  const BeadState& b = state_.beads;
  for (std::size_t i = 0; i < b.x.size(); ++i)
    if (!b.x[i].allFinite() || !b.v[i].allFinite() || (spin && !b.w[i].allFinite())) {
      std::ostringstream os;
      os << "step " << state_.step << " (t = " << state_.t << "): bead " << i
         << " has a non-finite position or velocity";
      throw SimulationError(os.str());
    }
}

int Simulation::advance_beads(double dt, double limit, bool spin,
                              const std::function<void(double, double)>& substep) {
  const int n = substeps_within(dt, limit);
  const BeadState backup = state_.beads;
  const double h = dt / n;
  for (int k = 0; k < n; ++k) substep(k * h, h);
  try {
    check_beads_finite(spin);
  } catch (const SimulationError&) {
    state_.beads = backup;
    throw;
  }
  return n;
}

bool Simulation::beads_overlap() const {
  const double contact = 2 * state_.beads.radius;
  bool overlap = false;
  for_each_bead_pair(
      state_.beads.size(),
      [this](std::size_t i, std::size_t j) { return bead_pair_separation(i, j); },
      [&](std::size_t, std::size_t, const Vec3&, double R) {
        if (R < contact) overlap = true;
      });
  return overlap;
}

Snapshot Simulation::snapshot() const {
  Snapshot s;
  s.t = state_.t;
  s.step = state_.step;
  s.field_phase = state_.field_phase;
  s.omega = omega_;
  s.beads = state_.beads;
  return s;
}

namespace {

RepulsionLaw repulsion_law(const Params& p) {
  return {p.repulsion.F, p.repulsion.range, p.repulsion.cutoff_ranges, p.repulsion.shifted};
}

bool can_bind(const Params& p) {
  return p.magnetic.enabled && p.magnetic.F0 > 0 && p.repulsion.enabled && p.repulsion.F > 0;
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

// The number of steps of length dt in t_end. A run of more than max_run_steps() is taken
// for a mistake in the parameters named, not run; an overflowing or undefined count (dt
// of 1e-300, an automatic dt of zero) is refused the same way.
// slack: how far above a whole number t_end/dt may be and still count as it.
std::int64_t step_count(double t_end, double dt, double slack, const std::string& key,
                        const std::string& what) {
  const double n = std::ceil(t_end / dt - slack);
  if (!(dt > 0) || !(n <= max_run_steps()))
    throw ParamException(key, what + "dt = " + num(dt) + " gives " + num(t_end / dt) +
                                  " steps for the run's " + num(t_end) +
                                  " time units: more than 1e11 (check time.dt, time.duration or "
                                  "time.rotations, field.omega)");
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
}

// Steps between samples: a sample interval longer than the run samples its start and end.
std::int64_t sample_stride(double interval, double dt, std::int64_t steps) {
  const double k = interval / dt;
  if (!(k >= 1)) return 1;
  return std::llround(std::min(k, static_cast<double>(std::max<std::int64_t>(1, steps))));
}

}  // namespace

double max_run_steps() { return 1e11; }

double max_rotation_per_step() { return 2 * M_PI / 20; }

std::string check_rotation_per_step(double omega, double dt) {
  if (!(omega * dt > max_rotation_per_step())) return "";
  return "too large to follow the field: omega*dt = " + num(omega * dt) +
         " rad per step, at most 2 pi/20 = 0.314";
}

RunSetup resolve_run(const Params& p) {
  for (const auto& e : validate(p)) throw ParamException(e.key, e.message);
  RunSetup s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double a = p.beads.radius;
  s.equilibrium_gap = nan;
  s.omega_c_eq27 = nan;
  if (can_bind(p)) {
    try {
      s.equilibrium_gap = theory::equilibrium_gap(p.magnetic.F0, a, repulsion_law(p));
    } catch (const std::invalid_argument& e) {
      throw ParamException("repulsion", std::string("no equilibrium gap: ") + e.what());
    }
    if (p.beads.count >= 2)
      s.omega_c_eq27 = theory::omega_c_eq27(p.beads.count, p.magnetic.F0, p.fluid.viscosity, a,
                                            (2 * a + s.equilibrium_gap) / a);
  }
  // A straight chain whose gaps are already past the breakup threshold (breakup_threshold
  // in chain_run.cpp) would be reported as broken at t = 0, at no bond.
  const double breakup_gap = p.diagnostics.breakup_factor * s.equilibrium_gap;
  if (p.beads.layout == "straight" && p.beads.count >= 2 && p.beads.gap >= breakup_gap)
    throw ParamException(
        "beads.gap",
        num(p.beads.gap) + " a is at or beyond the breakup gap " + num(breakup_gap) +
            " a (diagnostics.breakup_factor x the equilibrium gap): "
            "the chain would start broken (beads.layout = \"positions\" places separate "
            "beads)");
  s.omega = p.field.omega_is_ratio ? p.field.omega_ratio * s.omega_c_eq27 : p.field.omega;
  if (!std::isfinite(s.omega))
    throw ParamException(
        p.field.omega_is_ratio ? "field.omega_ratio" : "field.omega",
        "the field's angular frequency is " + num(s.omega) +
            (p.field.omega_is_ratio ? " (w_c of Eq. 27 = " + num(s.omega_c_eq27) +
                                          " from magnetic.F0, fluid.viscosity, beads.radius)"
                                    : ""));
  s.t_end = p.time.rotations > 0 ? p.time.rotations * 2 * M_PI / s.omega : p.time.duration;
  if (!(s.t_end > 0 && std::isfinite(s.t_end)))
    throw ParamException(
        p.time.rotations > 0 ? "time.rotations" : "time.duration",
        "the run lasts " + num(s.t_end) + " time units (omega = " + num(s.omega) + ")");
  if (const ModelTraits* m = find_model(p.fluid.model); m && m->check_setup) m->check_setup(p, s);
  const double period = s.omega > 0 ? 2 * M_PI / s.omega : s.t_end;
  if (p.time.dt > 0) {
    s.dt_auto = false;
    s.dt = p.time.dt;
    if (const std::string why = check_rotation_per_step(s.omega, s.dt); !why.empty())
      throw ParamException("time.dt", why);
    if (s.dt > s.t_end)
      throw ParamException("time.dt", "longer than the run (" + num(s.t_end) + ")");
    s.steps = step_count(s.t_end, s.dt, 1e-9, "time.dt", "");
  }
  const double interval = period / p.time.samples_per_rotation;
  s.sample_every = s.dt > 0 ? sample_stride(interval, s.dt, s.steps) : 1;
  return s;
}

std::unique_ptr<Simulation> make_simulation(const Params& p) {
  RunSetup s = resolve_run(p);
  check_memory(p);  // before the model allocates anything
  const double a = p.beads.radius;
  Vec3s x;
  if (p.beads.layout == "positions") {
    x = p.beads.positions;
  } else {
    const double gap = p.beads.gap > 0 ? p.beads.gap : (p.beads.count > 1 ? s.equilibrium_gap : 0);
    x = straight_chain(p.beads.count, a, gap, p.field.phase);
  }
  SimState init;
  init.field_phase = p.field.phase;
  init.beads = beads_at_rest(x, a, p.beads.density);

  std::unique_ptr<Simulation> sim = model_of(p).make(p, s, std::move(init));

  const double limit = sim->stable_dt();
  RunSetup& rs = sim->setup_for_init();
  if (rs.dt_auto) {
    // Resolve the field's rotation when there are beads to turn; take at least 10 steps.
    double dt = std::min(sim->auto_dt(), rs.t_end / 10);
    if (rs.omega > 0 && p.beads.count > 0) dt = std::min(dt, 2 * M_PI / rs.omega / 400);
    rs.steps =
        step_count(rs.t_end, dt, 0, "time.dt",
                   std::string("the automatic time step of the ") + sim->model_name() + " model, ");
    rs.dt = rs.t_end / static_cast<double>(rs.steps);
    const double period = rs.omega > 0 ? 2 * M_PI / rs.omega : rs.t_end;
    const double interval = period / p.time.samples_per_rotation;
    rs.sample_every = sample_stride(interval, rs.dt, rs.steps);
  } else if (rs.dt > limit * sim->substep_allowance()) {
    if (sim->substep_allowance() == 1)
      throw ParamException("time.dt", "unstable: above the time-step limit " + num(limit) +
                                          " of the " + sim->model_name() +
                                          " model (see fluid.dt_acoustic, fluid.dt_viscous, "
                                          "fluid.dt_force)");
    throw ParamException(
        "time.dt", "unstable: the stability limit at t = 0 is " + num(limit) +
                       ", and dt = " + num(rs.dt) + " would need more than " +
                       "time.max_substeps = " + std::to_string(p.time.max_substeps) + " substeps");
  }
  return sim;
}

}  // namespace magchain
