#include "app/live/live_session.hpp"

#include <fmt/core.h>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "app/live/jpeg_frame.hpp"
#include "app/record/run_output.hpp"
#include "app/record/run_recorder.hpp"
#include "app/resume/checkpoint_file.hpp"
#include "app/run/run_plan.hpp"
#include "engine/chain_run.hpp"
#include "engine/core_loan.hpp"
#include "engine/model_traits.hpp"

namespace magchain {

void Doorbell::ring() {
  {
    std::lock_guard<std::mutex> lock(m_);
    rung_ = true;
  }
  cv_.notify_one();
}

void Doorbell::wait(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_for(lock, timeout, [&] { return rung_; });
  rung_ = false;
}

LiveSession::LiveSession(RunPlan& plan, RunRecorder& recorder, LiveFrames& frames,
                         LiveInputQueue& input, Doorbell& bell, LiveConfig config)
    : plan_(plan),
      recorder_(recorder),
      frames_(frames),
      input_(input),
      bell_(bell),
      config_(std::move(config)) {
  base_ = run_frame_info(plan);
  const std::string log_path = plan.dir + "/commands.txt";
  log_.open(log_path, std::ios::trunc);
  if (!log_) throw std::runtime_error(log_path + ": cannot write the command log");
  log_ << "# The controls of a `magchain live` session that changed the state, in the language\n"
       << "# of `magchain step`; replay it with:\n#   " << config_.replay_command
       << " < commands.txt\n";
  log_.flush();
  engine_ = std::make_unique<EngineSession>(
      std::move(plan.sim), std::move(plan.progress),
      [&recorder](const Simulation& sim, const ChainSample& sample, const ChainProgress& chain) {
        return recorder.on_sample(sim, sample, chain);
      });
}

LiveSession::~LiveSession() {
  clip_.close();
  if (clip_writer_.joinable()) clip_writer_.join();
}

void LiveSession::take_snapshot(SessionReply snap) {
  for (const auto& [t, theta] : snap.history) renderer_->add_history(t, theta);
  snap.history.clear();
  last_ = std::move(snap);
  dirty_ = true;
}

void LiveSession::submit(session::Step step) {
  InFlight f;
  f.step = engine_->submit(step);
  f.snapshot = engine_->submit(session::Snapshot{});
  in_flight_.push_back(std::move(f));
}

void LiveSession::collect(SessionReply r) {
  unlogged_steps_ += r.steps_taken;
  if (!r.ok) {
    message_ = r.error;
    running_ = false;
  }
}

void LiveSession::flush_steps() {
  if (unlogged_steps_ > 0) log_ << "step " << unlogged_steps_ << "\n";
  unlogged_steps_ = 0;
  log_.flush();
}

void LiveSession::log_control(const std::string& line, const std::string& why) {
  flush_steps();
  const SessionStatus& s = last_.status;
  log_ << fmt::format("# t = {:.17g}, step {}: {}\n", s.t, s.step, why);
  if (!line.empty()) log_ << line << "\n";
  log_.flush();
}

void LiveSession::save_checkpoint(const std::string& path) {
  const SessionReply r = engine_->call(session::Checkpoint{});
  if (!r.ok) throw std::runtime_error(r.error);
  write_checkpoint_file(path, {plan_.sc.effective, r.checkpoint});
}

PanelState LiveSession::panel_state() const {
  PanelState p;
  const SessionStatus& s = last_.status;
  p.t = s.t;
  p.t_end = s.t_end;
  p.step = s.step;
  p.omega_ratio = s.omega / s.omega_c_eq27;
  p.paused = !running_;
  p.busy = !in_flight_.empty();
  p.breakups = s.breakups;
  p.reattachments = s.reattachments;
  p.fragments = last_.geometry.fragments;
  p.recording = recording_;
  p.recorded = clip_frames_;
  p.message = message_;
  return p;
}

nlohmann::json LiveSession::ui_json() const {
  using json = nlohmann::json;
  const json widgets = widget_listing(panel_->widgets());
  const SessionStatus& s = last_.status;
  const ChainGeometry& g = last_.geometry;
  const RenderSettings& look = renderer_->settings();
  auto finite = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"width", look.width},
          {"height", look.height},
          {"view", look.view},
          {"widgets", widgets},
          {"engine",
           {{"step", s.step},
            {"t", s.t},
            {"omega", s.omega},
            {"omega_c", finite(s.omega_c_eq27)},
            {"omega_ratio", finite(s.omega / s.omega_c_eq27)},
            {"dt", s.dt},
            {"sample_every", engine_->setup().sample_every},
            {"paused", !running_},
            {"busy", !in_flight_.empty()},
            {"failed", s.failed},
            {"breakups", s.breakups},
            {"reattachments", s.reattachments},
            {"frame_step", last_.snapshot.step},
            {"fragments", g.fragments},
            {"central_angle", finite(g.central_angle)},
            {"max_gap", finite(g.max_gap)},
            {"min_gap", finite(g.min_gap)}}},
          {"samples_per_frame", panel_->samples_per_frame()},
          {"frame_steps", frame_steps_},
          {"frames_rendered", frames_rendered_},
          {"render_ms", render_ms_},
          {"jpeg_ms", encode_ms_},
          {"recording", recording_},
          {"clip_frames", clip_frames_},
          {"clip_dropped", clip_dropped_},
          {"message", message_}};
}

void LiveSession::render_frame() {
  FrameInfo info = base_;
  info.central_angle = last_.geometry.central_angle;
  info.fragments = last_.geometry.fragments;
  info.steps_per_second = steps_per_second_;
  const auto t0 = Clock::now();
  Image img = std::move(spare_);  // the last frame no reader holds, its buffer reused
  std::vector<std::uint8_t> jpeg;
  Clock::time_point t1;
  {
    // The frame's CPU work takes a core from the engine's passes meanwhile (a render
    // thread preempting one engine thread would stall the other at the pass's end).
    CoreLoan loan;
    renderer_->render_into(img, last_.snapshot, info);
    t1 = Clock::now();
    if (!config_.lossless) jpeg = jpeg_.encode(img, config_.jpeg_quality);
  }
  ++frames_rendered_;
  render_ms_ = 1e3 * std::chrono::duration<double>(t1 - t0).count();
  encode_ms_ = 1e3 * std::chrono::duration<double>(Clock::now() - t1).count();
  if (recording_ && last_.snapshot.step != last_clip_step_) {
    last_clip_step_ = last_.snapshot.step;
    ClipFrame f{clip_frames_, img};
    if (clip_.try_push(f))
      ++clip_frames_;
    else
      ++clip_dropped_;
  }
  spare_ = frames_.publish(std::move(jpeg), std::move(img), last_.snapshot.step,
                           last_.snapshot.t, ui_json());
}

void LiveSession::take_actions(const PanelActions& a) {
  if (!a.any()) return;
  dirty_ = true;
  if (a.toggle_run) {
    running_ = !running_;
    if (!running_)
      for (const InFlight& f : in_flight_)
        if (f.run_to) engine_->stop();
  }
  if (a.step_sample) pending_.samples += 1;
  if (a.step_frame) pending_.samples += panel_->samples_per_frame();
  if (a.omega_ratio) pending_.omega_ratio = a.omega_ratio;
  if (a.run_to) pending_.run_to = a.run_to;
  if (a.save) pending_.save = true;
  if (a.record) {
    recording_ = *a.record;
    message_ = recording_ ? fmt::format("recording PNG frames into {}/clip", plan_.dir)
                          : fmt::format("{} PNG frames in {}/clip", clip_frames_, plan_.dir);
  }
  if (a.samples_per_frame) frame_steps_ = 0;  // the slider takes over from --frame-steps
  if (a.look_changed) renderer_->set_settings(panel_->look());
}

void LiveSession::apply_pending() {
  if (pending_.omega_ratio) {
    const double v = *pending_.omega_ratio;
    pending_.omega_ratio.reset();
    const SessionReply r = engine_->call(session::SetOmega{v, true});
    last_.status = r.status;
    if (r.ok)
      log_control(fmt::format("set omega_ratio {:.17g}", v), "the omega/w_c slider");
    else
      message_ = r.error;
    dirty_ = true;
  }
  if (pending_.save) {
    pending_.save = false;
    const std::string name = fmt::format("checkpoint_{:09d}.mcp", last_.status.step);
    try {
      save_checkpoint(plan_.dir + "/" + name);
      message_ = "saved " + name;
      log_control("", "saved " + name + " (run --resume or step continue it)");
    } catch (const std::exception& e) {
      message_ = std::string("save: ") + e.what();
    }
    dirty_ = true;
  }
  const std::int64_t every = engine_->setup().sample_every;
  if (pending_.run_to) {
    InFlight f;
    f.step = engine_->submit(session::RunTo{*pending_.run_to});
    f.snapshot = engine_->submit(session::Snapshot{});
    f.run_to = true;
    in_flight_.push_back(std::move(f));
    pending_.run_to.reset();
  } else if (pending_.samples > 0) {
    submit(session::Step{pending_.samples * every});
    pending_.samples = 0;
  }
}

void LiveSession::start() {
  renderer_ = std::make_unique<Renderer>(plan_.sc.render);
  panel_ = std::make_unique<LivePanel>(plan_.sc.render, config_.samples_per_frame);
  if (config_.panel)
    renderer_->set_panel(
        {[this](ImGuiIO& io) { panel_->feed(io); }, [this] { panel_->build(panel_state()); }});
  running_ = !config_.start_paused;
  const std::string clip_dir = plan_.dir + "/clip";
  clip_writer_ = std::thread([this, clip_dir] {
    while (auto f = clip_.pop()) {
      try {
        std::filesystem::create_directories(clip_dir);
        write_png(fmt::format("{}/frame_{:06d}.png", clip_dir, f->index), f->image);
      } catch (const std::exception& e) {
        fmt::print(stderr, "warning: clip: {}\n", e.what());
      }
    }
  });
  take_snapshot(engine_->call(session::Snapshot{}));
  frame_steps_ = config_.frame_steps;
  rate_t0_ = Clock::now();
  rate_step0_ = last_.status.step;
  last_frame_ = Clock::now() - std::chrono::seconds(1);
}

bool LiveSession::collect_ready() {
  bool progressed = false;
  while (!in_flight_.empty() && in_flight_.front().snapshot.wait_for(std::chrono::seconds(0)) ==
                                    std::future_status::ready) {
    InFlight f = std::move(in_flight_.front());
    in_flight_.pop_front();
    collect(f.step.get());
    take_snapshot(f.snapshot.get());
    progressed = true;
  }
  if (progressed) {
    const double dt = std::chrono::duration<double>(Clock::now() - rate_t0_).count();
    if (dt > 0.5) {
      steps_per_second_ = static_cast<double>(last_.status.step - rate_step0_) / dt;
      rate_t0_ = Clock::now();
      rate_step0_ = last_.status.step;
    }
  }
  return progressed;
}

void LiveSession::turn() {
  const bool progressed = collect_ready();
  // Controls wait for the queued steps to finish: they apply between steps, in order.
  if (in_flight_.empty()) apply_pending();
  const std::int64_t every = engine_->setup().sample_every;
  while (running_ && !pending_.any() && in_flight_.size() < kDepth && !last_.status.failed)
    submit(session::Step{frame_steps_ > 0 ? frame_steps_ : panel_->samples_per_frame() * every});
  const std::vector<LiveEvent> events = input_.take();
  if (!events.empty()) panel_->queue(events);
  // Two frames more after input: a popup (a combo's list) is placed in its second frame,
  // and /ui.json lists where its items are then.
  const bool input = panel_->input_pending() || !events.empty();
  if (input) settle_frames_ = 2;
  // Nobody asking for frames: after the first (which lists the widgets) none are made
  // for the engine's progress (the listing is kept current five times a second).
  const double since = std::chrono::duration<double>(Clock::now() - last_frame_).count();
  if (!frames_.watched(2.0) && frames_rendered_ > 0 && (dirty_ || progressed) && !input &&
      settle_frames_ == 0) {
    if (since >= 0.2) {
      frames_.update_ui(ui_json());
      last_frame_ = Clock::now();
    }
    dirty_ = true;  // drawn once someone asks
    bell_.wait(std::chrono::milliseconds(in_flight_.empty() ? 20 : 2));
    return;
  }
  // The engine's progress is shown at most max_fps times a second (the engine steps on
  // meanwhile; the frame shows its newest state); input is answered at once.
  const bool due = config_.max_fps <= 0 || since >= 1.0 / config_.max_fps;
  if (input || settle_frames_ > 0 || ((dirty_ || progressed) && due)) {
    if (!input && settle_frames_ > 0) --settle_frames_;
    dirty_ = false;
    last_frame_ = Clock::now();
    render_frame();
    take_actions(panel_->take_actions());
  } else {
    bell_.wait(std::chrono::milliseconds(in_flight_.empty() && !dirty_ ? 20 : 2));
  }
}

int LiveSession::run(const std::atomic<bool>& stop) {
  start();
  while (!stop.load()) turn();
  return finish();
}

int LiveSession::finish() {
  // The end: the step in flight finished, the command log completed, the last state saved.
  running_ = false;
  for (InFlight& f : in_flight_) {
    collect(f.step.get());
    take_snapshot(f.snapshot.get());
  }
  in_flight_.clear();
  flush_steps();
  int code = 0;
  try {
    save_checkpoint(plan_.dir + "/final.mcp");
    log_control("", "the end; final.mcp holds this state");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: final.mcp: {}\n", e.what());
    code = 1;
  }
  clip_.close();
  if (clip_writer_.joinable()) clip_writer_.join();
  const SessionStatus status = last_.status;
  EngineSession::End end = engine_->finish();
  engine_.reset();
  renderer_.reset();
  plan_.sim = std::move(end.sim);
  plan_.progress = std::move(end.progress);
  const ChainRunResult r = chain_run_result(*plan_.sim, ChainRunOptions{}, plan_.progress,
                                            plan_.sim->state().step >= plan_.sim->setup().steps,
                                            status.failed ? message_ : std::string());
  recorder_.finish_series();
  auto summary = run_summary(*plan_.sim, r, recorder_.wall_seconds(), false);
  const InputCounts c = input_.counts();
  summary["live"] = {{"frames_rendered", frames_rendered_},
                     {"clip_frames", clip_frames_},
                     {"clip_dropped", clip_dropped_},
                     {"events_accepted", c.accepted},
                     {"events_dropped",
                      {{"malformed", c.malformed},
                       {"out_of_frame", c.out_of_frame},
                       {"unknown_key", c.unknown_key},
                       {"flood", c.flood},
                       {"refused", c.refused}}}};
  recorder_.close(summary);
  write_file_atomically(
      plan_.dir + "/summary.json",
      summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return code;
}

}  // namespace magchain
