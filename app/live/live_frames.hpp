// What the render thread of `magchain live` publishes for the server's threads: the newest
// frame (JPEG for the page, the raw image for a lossless PNG on request), its number, and
// the panel's widget list with the session's state (/ui.json). A reader waits for a frame
// newer than the one it has (long poll); the newest frame wins: a slow client skips frames.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace magchain {

struct PublishedFrame {
  std::int64_t seq = 0;  // 1, 2, ... (0: none yet)
  std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
  std::shared_ptr<const Image> image;
  std::int64_t step = 0;
  double t = 0;
  bool paused = false;
  std::string view;
};

class LiveFrames {
 public:
  // Returns the frame it replaces when no reader holds it any more (its buffer for the
  // next frame: no 3.7 MB allocated and cleared a frame), else an empty image.
  Image publish(std::vector<std::uint8_t> jpeg, Image image, std::int64_t step, double t,
                nlohmann::json ui);
  // The newest frame once it is newer than `after`, or (seq <= after) after `timeout`.
  PublishedFrame wait_newer(std::int64_t after, std::chrono::milliseconds timeout);
  PublishedFrame newest() const;
  nlohmann::json ui() const;
  void update_ui(const nlohmann::json& extra);  // merged into the listing (counters)
  void close();                                 // wakes every waiter (the session ends)
  // Whether a client asked for a frame within `seconds` (nobody watching: no frames needed).
  bool watched(double seconds) const;

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  PublishedFrame frame_;
  nlohmann::json ui_ = nlohmann::json::object();
  bool closed_ = false;
  std::atomic<std::int64_t> last_request_ns_{0};  // steady_clock
};

}  // namespace magchain
