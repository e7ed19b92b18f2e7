// The critical frequency of a chain from simulation (paper Sec. IV B, docs/validation.md): the boundary between
// steady following and breakup, found by a k-section on omega (bisection when one
// frequency is tried per round). A trial breaks when a bond's gap reaches
// breakup_factor times the equilibrium gap within `rotations` field rotations,
// starting from the straight chain aligned with the field.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "engine/params.hpp"

namespace magchain {

// One finished trial of a search, for progress reports.
struct SweepTrial {
  int N = 0;
  int trial = 0;     // 1, 2, ... within this N, in the search's order
  double ratio = 0;  // omega / w_c(Eq. 27)
  bool broke = false;
};

struct CriticalSweepOptions {
  double lo = 0.5, hi = 2.0;  // initial bracket, as multiples of Eq. 27's w_c
  double tolerance = 0.01;    // stop when (hi - lo)/lo is below this
  double rotations = 4;       // run length of one trial
  int max_expansions = 6;     // bracket widenings (x2 / /2) when it does not bracket
  // Frequencies tried per round: 1 is bisection; K > 1 tries K evenly spaced interior
  // points of the bracket at once (and both ends of the first bracket together).
  int points = 1;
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
  int rounds = 0;     // rounds of trials: the sweep's length when each round runs at once
  std::string error;  // non-empty when no bracket was found or a trial failed
};

// The search for one N as a sequence of rounds, each a set of trial frequencies whose
// outcomes decide the next round. It depends only on those outcomes, so a round's
// trials may run anywhere and finish in any order: the result is the same.
//   Bracket rule: lo must follow (else hi = lo, lo /= 2), hi must break (else lo = hi,
//   hi *= 2), each at most max_expansions times. Then each round tries the K points
//   x_j = (lo (K + 1 - j) + hi j)/(K + 1), j = 1..K; the lowest that breaks becomes hi
//   and the point below it lo, until (hi - lo)/lo <= tolerance.
class KSection {
 public:
  KSection(int N, double omega_c_eq27, const CriticalSweepOptions& options);
  // The ratios of the current round (empty once done).
  const std::vector<double>& round() const { return round_; }
  // The outcomes of the current round, in the order of round(): plans the next one.
  void complete(const std::vector<bool>& broke);
  // Ends the search with an error (a trial that failed).
  void fail(const std::string& error);
  bool done() const { return round_.empty(); }
  // Trials run so far (the rounds completed).
  const CriticalSweepResult& result() const { return result_; }

 private:
  void plan();
  CriticalSweepOptions o_;
  CriticalSweepResult result_;
  bool lo_known_ = false, hi_known_ = false;  // lo follows / hi breaks, by a trial
  int widen_lo_ = 0, widen_hi_ = 0;
  std::vector<double> round_;
};

// `base` gives every parameter but the bead count and the frequency. Runs the k-section
// serially on the calling thread.
CriticalSweepResult find_critical_frequency(const Params& base, int N,
                                            const CriticalSweepOptions& options);

// w_c of Eq. 27 at the base parameters with N beads (the sweep's unit of frequency).
double eq27_frequency(const Params& base, int N, double rotations);

// The parameters of one trial: N beads in a straight chain at omega = ratio * w_c(Eq. 27),
// run for `rotations` field rotations.
Params trial_params(const Params& base, int N, double ratio, double rotations);

// Whether the chain breaks within the trial run at omega = ratio * w_c(Eq. 27).
bool chain_breaks(const Params& base, int N, double ratio, double rotations);

}  // namespace magchain
