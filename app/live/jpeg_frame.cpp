#include "app/live/jpeg_frame.hpp"

#include <turbojpeg.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace magchain {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (!handle_) throw std::runtime_error("TurboJPEG does not start");
}

JpegEncoder::~JpegEncoder() {
  tjFree(buffer_);
  tjDestroy(handle_);
}

std::vector<std::uint8_t> JpegEncoder::encode(const Image& image, int quality) {
  constexpr int kSubsampling = TJSAMP_420;
  // The worst case of this size (TurboJPEG's bound), so it never reallocates.
  const unsigned long need = tjBufSize(image.width, image.height, kSubsampling);
  if (need == static_cast<unsigned long>(-1) ||
      need > static_cast<unsigned long>(std::numeric_limits<int>::max()))
    throw std::runtime_error("JPEG: bad frame size");
  if (need > capacity_) {
    tjFree(buffer_);
    capacity_ = 0;
    buffer_ = tjAlloc(static_cast<int>(need));
    if (!buffer_) throw std::runtime_error("JPEG: out of memory");
    capacity_ = need;
  }
  unsigned long size = capacity_;
  // (TurboJPEG takes a non-const source pointer; it does not write to it.)
  auto* src = const_cast<unsigned char*>(image.rgba.data());
  if (tjCompress2(handle_, src, image.width, image.width * 4, image.height, TJPF_RGBA, &buffer_,
                  &size, kSubsampling, quality, TJFLAG_FASTDCT | TJFLAG_NOREALLOC) != 0)
    throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(handle_));
  return std::vector<std::uint8_t>(buffer_, buffer_ + size);
}

}  // namespace magchain
