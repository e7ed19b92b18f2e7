#include "engine/critical_frequency.hpp"

#include <algorithm>

#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"

namespace magchain {

Params trial_params(const Params& base, int N, double ratio, double rotations) {
  Params p = base;
  p.beads.count = N;
  p.beads.layout = "straight";
  p.beads.positions.clear();
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = ratio;
  p.time.rotations = rotations;
  p.time.duration = 0;
  return p;
}

bool chain_breaks(const Params& base, int N, double ratio, double rotations) {
  auto sim = make_simulation(trial_params(base, N, ratio, rotations));
  ChainRunOptions opt;
  opt.stop_at_breakup = true;
  const ChainRunResult r = run_chain(*sim, opt);
  if (!r.error.empty()) throw SimulationError(r.error);
  return r.broke;
}

double eq27_frequency(const Params& base, int N, double rotations) {
  Params p = base;
  p.beads.count = N;
  p.field.omega_is_ratio = true;
  p.field.omega_ratio = 1;
  p.time.rotations = rotations;
  p.time.duration = 0;
  return resolve_run(p).omega_c_eq27;
}

KSection::KSection(int N, double omega_c_eq27, const CriticalSweepOptions& options) : o_(options) {
  o_.points = std::max(1, o_.points);
  result_.N = N;
  result_.omega_c_eq27 = omega_c_eq27;
  result_.lo = o_.lo;
  result_.hi = o_.hi;
  plan();
}

void KSection::plan() {
  round_.clear();
  const double lo = result_.lo, hi = result_.hi;
  if (!lo_known_) {
    round_.push_back(lo);
    if (o_.points > 1 && !hi_known_) round_.push_back(hi);
  } else if (!hi_known_) {
    round_.push_back(hi);
  } else if ((hi - lo) / lo > o_.tolerance) {
    const int k = o_.points;
    // j = 1 of k = 1 is (lo + hi)/2, bisection's midpoint to the bit.
    for (int j = 1; j <= k; ++j) round_.push_back((lo * (k + 1 - j) + hi * j) / (k + 1));
  }
  result_.omega_c_sim = 0.5 * (result_.lo + result_.hi) * result_.omega_c_eq27;
}

void KSection::fail(const std::string& error) {
  result_.error = error;
  round_.clear();
  result_.omega_c_sim = 0.5 * (result_.lo + result_.hi) * result_.omega_c_eq27;
}

void KSection::complete(const std::vector<bool>& broke) {
  if (done() || broke.size() != round_.size()) return;
  result_.trials += static_cast<int>(round_.size());
  ++result_.rounds;
  double& lo = result_.lo;
  double& hi = result_.hi;
  if (!lo_known_) {
    if (broke[0]) {  // the other end, when tried, says nothing more
      if (++widen_lo_ > o_.max_expansions) return fail("breaks even at the lowest ratio tried");
      hi = lo;
      hi_known_ = true;
      lo /= 2;
    } else {
      lo_known_ = true;
      if (round_.size() > 1) {
        if (broke[1]) {
          hi_known_ = true;
        } else {
          if (++widen_hi_ > o_.max_expansions)
            return fail("follows even at the highest ratio tried");
          lo = hi;
          hi *= 2;
        }
      }
    }
  } else if (!hi_known_) {
    if (broke[0]) {
      hi_known_ = true;
    } else {
      if (++widen_hi_ > o_.max_expansions) return fail("follows even at the highest ratio tried");
      lo = hi;
      hi *= 2;
    }
  } else {
    const std::size_t first =
        static_cast<std::size_t>(std::find(broke.begin(), broke.end(), true) - broke.begin());
    const std::vector<double> x = round_;
    if (first == x.size()) {
      lo = x.back();
    } else {
      hi = x[first];
      if (first > 0) lo = x[first - 1];
    }
  }
  plan();
}

CriticalSweepResult find_critical_frequency(const Params& base, int N,
                                            const CriticalSweepOptions& o) {
  KSection search(N, eq27_frequency(base, N, o.rotations), o);
  int trial = 0;
  while (!search.done()) {
    std::vector<bool> broke;
    try {
      for (double ratio : search.round()) {
        broke.push_back(chain_breaks(base, N, ratio, o.rotations));
        if (o.on_trial) o.on_trial({N, ++trial, ratio, broke.back()});
      }
    } catch (const std::exception& e) {
      search.fail(e.what());
      break;
    }
    search.complete(broke);
  }
  return search.result();
}

}  // namespace magchain
