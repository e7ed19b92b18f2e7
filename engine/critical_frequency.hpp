// The critical frequency of a chain from simulation (paper Sec. IV B, docs/validation.md): the
// boundary between steady following and breakup, found by bisection on omega. A trial breaks when a
// bond's gap reaches breakup_factor times the equilibrium gap within `rotations`
// field rotations, starting from the straight chain aligned with the field.
#pragma once
#include <functional>
#include <string>

#include "engine/params.hpp"

namespace magchain {

// One finished trial of a bisection, for progress reports.
struct SweepTrial {
  int N = 0;
  int trial = 0;     // 1, 2, ... within this N
  double ratio = 0;  // omega / w_c(Eq. 27)
  bool broke = false;
};

struct CriticalSweepOptions {
  double lo = 0.5, hi = 2.0;  // initial bracket, as multiples of Eq. 27's w_c
  double tolerance = 0.01;    // stop when (hi - lo)/lo is below this
  double rotations = 4;       // run length of one trial
  int max_expansions = 6;     // bracket widenings (x2 / /2) when it does not bracket
  // Called after each trial, from the thread that ran it (so it must be thread-safe when
  // several bead counts are swept at once); empty = no reports.
  std::function<void(const SweepTrial&)> on_trial;
};

struct CriticalSweepResult {
  int N = 0;
  double omega_c_eq27 = 0;  // at this N and its equilibrium gap
  double lo = 0, hi = 0;    // final bracket, ratios to omega_c_eq27: lo follows, hi breaks
  double omega_c_sim = 0;   // (lo + hi)/2 * omega_c_eq27
  int trials = 0;
  std::string error;  // non-empty when no bracket was found or a trial failed
};

// `base` gives every parameter but the bead count and the frequency.
CriticalSweepResult find_critical_frequency(const Params& base, int N,
                                            const CriticalSweepOptions& options);

// Whether the chain breaks within the trial run at omega = ratio * w_c(Eq. 27).
bool chain_breaks(const Params& base, int N, double ratio, double rotations);

}  // namespace magchain
