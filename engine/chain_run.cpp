#include "engine/chain_run.hpp"

#include <cmath>

namespace magchain {

double breakup_threshold(const Simulation& sim) {
  const auto& p = sim.params();
  double gap = sim.setup().equilibrium_gap;
  if (!(gap > 0)) gap = p.beads.gap;  // no equilibrium: the given initial gap
  return p.diagnostics.breakup_factor * gap;
}

namespace {

// One field rotation; without rotation, the whole run.
double rotation_period(const Simulation& sim) {
  return sim.setup().omega > 0 ? 2 * M_PI / sim.setup().omega : sim.setup().t_end;
}

}  // namespace

bool is_sample_step(const Simulation& sim) {
  const std::int64_t step = sim.state().step;
  return step % sim.setup().sample_every == 0 || step == sim.setup().steps;
}

ChainGeometry observe_chain(const Simulation& sim, const ChainRunOptions& opt,
                            ChainProgress& progress, bool sample) {
  const SimState& s = sim.state();
  const double radius = s.beads.radius;
  ChainGeometry g = analyze_chain(s.beads.x, radius, s.field_phase, breakup_threshold(sim));
  if (s.beads.size() >= 2) progress.tracker.update(s.t, g, s.beads.x, radius);
  progress.started = true;
  if (!sample) return g;
  const double window_start = sim.setup().t_end - opt.steady_window * rotation_period(sim);
  if (s.t >= window_start - 1e-9 && g.fragments == 1 && std::isfinite(g.chain_lag)) {
    progress.lags.emplace_back(s.t, g.chain_lag);
    progress.central.push_back(g.central_angle);
  }
  return g;
}

ChainRunResult run_chain(Simulation& sim, const ChainRunOptions& opt,
                         const SampleCallback& on_sample, ChainProgress* resumed) {
  bool completed = false;
  std::string error;
  ChainProgress fresh;
  ChainProgress& progress = resumed ? *resumed : fresh;
  const BreakupTracker& tracker = progress.tracker;

  auto observe = [&](bool sample) {
    ChainGeometry g = observe_chain(sim, opt, progress, sample);
    if (!sample || !on_sample) return true;
    const SimState& s = sim.state();
    ChainSample cs{s.t, s.step, s.field_phase, std::move(g), tracker.breakups(),
                   tracker.reattachments()};
    return on_sample(sim, cs);
  };

  // A resumed run's current state was observed (and sampled) before the checkpoint.
  bool go = progress.started ? true : observe(true);
  const std::int64_t total = sim.setup().steps;
  try {
    while (go && sim.state().step < total) {
      sim.step();
      go = observe(is_sample_step(sim));
      if (opt.stop_at_breakup && tracker.broke()) break;
    }
    completed = sim.state().step >= total || (opt.stop_at_breakup && tracker.broke());
  } catch (const SimulationError& e) {
    error = e.what();
  }
  return chain_run_result(sim, opt, progress, completed, std::move(error));
}

ChainRunResult chain_run_result(const Simulation& sim, const ChainRunOptions& opt, const ChainProgress& progress,
                                bool completed, std::string error) {
  ChainRunResult r;
  r.threshold = breakup_threshold(sim);
  r.completed = completed;
  r.error = std::move(error);
  const BreakupTracker& tracker = progress.tracker;
  r.steps = sim.state().step;
  r.t = sim.state().t;
  r.broke = tracker.broke();
  r.breakups = tracker.breakups();
  r.reattachments = tracker.reattachments();
  r.events = tracker.events();
  if (const ChainEvent* e = tracker.first_breakup()) {
    r.first_breakup_time = e->t;
    r.first_breakup_bond = e->bond;
    r.first_breakup_beads = e->beads;
  }
  const auto& lags = progress.lags;
  const auto& central = progress.central;
  r.window_covered = r.t >= opt.steady_window * rotation_period(sim) * (1 - 1e-9);
  if (r.completed && !r.broke && r.window_covered && lags.size() >= 4) {
    double lo = lags.front().second, hi = lo, sum = 0, csum = 0;
    for (const auto& [t, l] : lags) {
      lo = std::min(lo, l);
      hi = std::max(hi, l);
      sum += l;
    }
    for (double c : central) csum += c;
    if (hi - lo < opt.steady_tolerance) {
      r.steady_phase_lag = sum / static_cast<double>(lags.size());
      r.steady_central_angle = csum / static_cast<double>(central.size());
    }
  }
  return r;
}

}  // namespace magchain
