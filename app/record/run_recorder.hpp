// What a run writes while it goes, on the engine thread at every sample: the series
// (series.csv, and bonds.csv for beads), the state stream (run.mcs) with an exact
// checkpoint every output.checkpoint_every stream frames, the PNG frames (through the
// renderer's thread) and the progress line. It owns the writers and the two pipelines;
// its sample hook is the EngineSession's. A front end opens it in order (frames, stream,
// series), runs the engine with on_sample, then closes it.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"
#include "app/pipeline/progress.hpp"
#include "app/pipeline/stream_pipeline.hpp"
#include "app/record/run_output.hpp"

namespace magchain {

struct RunPlan;

struct RecorderOptions {
  bool quiet = false;
  // Drop stream frames and PNG frames that find their queue full instead of waiting.
  bool drop_frames = false;
  // Replaces the engine checkpoint stored in the stream (tests); unset: the exact one.
  std::function<std::vector<std::uint8_t>(const Simulation&)> checkpoint;
  // Asked at every sample: false stops the run (a signal).
  std::function<bool()> stop_requested;
};

// How the outputs ended.
struct RecordEnd {
  bool rendered = false, streamed = false;  // whether there were frames, a stream
  FramePipelineStats frames;                // of this run's PNG frames
  std::int64_t kept_frames = 0;             // resumed in place: the earlier run's, kept
  std::string render_error;                 // the renderer's failure at its end
  bool render_failed = false;               // the renderer stopped during the run
  StreamPipelineStats stream;               // in place: the kept frames included
  std::string stream_error;
  bool stream_failed = false;
  std::int64_t frames_in_folder() const { return kept_frames + frames.frames; }
  bool render_ok() const { return render_error.empty() && !render_failed; }
};

// What every frame of the run of `plan` shows besides its snapshot: Eq. 27's w_c, the
// breakup gap, the fluid lattice and the model (shared by run and live).
FrameInfo run_frame_info(const RunPlan& plan);

class RunRecorder {
 public:
  RunRecorder(const RunPlan& plan, RecorderOptions options);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // Each prints its error and returns the exit code when it fails, kExitOk otherwise.
  // The renderer (GL context, shaders) starts before the run does; in place, the frames
  // missing up to the checkpoint are rendered again.
  int open_frames();
  int open_stream();
  // Clears an earlier run's outputs (or cuts them back to the checkpoint, in place), writes
  // scenario.toml and opens the series. Throws std::runtime_error.
  void open_series();

  // The sample hook: series rows, stream frames, PNG frames, progress. False stops the run.
  bool on_sample(const Simulation& sim, const ChainSample& sample, const ChainProgress& chain);

  // After the run: the series flushed, the progress line ended; then the pipelines ended,
  // their figures put into the summary.
  void finish_series();
  double wall_seconds() const { return progress_ ? progress_->elapsed() : 0.0; }
  RecordEnd close(nlohmann::json& summary);
  // Resumed in place into a shorter run: the frames of the interrupted run past its new end go.
  void trim_frames(const RecordEnd& end, bool completed) const;
  // The movie's ffmpeg ("" when none was found or none is asked for).
  const std::string& ffmpeg() const { return ffmpeg_; }

 private:
  void write_series(const Simulation& sim, const ChainSample& sample);
  bool submit_stream_frame(const Simulation& sim, const ChainProgress& chain);
  bool submit_png_frame(const Simulation& sim, const ChainSample& sample);
  void flush();

  const RunPlan& plan_;
  RecorderOptions opt_;
  std::int64_t steps_;   // base steps of the whole run
  FrameInfo base_info_;  // what every frame shows besides its snapshot
  std::string ffmpeg_;
  std::unique_ptr<FramePipeline> pipeline_;
  std::int64_t kept_frames_ = 0;
  std::size_t history_plotted_ = 0;
  std::unique_ptr<StreamPipeline> stream_;
  std::unique_ptr<SeriesWriter> series_;
  std::unique_ptr<BondWriter> bonds_;
  std::unique_ptr<FluidSeriesWriter> fluid_;
  std::unique_ptr<Progress> progress_;
  std::int64_t rows_ = 0, sample_index_ = 0, frame_index_ = 0, last_frame_step_ = 0;
  std::int64_t stream_sample_ = 0, stream_frames_ = 0;
  std::chrono::steady_clock::time_point last_frame_time_;
  std::vector<std::pair<double, double>> pending_;  // theta(t) samples for the next frame's plot
  bool render_failed_ = false, stream_failed_ = false;
};

}  // namespace magchain
