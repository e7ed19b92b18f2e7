#include "app/pipeline/frame_pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "engine/io/output_file.hpp"

namespace magchain {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::string frame_file_name(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06lld.png", static_cast<long long>(index));
  return buf;
}

FramePipeline::FramePipeline(RenderSettings settings, std::string frames_dir, std::size_t capacity)
    : settings_(std::move(settings)), dir_(std::move(frames_dir)), jobs_(capacity), images_(capacity) {
  render_thread_ = std::thread([this] { render_loop(); });
  write_thread_ = std::thread([this] { write_loop(); });
}

FramePipeline::~FramePipeline() {
  try {
    if (!finished_) finish();
  } catch (...) {
  }
}

void FramePipeline::fail(std::exception_ptr e) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!error_) error_ = e;
    ready_ = true;
  }
  ready_cv_.notify_all();
  jobs_.close();
  images_.close();
}

void FramePipeline::render_loop() {
  try {
    Renderer renderer(settings_);  // the GL context lives on this thread only
    {
      std::lock_guard<std::mutex> lock(m_);
      context_ = renderer.context_description();
      ready_ = true;
    }
    ready_cv_.notify_all();
    while (auto job = jobs_.pop()) {
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& [t, theta] : job->history) renderer.add_history(t, theta);
      Image img = renderer.render(job->snapshot, job->info);
      stats_.render_seconds += seconds_since(t0);
      if (!images_.push({job->index, std::move(img)})) break;
    }
    images_.close();
  } catch (...) {
    fail(std::current_exception());
  }
}

void FramePipeline::write_loop() {
  try {
    while (auto item = images_.pop()) {
      const auto t0 = std::chrono::steady_clock::now();
      // Written beside and renamed: a run killed mid-write leaves no half PNG under a
      // frame's name (a resume in place renders the frames it finds missing again).
      const std::string path = dir_ + "/" + frame_file_name(item->first), part = path + ".part";
      try {
        require_regular_or_absent(path);
        write_png(part, item->second);
        rename_output(part, path);
      } catch (...) {
        std::error_code ec;
        std::filesystem::remove(part, ec);
        throw;
      }
      stats_.write_seconds += seconds_since(t0);
      ++stats_.frames;
    }
  } catch (...) {
    fail(std::current_exception());
  }
}

void FramePipeline::wait_ready() {
  std::unique_lock<std::mutex> lock(m_);
  ready_cv_.wait(lock, [&] { return ready_; });
  if (error_) std::rethrow_exception(error_);
}

bool FramePipeline::submit(FrameJob job) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = jobs_.push(std::move(job));
  stats_.wait_seconds += seconds_since(t0);
  return ok;
}

FramePipeline::Offer FramePipeline::try_submit(FrameJob& job) {
  if (jobs_.try_push(job)) return Offer::Queued;
  if (jobs_.closed()) return Offer::Failed;
  ++stats_.dropped;
  return Offer::Full;
}

FramePipelineStats FramePipeline::finish() {
  if (!finished_) {
    finished_ = true;
    jobs_.close();
    if (render_thread_.joinable()) render_thread_.join();
    if (write_thread_.joinable()) write_thread_.join();
  }
  if (error_) std::rethrow_exception(error_);
  return stats_;
}

}  // namespace magchain
