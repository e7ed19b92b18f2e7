// The session of `magchain live STREAM`: a recorded state stream played back in the
// browser, with no engine. On the calling thread (which owns the GL context) it feeds the
// browser's events to the playback panel (app/live/playback_panel), reads the frame asked
// for from the stream, renders it with the FrameInfo and theta(t) history that
// `play --out` gives the same frame (app/play/stream_view: the render scenario, the
// frame's geometry; the plot holds every frame up to the one shown, rebuilt when seeking
// back), and publishes it (app/live/live_frames). A stream still being written is looked
// at again five times a second: its new frames become reachable as they appear.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/live/jpeg_frame.hpp"
#include "app/live/live_frames.hpp"
#include "app/live/live_input.hpp"
#include "app/live/playback_panel.hpp"
#include "engine/chain_diagnostics.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "render/renderer.hpp"

namespace magchain {

class Doorbell;

struct PlaybackConfig {
  std::string stream_path;  // for messages
  double fps = 10;          // frames per second while playing
  bool start_paused = false;
  bool panel = true;      // false: the frame without the panel (view only)
  bool lossless = false;  // the page takes PNG frames: no JPEG is encoded
  int jpeg_quality = 85;
  std::int64_t start_frame = 0;  // the frame shown first
};

class PlaybackSession {
 public:
  PlaybackSession(stream::StateStreamReader& reader, RenderSettings look, FrameInfo base,
                  LiveFrames& frames, LiveInputQueue& input, Doorbell& bell, PlaybackConfig config);
  // The render loop until `stop`, or until a frame of a finished stream does not read
  // back (the error printed as `play` prints it). The exit code (0, or 2 for that).
  int run(const std::atomic<bool>& stop);

 private:
  using Clock = std::chrono::steady_clock;
  void start();
  void turn();
  // Reads frame k and makes it the one shown; false (code_ or message_ set) when it does
  // not read back.
  bool show(std::int64_t k);
  void poll_stream();  // a stream still being written: its new frames
  void render_frame();
  void take_actions(const PlaybackActions& a);
  void advance();  // playing: the next frame when it is due
  std::int64_t reachable() const;
  nlohmann::json ui_json() const;
  PlaybackState panel_state() const;

  stream::StateStreamReader& r_;
  RenderSettings look_;
  FrameInfo base_;
  LiveFrames& frames_;
  LiveInputQueue& input_;
  Doorbell& bell_;
  PlaybackConfig config_;
  std::unique_ptr<Renderer> renderer_;
  Image spare_;        // a published frame's buffer, back for the next one
  JpegEncoder jpeg_;  // the frames' compressor, kept
  std::unique_ptr<PlaybackPanel> panel_;
  // (t, theta) of frames 0, 1, ...: the theta(t) plot's points, read once.
  std::vector<std::pair<double, double>> theta_;
  std::size_t plotted_ = 0;  // frames 0..plotted_-1 are in the renderer's plot
  std::int64_t frame_ = -1;  // the frame shown
  Snapshot snapshot_;
  ChainGeometry geometry_;
  std::int64_t limit_ = -1;  // frames from here on do not read back (-1: none such)
  bool playing_ = false, dirty_ = true, ended_ = false, growing_ = false;
  int code_ = 0;
  double fps_ = 10;
  std::string message_;
  int settle_frames_ = 0;
  std::int64_t frames_rendered_ = 0;
  double render_ms_ = 0;
  Clock::time_point next_tick_, last_frame_, last_poll_;
};

}  // namespace magchain
