#include "app/sweep/sweep_runner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>

namespace magchain {

LocalTrialPool::LocalTrialPool(const Params& base, double rotations, int threads, int rank,
                               TrialCheckpoints checkpoints)
    : base_(base), rotations_(rotations), rank_(rank), checkpoints_(std::move(checkpoints)) {
  for (int i = 0; i < std::max(1, threads); ++i) workers_.emplace_back([this] { work(); });
}

LocalTrialPool::~LocalTrialPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    jobs_.clear();
  }
  job_ready_.notify_all();
  for (auto& w : workers_) w.join();
}

void LocalTrialPool::work() {
  for (;;) {
    std::pair<int, double> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      job_ready_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = jobs_.front();
      jobs_.pop_front();
    }
    TrialOutcome t = run_trial(base_, job.first, job.second, rotations_, checkpoints_);
    t.rank = rank_;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(t));
    }
    done_ready_.notify_one();
  }
}

bool LocalTrialPool::has_free_slot() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return busy_ < static_cast<int>(workers_.size());
}

void LocalTrialPool::start(int N, double ratio) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    jobs_.emplace_back(N, ratio);
    ++busy_;
  }
  job_ready_.notify_one();
}

int LocalTrialPool::busy() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

TrialOutcome LocalTrialPool::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_ready_.wait(lock, [&] { return !done_.empty(); });
  TrialOutcome t = std::move(done_.front());
  done_.pop_front();
  --busy_;
  return t;
}

std::optional<TrialOutcome> LocalTrialPool::try_wait() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) return std::nullopt;
  TrialOutcome t = std::move(done_.front());
  done_.pop_front();
  --busy_;
  return t;
}

namespace {
struct Search {
  KSection ksection;
  std::vector<int> outcome;  // of the current round: -1 pending, 0 follows, 1 breaks, 2 failed
  std::map<std::size_t, std::string> failures;  // of the current round, by index
};
}  // namespace

std::vector<CriticalSweepResult> run_sweep(const Params& base, const std::vector<int>& ns,
                                           const CriticalSweepOptions& options, TrialPool& pool,
                                           const std::vector<TrialOutcome>& recorded,
                                           const SweepProgress& progress) {
  // Trials are keyed by N and the ratio's bits: a search computes its ratios the same way
  // every time, and the record keeps them exactly.
  std::map<std::pair<int, double>, TrialOutcome> known;
  for (const auto& t : recorded)
    if (!t.failed) known[{t.N, t.ratio}] = t;

  std::vector<Search> searches;
  for (int N : ns)
    searches.push_back({KSection(N, eq27_frequency(base, N, options.rotations), options), {}, {}});
  std::deque<std::pair<std::size_t, std::size_t>> queue;  // (search, index in its round)

  // Takes the recorded outcomes of the round, completes it while it is fully known, and
  // queues the trials left to run.
  auto prepare = [&](std::size_t s) {
    Search& sr = searches[s];
    while (!sr.ksection.done()) {
      const auto& round = sr.ksection.round();
      sr.outcome.assign(round.size(), -1);
      sr.failures.clear();
      bool all = true;
      for (std::size_t j = 0; j < round.size(); ++j) {
        const auto it = known.find({sr.ksection.result().N, round[j]});
        if (it == known.end()) {
          all = false;
          continue;
        }
        sr.outcome[j] = it->second.broke ? 1 : 0;
        if (progress.on_trial)
          progress.on_trial(it->second, sr.ksection.result().trials + static_cast<int>(j) + 1,
                            true);
      }
      if (!all) {
        for (std::size_t j = 0; j < round.size(); ++j)
          if (sr.outcome[j] < 0) queue.emplace_back(s, j);
        return;
      }
      sr.ksection.complete(std::vector<bool>(sr.outcome.begin(), sr.outcome.end()));
    }
  };
  for (std::size_t s = searches.size(); s-- > 0;) prepare(s);

  for (;;) {
    while (!queue.empty() && pool.has_free_slot()) {
      const auto [s, j] = queue.front();
      queue.pop_front();
      pool.start(searches[s].ksection.result().N, searches[s].ksection.round()[j]);
    }
    if (pool.busy() == 0) break;
    const TrialOutcome t = pool.wait();
    std::size_t s = 0;
    while (s < searches.size() && searches[s].ksection.result().N != t.N) ++s;
    if (s == searches.size()) continue;
    Search& sr = searches[s];
    const auto& round = sr.ksection.round();
    std::size_t j = 0;
    while (j < round.size() && !(round[j] == t.ratio && sr.outcome[j] < 0)) ++j;
    if (j == round.size()) continue;
    if (progress.on_trial)
      progress.on_trial(t, sr.ksection.result().trials + static_cast<int>(j) + 1, false);
    sr.outcome[j] = t.failed ? 2 : t.broke ? 1 : 0;
    if (t.failed)
      sr.failures[j] =
          fmt::format("the trial at omega/w_c(Eq. 27) = {} (omega = {:.8g}) failed on rank {}: {}",
                      t.ratio, t.ratio * sr.ksection.result().omega_c_eq27, t.rank, t.error);
    if (std::find(sr.outcome.begin(), sr.outcome.end(), -1) != sr.outcome.end()) continue;
    // The whole round is in. A failure ends the search: the first of the round's, so the
    // message does not depend on which trial ended first.
    const auto failed = std::find(sr.outcome.begin(), sr.outcome.end(), 2);
    if (failed != sr.outcome.end()) {
      sr.ksection.fail(sr.failures[static_cast<std::size_t>(failed - sr.outcome.begin())]);
      continue;
    }
    sr.ksection.complete(std::vector<bool>(sr.outcome.begin(), sr.outcome.end()));
    prepare(s);
  }
  std::vector<CriticalSweepResult> results;
  for (const auto& sr : searches) results.push_back(sr.ksection.result());
  return results;
}

}  // namespace magchain
