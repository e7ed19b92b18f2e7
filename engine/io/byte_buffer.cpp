#include "engine/io/byte_buffer.hpp"

namespace magchain::stream {

void shuffle_bytes(const std::uint8_t* in, std::size_t n, std::size_t size, std::uint8_t* out) {
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < size; ++j) out[j * n + i] = in[i * size + j];
}

void unshuffle_bytes(const std::uint8_t* in, std::size_t n, std::size_t size, std::uint8_t* out) {
  for (std::size_t j = 0; j < size; ++j)
    for (std::size_t i = 0; i < n; ++i) out[i * size + j] = in[j * n + i];
}

}  // namespace magchain::stream
