// The control panel of `magchain live STREAM` (a playback of a recorded stream): Play /
// Pause (also the space key), one frame back, one frame forward, a seek slider over the
// stream's frames, the playback speed (frames per second) and the live panel's look
// controls (view, slab, colour map, colour scale, overlay). Like the live panel it knows
// nothing of HTTP, the stream or the engine: it is fed input events and the playback's
// state, lists its widgets' rectangles after each frame, and hands back what was asked.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "app/live/live_panel.hpp"

namespace magchain {

// What the playback panel shows (the session's state before the frame).
struct PlaybackState {
  std::int64_t frame = 0, frames = 0;  // the frame shown, the frames reachable (0..frames-1)
  double t = 0;
  std::int64_t step = 0;
  bool playing = false;
  bool growing = false;  // the stream is still being written: more frames may come
  double fps = 10;
  std::string message;
};

// What the person asked for in this frame.
struct PlaybackActions {
  bool toggle_play = false, back = false, forward = false;
  std::optional<std::int64_t> seek;  // the seek slider's new frame
  std::optional<double> fps;
  bool look_changed = false;  // view, slab, colour map, scale or overlay (look())
  bool any() const { return toggle_play || back || forward || seek || fps || look_changed; }
};

class PlaybackPanel : public LivePanel {
 public:
  static constexpr double kMinFps = 0.5, kMaxFps = 60;
  PlaybackPanel(RenderSettings look, double fps);

  // Between NewFrame and Render: the window and its widgets.
  void build(const PlaybackState& state);
  PlaybackActions take_playback_actions();
  // The panel window's rectangle in the last frame (frame pixels; all 0 before the first):
  // the rest of the frame is the view alone.
  const WidgetRect& window_rect() const { return window_; }

 private:
  int seek_ = 0;
  bool seek_dragging_ = false;
  float fps_ = 10;
  PlaybackActions playback_;
  WidgetRect window_;
};

}  // namespace magchain
