// The frames loop of `magchain play`: reads the selected frames of a stream, renders
// them (--out, through the frame pipeline, with the theta(t) plot of every frame up to
// each) and exports them (--vtk), and with --follow waits for the frames of a stream
// still being written until its writer closes it, goes away or goes quiet (--timeout).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/commands/commands.hpp"
#include "app/pipeline/frame_pipeline.hpp"
#include "app/play/frame_selection.hpp"
#include "engine/io/state_stream_reader.hpp"

namespace magchain {

class StreamPlayer {
 public:
  // pipeline: nullptr without --out. stop: set by Ctrl-C.
  StreamPlayer(stream::StateStreamReader& reader, const PlayOptions& options,
               const Selection& selection, FramePipeline* pipeline, const FrameInfo& base,
               const std::atomic<bool>& stop);

  // Plays to the selection's end (or the stream's, or a stop); throws std::runtime_error
  // when the renderer stops or an export cannot be written.
  void run();

  std::int64_t played = 0, first_played = -1, last_played = -1;
  bool interrupted = false;
  int code = kExitOk;  // kExitBadInput when a frame of a finished stream does not read back
  std::vector<std::pair<double, std::string>> pvd;  // --vtk: (t, file) of every exported frame

 private:
  // The frames the reader has now; false when playing is over.
  bool play_available();
  void play_frame(std::size_t k, const stream::StreamFrame& f);
  // --follow: waits for more frames; false when there will be none.
  bool wait_for_more();

  stream::StateStreamReader& r_;
  const PlayOptions& o_;
  const Selection& sel_;
  FramePipeline* pipeline_;
  FrameInfo base_;
  const std::atomic<bool>& stop_;
  std::size_t k_ = 0;             // the next frame to look at
  std::size_t history_next_ = 0;  // frames before this one are in the renderer's theta(t) plot
  std::chrono::steady_clock::time_point idle_since_;
};

}  // namespace magchain
