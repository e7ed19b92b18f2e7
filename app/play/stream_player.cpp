#include "app/play/stream_player.hpp"

#include <fmt/core.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "app/play/stream_view.hpp"
#include "app/play/vtk_export.hpp"

namespace magchain {

StreamPlayer::StreamPlayer(stream::StateStreamReader& reader, const PlayOptions& options,
                           const Selection& selection, FramePipeline* pipeline,
                           const FrameInfo& base, const std::atomic<bool>& stop)
    : r_(reader),
      o_(options),
      sel_(selection),
      pipeline_(pipeline),
      base_(base),
      stop_(stop),
      idle_since_(std::chrono::steady_clock::now()) {}

void StreamPlayer::run() {
  while (play_available() && o_.follow && !r_.indexed() && wait_for_more()) {
  }
}

bool StreamPlayer::play_available() {
  for (; k_ < r_.frames(); ++k_) {
    if (stop_) {
      interrupted = true;
      return false;
    }
    const auto& e = r_.entries()[k_];
    const auto ki = static_cast<std::int64_t>(k_);
    if (sel_.past(ki, e.t)) return false;
    if (!sel_.wants(ki, e.t)) continue;
    // A frame the stream lists that does not read back is corrupt: the frames before
    // it are kept, and the exit says the file is bad (2). Following a stream still
    // being written, it is where the writer stopped: a warning. Rendering frame K reads
    // the frames before it too (for the theta(t) plot), so an earlier one may be it.
    bool read_whole = false;
    try {
      const stream::StreamFrame f = r_.read(k_);
      read_whole = true;
      play_frame(k_, f);
    } catch (const stream::StreamError& err) {
      const std::string plot =
          read_whole ? fmt::format(" (read for the theta(t) plot of frame {})", k_) : std::string();
      const std::string stopped = last_played >= 0
                                      ? fmt::format("stopped after frame {}", last_played)
                                      : std::string("no frame played");
      fmt::print(stderr, "{}: {}: {}{}; {}\n", o_.follow ? "warning" : "error", o_.stream,
                 err.what(), plot, stopped);
      if (!o_.follow) code = kExitBadInput;
      return false;
    }
  }
  return true;
}

void StreamPlayer::play_frame(std::size_t k, const stream::StreamFrame& f) {
  const auto ki = static_cast<std::int64_t>(k);
  if (pipeline_) {
    FrameJob job;
    job.index = ki;
    // The theta(t) plot: every frame up to this one, as the run plotted its samples.
    for (; history_next_ < k; ++history_next_) {
      const Snapshot bs = r_.read_beads(history_next_).snapshot;
      job.history.emplace_back(bs.t, frame_geometry(bs, base_).central_angle);
    }
    const ChainGeometry g = frame_geometry(f.snapshot, base_);
    job.history.emplace_back(f.snapshot.t, g.central_angle);
    history_next_ = k + 1;
    job.info = base_;
    job.info.central_angle = g.central_angle;
    job.info.fragments = g.fragments;
    job.snapshot = f.snapshot;
    if (!pipeline_->submit(std::move(job))) throw std::runtime_error("the renderer stopped");
  }
  if (!o_.vtk.empty()) {
    std::string name = frame_file_name(ki);
    name.replace(name.size() - 4, 4, ".vtp");
    write_vtp(o_.vtk + "/" + name, r_.header(), f);
    pvd.emplace_back(f.snapshot.t, name);
  }
  if (o_.follow && !o_.quiet)
    fmt::print("frame {} t = {:.6g} step {}\n", k, f.snapshot.t, f.snapshot.step);
  if (first_played < 0) first_played = ki;
  last_played = ki;
  ++played;
}

bool StreamPlayer::wait_for_more() {
  // Follow: wait for more frames (or the index) of a stream still being written.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (stop_) {
    interrupted = true;
    return false;
  }
  // Whether the writer is gone, asked before looking for new frames: frames it wrote
  // before it went are then still read by this refresh.
  const bool writer_gone = !r_.writer_alive();
  if (r_.refresh() > 0 || r_.indexed()) {
    idle_since_ = std::chrono::steady_clock::now();
    return true;
  }
  if (writer_gone) {
    fmt::print(
        stderr,
        "warning: {}: its writer is gone and left no index (killed or crashed?); stopping with its "
        "{} whole frames\n",
        o_.stream, r_.frames());
    return false;
  }
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_since_).count() >
      o_.timeout) {
    fmt::print(stderr,
               "warning: {}: no new frame for {:g} s and no index yet; stopping (--timeout)\n",
               o_.stream, o_.timeout);
    return false;
  }
  return true;
}

}  // namespace magchain
