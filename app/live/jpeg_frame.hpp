// A frame as JPEG bytes for the browser (libjpeg-turbo's TurboJPEG API: about 10 ms for a
// 1280 x 720 frame where a PNG takes 30-45 ms).
#pragma once
#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace magchain {

// quality 1..100. Throws std::runtime_error with TurboJPEG's message.
std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality = 85);

}  // namespace magchain
