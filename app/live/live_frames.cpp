#include "app/live/live_frames.hpp"

namespace magchain {

Image LiveFrames::publish(std::vector<std::uint8_t> jpeg, Image image, std::int64_t step,
                          double t, nlohmann::json ui) {
  Image recycled;
  {
    std::lock_guard<std::mutex> lock(m_);
    // Readers copy frame_ under this lock only: held once, it is this object's alone.
    if (frame_.image && frame_.image.use_count() == 1)
      recycled = std::move(const_cast<Image&>(*frame_.image));  // made as a non-const Image
    frame_.seq += 1;
    frame_.jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(jpeg));
    frame_.image = std::make_shared<Image>(std::move(image));
    frame_.step = step;
    frame_.t = t;
    frame_.paused = ui.contains("engine") && ui["engine"].value("paused", false);
    frame_.view = ui.value("view", "");
    ui["seq"] = frame_.seq;
    if (!ui.contains("frame")) ui["frame"] = frame_.seq;  // a playback names its stream frame
    for (auto it = ui_.begin(); it != ui_.end(); ++it)
      if (!ui.contains(it.key())) ui[it.key()] = it.value();
    ui_ = std::move(ui);
  }
  cv_.notify_all();
  return recycled;
}

PublishedFrame LiveFrames::wait_newer(std::int64_t after, std::chrono::milliseconds timeout) {
  last_request_ns_.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch())
                             .count());
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || frame_.seq > after; });
  return frame_;
}

PublishedFrame LiveFrames::newest() const {
  std::lock_guard<std::mutex> lock(m_);
  return frame_;
}

nlohmann::json LiveFrames::ui() const {
  std::lock_guard<std::mutex> lock(m_);
  return ui_;
}

void LiveFrames::update_ui(const nlohmann::json& extra) {
  std::lock_guard<std::mutex> lock(m_);
  for (auto it = extra.begin(); it != extra.end(); ++it) ui_[it.key()] = it.value();
}

bool LiveFrames::watched(double seconds) const {
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                       .count();
  return static_cast<double>(now - last_request_ns_.load()) < seconds * 1e9;
}

void LiveFrames::close() {
  {
    std::lock_guard<std::mutex> lock(m_);
    closed_ = true;
  }
  cv_.notify_all();
}

}  // namespace magchain
