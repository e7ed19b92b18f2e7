// Runs the k-sections of several bead counts at once (engine/critical_frequency.hpp) on a
// pool of trial slots: the local worker threads of this process, or those of every MPI
// rank (app/sweep_mpi.hpp). The coordinator hands each ready trial to a free slot and
// advances a bead count's search when the last trial of its round is in; since a search
// depends only on its trials' outcomes, the table does not depend on the slots, their
// number or the order in which trials finish.
#pragma once
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "app/sweep/sweep_trial.hpp"
#include "engine/critical_frequency.hpp"

namespace magchain {

// Where trials run: slots that each run one trial at a time.
class TrialPool {
 public:
  virtual ~TrialPool() = default;
  virtual bool has_free_slot() const = 0;
  virtual void start(int N, double ratio) = 0;  // on a free slot
  virtual int busy() const = 0;                 // trials started and not yet returned
  virtual TrialOutcome wait() = 0;              // blocks until a trial ends (busy() > 0)
};

// Worker threads of this process, each running one trial at a time with run_trial.
class LocalTrialPool : public TrialPool {
 public:
  LocalTrialPool(const Params& base, double rotations, int threads, int rank = 0,
                 TrialCheckpoints checkpoints = {});
  ~LocalTrialPool() override;
  bool has_free_slot() const override;
  void start(int N, double ratio) override;
  int busy() const override;
  TrialOutcome wait() override;
  std::optional<TrialOutcome> try_wait();
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void work();
  const Params base_;
  const double rotations_;
  const int rank_;
  const TrialCheckpoints checkpoints_;
  mutable std::mutex mutex_;
  std::condition_variable job_ready_, done_ready_;
  std::deque<std::pair<int, double>> jobs_;
  std::deque<TrialOutcome> done_;
  int busy_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

struct SweepProgress {
  // A trial's outcome, new (`recorded` false: just run) or taken from the record of a
  // resumed sweep; `trial` is its number within its N in the search's order.
  std::function<void(const TrialOutcome&, int trial, bool recorded)> on_trial;
};

// The searches of `ns` (results in that order). `recorded`: outcomes of a resumed sweep,
// used instead of running a trial of the same N and ratio (failed ones run again). Bead
// counts are handed out largest first (they run longest). A failed trial ends its N's
// search once its round is in (with the round's first failure); the others go on.
std::vector<CriticalSweepResult> run_sweep(const Params& base, const std::vector<int>& ns,
                                           const CriticalSweepOptions& search, TrialPool& pool,
                                           const std::vector<TrialOutcome>& recorded,
                                           const SweepProgress& progress);

}  // namespace magchain
