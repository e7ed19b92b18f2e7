// Frames of a run, off the engine's thread: engine thread -> (bounded queue) ->
// render thread (owns the GL context, created and used there only) -> (bounded
// queue) -> PNG writer thread. submit() blocks only while the render queue is full,
// so no frame is lost and the engine runs ahead of the renderer by at most the
// queue's capacity.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "render/image.hpp"
#include "render/renderer.hpp"

namespace magchain {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {}
  // Blocks while full. Returns false when the queue was closed.
  bool push(T item) {
    std::unique_lock<std::mutex> lock(m_);
    not_full_.wait(lock, [&] { return closed_ || q_.size() < capacity_; });
    if (closed_) return false;
    q_.push_back(std::move(item));
    not_empty_.notify_one();
    return true;
  }
  // Does not block: moves item in and returns true when there is room; false (item
  // untouched) when full or closed.
  bool try_push(T& item) {
    std::lock_guard<std::mutex> lock(m_);
    if (closed_ || q_.size() >= capacity_) return false;
    q_.push_back(std::move(item));
    not_empty_.notify_one();
    return true;
  }
  bool closed() {
    std::lock_guard<std::mutex> lock(m_);
    return closed_;
  }
  // Blocks while empty; nullopt once closed and drained.
  std::optional<T> pop() {
    std::unique_lock<std::mutex> lock(m_);
    not_empty_.wait(lock, [&] { return closed_ || !q_.empty(); });
    if (q_.empty()) return std::nullopt;
    T item = std::move(q_.front());
    q_.pop_front();
    not_full_.notify_one();
    return item;
  }
  void close() {
    std::lock_guard<std::mutex> lock(m_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::deque<T> q_;
  bool closed_ = false;
  std::mutex m_;
  std::condition_variable not_empty_, not_full_;
};

struct FrameJob {
  std::int64_t index = 0;  // frame number: frames/frame_<index>.png
  Snapshot snapshot;
  FrameInfo info;
  std::vector<std::pair<double, double>> history;  // (t, theta) samples since the last job
};

struct FramePipelineStats {
  std::int64_t frames = 0;
  std::int64_t dropped = 0;   // try_submit() found the queue full (run --drop-frames)
  double render_seconds = 0;  // on the render thread
  double write_seconds = 0;   // on the writer thread
  double wait_seconds = 0;    // the engine's time blocked in submit()
};

class FramePipeline {
 public:
  // Starts the threads; the render thread makes its GL context and shaders.
  FramePipeline(RenderSettings settings, std::string frames_dir, std::size_t capacity = 4);
  ~FramePipeline();
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // Waits until the renderer is up; throws its error (no GL context, shader missing).
  void wait_ready();
  // Queues a frame (blocks while the render queue is full). False once a stage failed.
  bool submit(FrameJob job);
  // Queues a frame if there is room (never blocks). Full: the job is left as it was
  // and counted as dropped; Failed: a stage failed.
  enum class Offer { Queued, Full, Failed };
  Offer try_submit(FrameJob& job);
  // Drains the queues, joins the threads; throws the first error of a stage.
  FramePipelineStats finish();
  std::string context_description() const { return context_; }

 private:
  void render_loop();
  void write_loop();
  void fail(std::exception_ptr e);

  RenderSettings settings_;
  std::string dir_;
  BoundedQueue<FrameJob> jobs_;
  BoundedQueue<std::pair<std::int64_t, Image>> images_;
  std::thread render_thread_, write_thread_;
  std::mutex m_;
  std::condition_variable ready_cv_;
  bool ready_ = false, finished_ = false;
  std::exception_ptr error_;
  std::string context_;
  FramePipelineStats stats_;
};

std::string frame_file_name(std::int64_t index);  // frame_000042.png

}  // namespace magchain
