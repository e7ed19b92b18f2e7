// A frame as JPEG bytes for the browser (libjpeg-turbo's TurboJPEG API: about 2 ms for a
// 1280 x 720 frame where a PNG takes 14-25 ms).
#pragma once
#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace magchain {

// One compressor kept from frame to frame, with its output buffer (sized once for the
// largest JPEG of the frame's size), so a frame loop allocates nothing of TurboJPEG's.
class JpegEncoder {
 public:
  JpegEncoder();  // throws std::runtime_error when TurboJPEG does not start
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // quality 1..100. Throws std::runtime_error with TurboJPEG's message.
  std::vector<std::uint8_t> encode(const Image& image, int quality = 85);

 private:
  void* handle_ = nullptr;  // tjhandle
  unsigned char* buffer_ = nullptr;
  unsigned long capacity_ = 0;
};

}  // namespace magchain
