#include "app/pipeline/stream_pipeline.hpp"

#include <chrono>

namespace magchain {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

StreamPipeline::StreamPipeline(std::string path, stream::StreamHeader header, stream::StreamOptions options,
                               std::size_t capacity)
    : path_(path), writer_(std::move(path), std::move(header), options), jobs_(capacity) {
  thread_ = std::thread([this] { write_loop(); });
}

StreamPipeline::StreamPipeline(std::string path, std::size_t keep, stream::StreamOptions options,
                               std::size_t capacity)
    : path_(path), writer_(stream::StateStreamWriter::append_to(path, keep, options)), jobs_(capacity) {
  thread_ = std::thread([this] { write_loop(); });
}

StreamPipeline::~StreamPipeline() {
  try {
    finish();
  } catch (...) {
  }
}

void StreamPipeline::write_loop() {
  try {
    while (auto job = jobs_.pop()) {
      const auto t0 = std::chrono::steady_clock::now();
      writer_.append(job->snapshot, job->checkpoint);
      stats_.write_seconds += seconds_since(t0);
      ++stats_.frames;
      if (!job->checkpoint.empty()) ++stats_.checkpoints;
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(m_);
      error_ = std::current_exception();
    }
    jobs_.close();
  }
}

StreamPipeline::Result StreamPipeline::submit(Snapshot snapshot, std::vector<std::uint8_t> checkpoint,
                                              bool drop_when_full) {
  Job job{std::move(snapshot), std::move(checkpoint)};
  if (drop_when_full) {
    if (jobs_.try_push(job)) return Result::Queued;
    if (jobs_.closed()) return Result::Failed;
    ++stats_.dropped;
    return Result::Dropped;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = jobs_.push(std::move(job));
  stats_.wait_seconds += seconds_since(t0);
  return ok ? Result::Queued : Result::Failed;
}

StreamPipelineStats StreamPipeline::finish() {
  if (!finished_) {
    finished_ = true;
    jobs_.close();
    if (thread_.joinable()) thread_.join();
    writer_.close();  // index and footer, also after a writer error (the frames so far)
    stats_.file_bytes = writer_.bytes_written();
    stats_.payload_bytes = writer_.payload_bytes();
    stats_.compressed_bytes = writer_.compressed_bytes();
  }
  std::lock_guard<std::mutex> lock(m_);
  if (error_) std::rethrow_exception(error_);
  return stats_;
}

}  // namespace magchain
