#include "app/pipeline/engine_session.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <cmath>
#include <stdexcept>

#include "engine/checkpoint.hpp"

namespace magchain {

namespace {
template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

// A number in a message, 6 significant digits (as the engine's own messages).
std::string num(double x) { return fmt::format("{:.6g}", x); }
}  // namespace

void end_openmp_workers_of_this_thread() {
  omp_pause_resource(omp_pause_soft, omp_get_initial_device());
}

EngineSession::EngineSession(std::unique_ptr<Simulation> sim, ChainProgress progress, SampleHook on_sample)
    : sim_(std::move(sim)),
      params_(sim_->params()),
      setup_(sim_->setup()),
      model_(sim_->model_name()),
      progress_(std::move(progress)),
      on_sample_(std::move(on_sample)) {
  thread_ = std::thread([this] { loop(); });
}

EngineSession::End EngineSession::finish() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!quitting_) {
      Item item{session::Quit{}, {}};
      queue_.push_back(std::move(item));
      quitting_ = true;
    }
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  return End{std::move(sim_), std::move(progress_)};
}

// Quits the engine thread if finish() has not (the simulation goes with the session).
EngineSession::~EngineSession() { (void)finish(); }

std::future<SessionReply> EngineSession::submit(SessionCommand command) {
  Item item{std::move(command), {}};
  auto future = item.reply.get_future();
  {
    std::lock_guard<std::mutex> lock(m_);
    if (quitting_) {
      SessionReply r;
      r.ok = false;
      r.error = "the session has ended";
      item.reply.set_value(std::move(r));
      return future;
    }
    if (std::holds_alternative<session::Quit>(item.command)) quitting_ = true;
    queue_.push_back(std::move(item));
  }
  cv_.notify_one();
  return future;
}

void EngineSession::loop() {
  // A fresh start observes (and samples) the initial state, as run_chain does; a
  // restored one was sampled before its checkpoint.
  // A failure there (the sample's outputs cannot be written) is every command's reply.
  std::string start_error;
  if (!progress_.started) {
    observe_current(true);
    if (on_sample_) {
      const SimState& s = sim_->state();
      try {
        on_sample_(*sim_,
                   ChainSample{s.t, s.step, s.field_phase, geometry_, progress_.tracker.breakups(),
                               progress_.tracker.reattachments()},
                   progress_);
      } catch (const std::exception& e) {
        start_error = e.what();
      }
    }
  } else {
    geometry_ = analyze_chain(sim_->state().beads.x, sim_->state().beads.radius, sim_->state().field_phase,
                              breakup_threshold(*sim_));
  }
  for (;;) {
    Item item;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [&] { return !queue_.empty(); });
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    stop_.store(false);
    SessionReply r;
    try {
      if (!start_error.empty() && !std::holds_alternative<session::Quit>(item.command))
        throw std::runtime_error(start_error);
      r = apply(item.command);
    } catch (const std::exception& e) {
      r = SessionReply{};
      r.ok = false;
      r.error = e.what();
      r.status = status();
    }
    const bool quit = std::holds_alternative<session::Quit>(item.command);
    item.reply.set_value(std::move(r));
    if (quit) break;
  }
}

void EngineSession::observe_current(bool sample) {
  geometry_ = observe_chain(*sim_, chain_options_, progress_, sample);
  if (!sample) return;
  history_.emplace_back(sim_->state().t, geometry_.central_angle);
}

SessionStatus EngineSession::status() const {
  SessionStatus s;
  const SimState& st = sim_->state();
  s.t = st.t;
  s.step = st.step;
  s.field_phase = st.field_phase;
  s.omega = sim_->omega();
  s.omega_c_eq27 = setup_.omega_c_eq27;
  s.dt = setup_.dt;
  s.t_end = setup_.t_end;
  s.run_steps = setup_.steps;
  s.breakups = progress_.tracker.breakups();
  s.reattachments = progress_.tracker.reattachments();
  s.failed = failed_;
  s.stats = sim_->stats();
  return s;
}

template <class Done>
void EngineSession::advance(SessionReply& r, Done done) {
  if (failed_) {
    r.ok = false;
    r.error = "the simulation failed earlier (" + failure_ + "); it cannot step on";
    return;
  }
  while (!done()) {
    if (stop_.load()) {
      r.interrupted = true;
      return;
    }
    try {
      sim_->step();
    } catch (const SimulationError& e) {
      failed_ = true;
      failure_ = e.what();
      r.failure = failure_;
      r.ok = false;
      r.error = std::string("the run failed: ") + e.what();
      return;
    }
    ++r.steps_taken;
    const bool sample = is_sample_step(*sim_);
    observe_current(sample);
    if (sample && on_sample_) {
      const SimState& s = sim_->state();
      const ChainSample cs{s.t, s.step, s.field_phase, geometry_, progress_.tracker.breakups(),
                           progress_.tracker.reattachments()};
      if (!on_sample_(*sim_, cs, progress_)) {
        r.interrupted = true;
        return;
      }
    }
  }
}

SessionReply EngineSession::apply(SessionCommand& command) {
  SessionReply r;
  std::visit(
      Overload{
          [&](session::Step& c) {
            if (c.n < 0) {
              r.ok = false;
              r.error = "step: the count must be >= 0, got " + std::to_string(c.n);
              return;
            }
            if (static_cast<double>(c.n) > max_run_steps()) {
              r.ok = false;
              r.error = "step: " + std::to_string(c.n) + " steps is more than 1e11, the most a run may take";
              return;
            }
            const std::int64_t n = c.n;
            advance(r, [&] { return r.steps_taken >= n; });
          },
          [&](session::RunTo& c) {
            if (!std::isfinite(c.t)) {
              r.ok = false;
              r.error = "run-to: the time must be a finite number";
              return;
            }
            // As `run` refuses such a run length: a typo in T would step on for days.
            if (const double ahead = (c.t - sim_->state().t) / setup_.dt; ahead > max_run_steps()) {
              r.ok = false;
              r.error = fmt::format("run-to: T = {} is {:.3g} steps of dt = {} ahead: more than 1e11, the most a "
                                    "run may take", num(c.t), ahead, num(setup_.dt));
              return;
            }
            const double target = c.t - 0.5 * setup_.dt;
            advance(r, [&] { return sim_->state().t >= target; });
          },
          [&](session::SetOmega& c) {
            double w = c.value;
            const char* key = c.ratio ? "omega_ratio" : "omega";
            if (c.ratio) {
              if (!std::isfinite(setup_.omega_c_eq27)) {
                r.ok = false;
                r.error = "omega_ratio: Eq. 27's critical frequency is undefined for this scenario "
                          "(fewer than 2 beads, or no binding forces); set omega instead";
                return;
              }
              w = c.value * setup_.omega_c_eq27;
            }
            if (!std::isfinite(w) || w < 0) {
              r.ok = false;
              r.error = std::string(key) + ": must be a finite number >= 0, got " + num(c.value);
              return;
            }
            if (w * setup_.dt > max_rotation_per_step()) {
              r.ok = false;
              r.error = std::string(key) + ": too fast for the time step: omega*dt = " + num(w * setup_.dt) +
                        " rad per step, at most 2 pi/20 = 0.314 (omega <= " +
                        num(max_rotation_per_step() / setup_.dt) + ")";
              return;
            }
            sim_->set_omega(w);
          },
          [&](session::Snapshot&) {
            r.snapshot = sim_->snapshot();
            r.geometry = geometry_;
            r.history.swap(history_);
          },
          [&](session::Checkpoint&) { r.checkpoint = save_checkpoint(*sim_, progress_); },
          [&](session::Status&) {},
          [&](session::Quit&) {},
      },
      command);
  r.status = status();
  return r;
}

}  // namespace magchain
