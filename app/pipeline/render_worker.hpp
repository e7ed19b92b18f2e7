// A render thread for sessions (`magchain step`'s `render PATH`): it alone owns the GL
// context and the Renderer, renders a snapshot to a PNG file on request and answers
// through a future. The Renderer is made on the first request and again whenever a
// request's settings differ (another view or size); the theta(t) samples given so far
// are replayed into a new one, so the overlay's plot always shows the whole history.
#pragma once
#include <cstdint>
#include <future>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"
#include "render/renderer.hpp"

namespace magchain {

struct RenderRequest {
  RenderSettings settings;
  std::string settings_key;  // equal keys = equal settings (the options that made them)
  Snapshot snapshot;
  FrameInfo info;
  std::vector<std::pair<double, double>> history;  // new (t, theta) samples
  std::string path;                                // PNG to write
};

struct RenderResult {
  int width = 0, height = 0;
  double render_seconds = 0, write_seconds = 0;
  std::string context;  // the GL context's description
};

class RenderWorker {
 public:
  RenderWorker();
  ~RenderWorker();  // finishes the queued requests, then joins
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // The future throws the error of the request (no GL context, cannot write PATH).
  std::future<RenderResult> render(RenderRequest request);

 private:
  struct Job {
    RenderRequest request;
    std::promise<RenderResult> result;
  };
  void loop();

  BoundedQueue<Job> jobs_;
  std::thread thread_;
};

}  // namespace magchain
