#include "engine/critical_frequency.hpp"

#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"

namespace magchain {

bool chain_breaks(const Params& base, int N, double ratio, double rotations) {
  Params p = base;
  p.beads.count = N;
  p.beads.layout = "straight";
  p.beads.positions.clear();
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = ratio;
  p.time.rotations = rotations;
  p.time.duration = 0;
  auto sim = make_simulation(p);
  ChainRunOptions opt;
  opt.stop_at_breakup = true;
  const ChainRunResult r = run_chain(*sim, opt);
  if (!r.error.empty()) throw SimulationError(r.error);
  return r.broke;
}

CriticalSweepResult find_critical_frequency(const Params& base, int N,
                                            const CriticalSweepOptions& o) {
  CriticalSweepResult r;
  r.N = N;
  Params p = base;
  p.beads.count = N;
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = 1;
  p.time.rotations = o.rotations;
  p.time.duration = 0;
  r.omega_c_eq27 = resolve_run(p).omega_c_eq27;
  double lo = o.lo, hi = o.hi;
  try {
    auto breaks = [&](double ratio) {
      ++r.trials;
      const bool broke = chain_breaks(base, N, ratio, o.rotations);
      if (o.on_trial) o.on_trial({N, r.trials, ratio, broke});
      return broke;
    };
    int widen = 0;
    while (breaks(lo)) {
      if (++widen > o.max_expansions) throw SimulationError("breaks even at the lowest ratio tried");
      hi = lo;
      lo /= 2;
    }
    widen = 0;
    while (!breaks(hi)) {
      if (++widen > o.max_expansions) throw SimulationError("follows even at the highest ratio tried");
      lo = hi;
      hi *= 2;
    }
    while ((hi - lo) / lo > o.tolerance) {
      const double mid = 0.5 * (lo + hi);
      (breaks(mid) ? hi : lo) = mid;
    }
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.lo = lo;
  r.hi = hi;
  r.omega_c_sim = 0.5 * (lo + hi) * r.omega_c_eq27;
  return r;
}

}  // namespace magchain
