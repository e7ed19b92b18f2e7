#include "app/live/playback_session.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "app/commands/commands.hpp"
#include "app/live/jpeg_frame.hpp"
#include "app/live/live_session.hpp"
#include "app/play/stream_view.hpp"

namespace magchain {

PlaybackSession::PlaybackSession(stream::StateStreamReader& reader, RenderSettings look,
                                 FrameInfo base, LiveFrames& frames, LiveInputQueue& input,
                                 Doorbell& bell, PlaybackConfig config)
    : r_(reader),
      look_(std::move(look)),
      base_(base),
      frames_(frames),
      input_(input),
      bell_(bell),
      config_(std::move(config)) {
  fps_ = std::clamp(config_.fps, PlaybackPanel::kMinFps, PlaybackPanel::kMaxFps);
}

std::int64_t PlaybackSession::reachable() const {
  const auto n = static_cast<std::int64_t>(r_.frames());
  return limit_ >= 0 ? std::min(limit_, n) : n;
}

bool PlaybackSession::show(std::int64_t k) {
  // As `play --out` renders frame k: the frame read whole, then the theta(t) plot of
  // every frame up to it (the bead part of the frames before, the frame's own angle).
  std::size_t reading = static_cast<std::size_t>(k);
  bool read_whole = false;
  try {
    stream::StreamFrame f = r_.read(reading);
    read_whole = true;
    for (reading = theta_.size(); reading < static_cast<std::size_t>(k); ++reading) {
      const Snapshot bs = r_.read_beads(reading).snapshot;
      theta_.emplace_back(bs.t, frame_geometry(bs, base_).central_angle);
    }
    geometry_ = frame_geometry(f.snapshot, base_);
    if (theta_.size() == static_cast<std::size_t>(k))
      theta_.emplace_back(f.snapshot.t, geometry_.central_angle);
    snapshot_ = std::move(f.snapshot);
  } catch (const stream::StreamError& e) {
    const std::string plot =
        read_whole ? fmt::format(" (read for the theta(t) plot of frame {})", k) : std::string();
    if (r_.indexed()) {
      // A frame the closed stream lists that does not read back: bad input, as in `play`.
      fmt::print(stderr, "error: {}: {}{}; the playback ends\n", config_.stream_path, e.what(),
                 plot);
      code_ = kExitBadInput;
      ended_ = true;
    } else {
      // A stream without its index (being written, or cut off): it plays up to there.
      fmt::print(stderr, "warning: {}: {}{}; frames from {} on are not shown\n",
                 config_.stream_path, e.what(), plot, reading);
      message_ = fmt::format("frame {} does not read back: {}", reading, e.what());
      limit_ = static_cast<std::int64_t>(reading);
      playing_ = false;
      dirty_ = true;
    }
    return false;
  }
  frame_ = k;
  const auto upto = static_cast<std::size_t>(k) + 1;
  if (plotted_ > upto) {  // back: the plot rebuilt up to frame k
    renderer_->clear_history();
    plotted_ = 0;
  }
  for (; plotted_ < upto; ++plotted_)
    renderer_->add_history(theta_[plotted_].first, theta_[plotted_].second);
  dirty_ = true;
  return true;
}

void PlaybackSession::poll_stream() {
  if (r_.indexed() || limit_ >= 0) {
    growing_ = false;
    return;
  }
  const auto now = Clock::now();
  if (now - last_poll_ < std::chrono::milliseconds(200)) return;
  last_poll_ = now;
  // Whether the writer is gone, asked before looking: what it wrote before it went is
  // still read by this refresh.
  const bool writer_gone = !r_.writer_alive();
  if (r_.refresh() > 0) dirty_ = true;  // the slider's range and the panel's count
  const bool growing = !r_.indexed() && !writer_gone;
  if (growing != growing_) dirty_ = true;
  growing_ = growing;
}

PlaybackState PlaybackSession::panel_state() const {
  PlaybackState p;
  p.frame = std::max<std::int64_t>(frame_, 0);
  p.frames = reachable();
  p.t = snapshot_.t;
  p.step = snapshot_.step;
  p.playing = playing_;
  p.growing = growing_;
  p.fps = fps_;
  p.message = message_;
  return p;
}

nlohmann::json PlaybackSession::ui_json() const {
  const RenderSettings& look = renderer_->settings();
  const WidgetRect win = config_.panel ? panel_->window_rect() : WidgetRect{};
  return {{"mode", "playback"},
          {"frame", frame_},
          {"frames", reachable()},
          {"t", snapshot_.t},
          {"step", snapshot_.step},
          {"playing", playing_},
          {"growing", growing_},
          {"fps", fps_},
          {"width", look.width},
          {"height", look.height},
          {"view", look.view},
          {"panel", config_.panel},
          {"panel_rect", {{"x0", win.x0}, {"y0", win.y0}, {"x1", win.x1}, {"y1", win.y1}}},
          {"widgets", widget_listing(panel_->widgets())},
          {"fragments", geometry_.fragments},
          {"central_angle", std::isfinite(geometry_.central_angle)
                                ? nlohmann::json(geometry_.central_angle)
                                : nlohmann::json(nullptr)},
          {"frames_rendered", frames_rendered_},
          {"render_ms", render_ms_},
          {"message", message_}};
}

void PlaybackSession::render_frame() {
  FrameInfo info = base_;  // as play_frame gives it (steps/s: none, the overlay shows "--")
  info.central_angle = geometry_.central_angle;
  info.fragments = geometry_.fragments;
  const auto t0 = Clock::now();
  Image img = std::move(spare_);  // the last frame no reader holds, its buffer reused
  renderer_->render_into(img, snapshot_, info);
  render_ms_ = 1e3 * std::chrono::duration<double>(Clock::now() - t0).count();
  ++frames_rendered_;
  std::vector<std::uint8_t> jpeg;
  if (!config_.lossless) jpeg = jpeg_.encode(img, config_.jpeg_quality);
  spare_ = frames_.publish(std::move(jpeg), std::move(img), snapshot_.step, snapshot_.t,
                           ui_json());
}

void PlaybackSession::take_actions(const PlaybackActions& a) {
  if (!a.any()) return;
  dirty_ = true;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps_));
  if (a.toggle_play) {
    // Play at the last frame of a finished stream starts from the first.
    if (!playing_ && frame_ + 1 >= reachable() && !growing_) show(0);
    playing_ = !playing_;
    next_tick_ = Clock::now() + period;
  }
  if (a.back || a.forward) playing_ = false;  // a step shows one frame and stays there
  if (a.back && frame_ > 0) show(frame_ - 1);
  if (a.forward && frame_ + 1 < reachable()) show(frame_ + 1);
  if (a.seek) {
    const std::int64_t k = std::clamp<std::int64_t>(*a.seek, 0, reachable() - 1);
    if (k != frame_) show(k);
  }
  if (a.fps) fps_ = std::clamp(*a.fps, PlaybackPanel::kMinFps, PlaybackPanel::kMaxFps);
  if (a.look_changed) renderer_->set_settings(panel_->look());
}

void PlaybackSession::advance() {
  if (!playing_ || frame_ < 0) return;
  const auto now = Clock::now();
  if (now < next_tick_) return;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps_));
  if (frame_ + 1 < reachable()) {
    show(frame_ + 1);
    next_tick_ += period;
    if (next_tick_ < now) next_tick_ = now + period;  // behind (a slow frame): no burst
  } else if (!growing_) {
    playing_ = false;  // the end of the stream
    dirty_ = true;
  }
}

void PlaybackSession::start() {
  renderer_ = std::make_unique<Renderer>(look_);
  panel_ = std::make_unique<PlaybackPanel>(look_, fps_);
  if (config_.panel)
    renderer_->set_panel(
        {[this](ImGuiIO& io) { panel_->feed(io); }, [this] { panel_->build(panel_state()); }});
  playing_ = !config_.start_paused;
  last_poll_ = Clock::now() - std::chrono::seconds(1);
  poll_stream();
  if (reachable() > 0) show(std::min(config_.start_frame, reachable() - 1));
  next_tick_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(1.0 / fps_));
  last_frame_ = Clock::now() - std::chrono::seconds(1);
}

void PlaybackSession::turn() {
  poll_stream();
  if (frame_ < 0) {  // a stream being written that has no frame yet
    if (reachable() > 0) show(0);
    if (frame_ < 0) {
      bell_.wait(std::chrono::milliseconds(50));
      return;
    }
  }
  advance();
  if (ended_) return;
  const std::vector<LiveEvent> events = input_.take();
  if (!events.empty()) panel_->queue(events);
  // Two frames more after input: a popup (a combo's list) is placed in its second frame.
  const bool input = panel_->input_pending() || !events.empty();
  if (input) settle_frames_ = 2;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_frame_).count();
  if (!frames_.watched(2.0) && frames_rendered_ > 0 && !input && settle_frames_ == 0 && dirty_ &&
      since < 0.2) {
    // Nobody asking for frames: they are drawn five times a second at most (the listing,
    // the widgets' rectangles and labels, stays current for /ui.json).
    bell_.wait(std::chrono::milliseconds(10));
    return;
  }
  if (input || settle_frames_ > 0 || dirty_) {
    if (!input && settle_frames_ > 0) --settle_frames_;
    dirty_ = false;
    last_frame_ = now;
    render_frame();
    take_actions(panel_->take_playback_actions());
  } else {
    // Until the next frame is due (input rings the bell), 20 ms at most.
    auto wait = std::chrono::milliseconds(20);
    if (playing_)
      wait = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(next_tick_ - now),
                        std::chrono::milliseconds(1), wait);
    bell_.wait(wait);
  }
}

int PlaybackSession::run(const std::atomic<bool>& stop) {
  start();
  while (!stop.load() && !ended_) turn();
  return code_;
}

}  // namespace magchain
