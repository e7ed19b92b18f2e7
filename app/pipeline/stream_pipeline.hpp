// The state stream of a run, off the engine's thread: engine thread -> (bounded
// queue) -> stream writer thread (compresses and appends each frame, flushed at once).
// submit() blocks while the queue is full, so no frame is lost; with drop_when_full
// (run --drop-frames) a frame that finds the queue full is counted and dropped
// instead. finish() drains the queue and closes the stream (index and footer); the
// destructor does the same, so a run that fails or is interrupted keeps its frames.
#pragma once
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"
#include "engine/io/state_stream_writer.hpp"

namespace magchain {

struct StreamPipelineStats {
  std::int64_t frames = 0;     // written
  std::int64_t dropped = 0;    // found the queue full with drop_when_full
  std::int64_t checkpoints = 0;
  std::uint64_t file_bytes = 0, payload_bytes = 0, compressed_bytes = 0;
  double write_seconds = 0;    // on the writer thread (encode, compress, write)
  double wait_seconds = 0;     // the engine's time blocked in submit()
};

class StreamPipeline {
 public:
  // Creates the stream file and writes its header (throws naming the path).
  StreamPipeline(std::string path, stream::StreamHeader header, stream::StreamOptions options,
                 std::size_t capacity = 8);
  // Continues the stream at path after its first `keep` frames (run --resume; see
  // StateStreamWriter::append_to).
  StreamPipeline(std::string path, std::size_t keep, stream::StreamOptions options, std::size_t capacity = 8);
  ~StreamPipeline();
  StreamPipeline(const StreamPipeline&) = delete;
  StreamPipeline& operator=(const StreamPipeline&) = delete;

  enum class Result { Queued, Dropped, Failed };
  Result submit(Snapshot snapshot, std::vector<std::uint8_t> checkpoint, bool drop_when_full);
  // Drains, closes the stream, joins; throws the writer's first error.
  StreamPipelineStats finish();
  const std::string& path() const { return path_; }

 private:
  struct Job {
    Snapshot snapshot;
    std::vector<std::uint8_t> checkpoint;
  };
  void write_loop();

  std::string path_;
  stream::StateStreamWriter writer_;
  BoundedQueue<Job> jobs_;
  std::thread thread_;
  std::mutex m_;
  std::exception_ptr error_;
  bool finished_ = false;
  StreamPipelineStats stats_;
};

}  // namespace magchain
