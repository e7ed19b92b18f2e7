#include "app/live/jpeg_frame.hpp"

#include <turbojpeg.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace magchain {

std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality) {
  struct Handle {
    tjhandle h;
    ~Handle() { tjDestroy(h); }
  } handle{tjInitCompress()};
  if (!handle.h) throw std::runtime_error("TurboJPEG does not start");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  // (TurboJPEG takes a non-const source pointer; it does not write to it.)
  auto* src = const_cast<unsigned char*>(image.rgba.data());
  if (tjCompress2(handle.h, src, image.width, image.width * 4, image.height, TJPF_RGBA, &out, &size,
                  TJSAMP_420, quality, TJFLAG_FASTDCT) != 0) {
    const std::string message = tjGetErrorStr2(handle.h);
    tjFree(out);
    throw std::runtime_error("JPEG: " + message);
  }
  std::vector<std::uint8_t> bytes(out, out + size);
  tjFree(out);
  return bytes;
}

}  // namespace magchain
