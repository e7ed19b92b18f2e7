// The session of `magchain live`: the engine thread (app/pipeline/engine_session, with the
// run's recorder as its sample hook, as in `run`) and, on the calling thread, the render
// loop that owns the GL context: it feeds the browser's events to the Dear ImGui panel
// (app/live/live_panel), renders the newest state with the panel, publishes the frame
// (app/live/live_frames) and applies the panel's controls to the engine between steps.
// Every control that changes the state is written to DIR/commands.txt in `magchain step`'s
// language ("step N" for the steps between controls), so `step` fed that file reproduces
// the session bit for bit.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <fstream>
#include <future>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/live/jpeg_frame.hpp"
#include "app/live/live_frames.hpp"
#include "app/live/live_input.hpp"
#include "app/live/live_panel.hpp"
#include "app/pipeline/engine_session.hpp"
#include "app/pipeline/frame_pipeline.hpp"
#include "render/renderer.hpp"

namespace magchain {

struct RunPlan;
class RunRecorder;

struct LiveConfig {
  int samples_per_frame = 1;     // samples the engine advances per frame while running
  std::int64_t frame_steps = 0;  // base steps per frame instead (0: samples_per_frame samples)
  double max_fps = 30;  // frames for the engine's progress at most this often (input: at once)
  bool start_paused = false;
  int jpeg_quality = 85;
  std::string replay_command;  // the `magchain step ...` line that replays commands.txt
  bool panel = true;           // false (--no-panel): the frame without the panel, view only
  bool lossless = false;       // (--lossless) the page takes PNG frames: no JPEG is encoded
};

// Wakes the render loop (an input batch came).
class Doorbell {
 public:
  void ring();
  void wait(std::chrono::milliseconds timeout);

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool rung_ = false;
};

class LiveSession {
 public:
  LiveSession(RunPlan& plan, RunRecorder& recorder, LiveFrames& frames, LiveInputQueue& input,
              Doorbell& bell, LiveConfig config);
  ~LiveSession();
  // The render loop until `stop`; then the engine finished, the recording closed
  // (series, stream, summary.json, DIR/final.mcp). The exit code.
  int run(const std::atomic<bool>& stop);

 private:
  struct Pending {  // controls asked for while the engine was stepping
    std::int64_t samples = 0;
    std::optional<double> omega_ratio, run_to;
    bool save = false;
    bool any() const { return samples > 0 || omega_ratio || run_to || save; }
  };
  // A chunk of steps queued on the engine and the snapshot right after it. While running,
  // up to kDepth are queued, so the engine steps on while a frame is rendered.
  struct InFlight {
    std::future<SessionReply> step, snapshot;
    bool run_to = false;
  };
  static constexpr std::size_t kDepth = 2;
  void render_frame();
  void take_actions(const PanelActions& a);
  void apply_pending();
  void collect(SessionReply r);
  using Clock = std::chrono::steady_clock;
  void start();          // the renderer, the panel, the clip writer, the first snapshot
  void turn();           // one turn of the render loop
  bool collect_ready();  // the queued steps done so far; whether there were any
  int finish();          // the end (run's last part)
  void submit(session::Step step);
  void take_snapshot(SessionReply snap);
  void log_control(const std::string& line, const std::string& why);
  void flush_steps();
  void save_checkpoint(const std::string& path);
  nlohmann::json ui_json() const;
  PanelState panel_state() const;

  RunPlan& plan_;
  RunRecorder& recorder_;
  LiveFrames& frames_;
  LiveInputQueue& input_;
  Doorbell& bell_;
  LiveConfig config_;
  std::unique_ptr<EngineSession> engine_;
  std::unique_ptr<Renderer> renderer_;
  Image spare_;        // a published frame's buffer, back for the next one
  JpegEncoder jpeg_;  // the frames' compressor, kept
  std::unique_ptr<LivePanel> panel_;
  FrameInfo base_;
  SessionReply last_;  // the newest snapshot and its status
  std::deque<InFlight> in_flight_;
  bool running_ = false, dirty_ = true;
  std::int64_t frame_steps_ = 0;
  Pending pending_;
  std::int64_t unlogged_steps_ = 0;
  std::ofstream log_;
  std::string message_;
  std::int64_t frames_rendered_ = 0;
  int settle_frames_ = 0;
  Clock::time_point rate_t0_, last_frame_;
  std::int64_t rate_step0_ = 0;
  double steps_per_second_ = 0;
  double render_ms_ = 0, encode_ms_ = 0;  // of the last frame
  // The clip: PNG frames of what the page shows, written by a thread of their own.
  struct ClipFrame {
    std::int64_t index;
    Image image;
  };
  bool recording_ = false;
  std::int64_t clip_frames_ = 0, clip_dropped_ = 0, last_clip_step_ = -1;
  BoundedQueue<ClipFrame> clip_{8};
  std::thread clip_writer_;
};

}  // namespace magchain
