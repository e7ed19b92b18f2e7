// The engine thread of a session: it owns the Simulation and the chain bookkeeping
// (breakup tracking, steady-state window: engine/chain_run.hpp), takes commands from a
// queue and applies them between steps, in order, and answers each through a future.
// Commands: step n, run to a time, set the field frequency, snapshot (state + chain
// geometry + the theta(t) samples since the last snapshot), checkpoint (the exact
// state as bytes, chain bookkeeping included), status, quit. stop() interrupts a long
// step/run-to between two steps (Ctrl-C).
//
// A sample hook (optional) runs on the engine thread at every sample step, as
// run_chain's callback does: `run` drives its series, frames and stream writer (and
// takes its checkpoints) from it; returning false stops the current command. finish()
// hands the simulation back when the session is over.
//
// Stepping through a session gives the same bits as stepping the Simulation directly:
// the session only adds observation, which reads the state.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"

namespace magchain {

namespace session {
struct Step {
  std::int64_t n = 1;
};
struct RunTo {  // steps until t >= T - dt/2 (the step nearest T, or none if t is past it)
  double t = 0;
};
struct SetOmega {  // absolute; `ratio` multiplies Eq. 27's w_c instead
  double value = 0;
  bool ratio = false;
};
struct Snapshot {};
struct Checkpoint {};
struct Status {};
struct Quit {};
}  // namespace session

using SessionCommand = std::variant<session::Step, session::RunTo, session::SetOmega,
                                    session::Snapshot, session::Checkpoint, session::Status,
                                    session::Quit>;

struct SessionStatus {
  double t = 0;
  std::int64_t step = 0;
  double field_phase = 0;
  double omega = 0;
  double omega_c_eq27 = 0;
  double dt = 0;
  double t_end = 0;
  std::int64_t run_steps = 0;  // the scenario's run length in steps
  int breakups = 0, reattachments = 0;
  bool failed = false;         // a step blew up; stepping is refused from then on
  StepStats stats;             // the simulation's counters (substeps, clamps that acted)
};

struct SessionReply {
  bool ok = true;
  std::string error;
  std::string failure;             // a blow-up: the SimulationError's own text
  bool interrupted = false;        // stop() or the sample hook ended a step/run-to early
  std::int64_t steps_taken = 0;
  SessionStatus status;            // after the command
  // Snapshot:
  Snapshot snapshot;
  ChainGeometry geometry;                          // of the current state
  std::vector<std::pair<double, double>> history;  // (t, theta) samples since the last snapshot
  // Checkpoint:
  std::vector<std::uint8_t> checkpoint;
};

// Ends the OpenMP workers of the calling thread (its pool, docked since its last parallel
// region; a parallel region on it later makes one again). A simulation built on this thread
// and handed to an EngineSession leaves that pool alive beside the engine thread's: with
// more OpenMP threads alive than cores, libgomp spins only briefly at a barrier before it
// sleeps, so the engine's threads sleep and wake at the end of every pass. `run` and `step`
// end it (the engine has the cores to itself); `live` keeps it, since there the engine
// shares the cores with the frames and often a browser (docs/performance.md).
void end_openmp_workers_of_this_thread();

class EngineSession {
 public:
  // At every sample step, on the engine thread, with the chain bookkeeping so far.
  using SampleHook = std::function<bool(const Simulation&, const ChainSample&, const ChainProgress&)>;

  // progress: the chain bookkeeping of a restored checkpoint (default: a fresh start,
  // whose initial state is observed as the first sample).
  explicit EngineSession(std::unique_ptr<Simulation> sim, ChainProgress progress = {},
                         SampleHook on_sample = nullptr);
  ~EngineSession();  // quits (after the queued commands) and joins
  EngineSession(const EngineSession&) = delete;
  EngineSession& operator=(const EngineSession&) = delete;

  // Queues a command; the future gets its reply. After Quit, commands are refused.
  std::future<SessionReply> submit(SessionCommand command);
  SessionReply call(SessionCommand command) { return submit(std::move(command)).get(); }
  // Quits after the queued commands, joins the engine thread and hands back the
  // simulation and its chain bookkeeping (for a run's summary). The session is over.
  struct End {
    std::unique_ptr<Simulation> sim;
    ChainProgress progress;
  };
  End finish();

  // Interrupts the command being run at the next step boundary (safe from any thread;
  // async-signal-safe: one atomic store). Cleared when the next command starts.
  void stop() { stop_.store(true); }

  // Settings fixed at construction (copied; safe from any thread).
  const Params& params() const { return params_; }
  const RunSetup& setup() const { return setup_; }
  std::string model_name() const { return model_; }

 private:
  struct Item {
    SessionCommand command;
    std::promise<SessionReply> reply;
  };
  void loop();
  SessionReply apply(SessionCommand& command);
  // Steps until `done` says so; handles blow-ups, stop() and the hook.
  template <class Done>
  void advance(SessionReply& r, Done done);
  void observe_current(bool sample);
  SessionStatus status() const;

  std::unique_ptr<Simulation> sim_;  // engine thread only (after construction)
  const Params params_;
  const RunSetup setup_;
  const std::string model_;
  ChainProgress progress_;
  SampleHook on_sample_;
  ChainRunOptions chain_options_;
  ChainGeometry geometry_;
  std::vector<std::pair<double, double>> history_;
  bool failed_ = false;
  std::string failure_;

  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool quitting_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace magchain
