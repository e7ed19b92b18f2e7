#include "app/pipeline/render_worker.hpp"

#include <chrono>
#include <memory>

namespace magchain {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RenderWorker::RenderWorker() : jobs_(4) { thread_ = std::thread([this] { loop(); }); }

RenderWorker::~RenderWorker() {
  jobs_.close();
  if (thread_.joinable()) thread_.join();
}

std::future<RenderResult> RenderWorker::render(RenderRequest request) {
  Job job{std::move(request), {}};
  auto future = job.result.get_future();
  if (!jobs_.push(std::move(job))) {
    std::promise<RenderResult> closed;
    closed.set_exception(std::make_exception_ptr(std::runtime_error("the render thread has stopped")));
    return closed.get_future();
  }
  return future;
}

void RenderWorker::loop() {
  std::unique_ptr<Renderer> renderer;  // lives on this thread only
  std::string key;
  std::vector<std::pair<double, double>> history;
  while (auto job = jobs_.pop()) {
    try {
      RenderRequest& q = job->request;
      history.insert(history.end(), q.history.begin(), q.history.end());
      if (!renderer || key != q.settings_key) {
        renderer.reset();  // one ImGui context at a time
        renderer = std::make_unique<Renderer>(q.settings);
        key = q.settings_key;
        for (const auto& [t, theta] : history) renderer->add_history(t, theta);
      } else {
        for (const auto& [t, theta] : q.history) renderer->add_history(t, theta);
      }
      RenderResult res;
      const auto t0 = std::chrono::steady_clock::now();
      const Image img = renderer->render(q.snapshot, q.info);
      res.render_seconds = seconds_since(t0);
      const auto t1 = std::chrono::steady_clock::now();
      write_png(q.path, img);
      res.write_seconds = seconds_since(t1);
      res.width = img.width;
      res.height = img.height;
      res.context = renderer->context_description();
      job->result.set_value(std::move(res));
    } catch (...) {
      // A renderer that failed to start is not kept; the next request tries again.
      if (!renderer || key != job->request.settings_key) renderer.reset();
      job->result.set_exception(std::current_exception());
    }
  }
}

}  // namespace magchain
