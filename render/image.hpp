// An RGBA8 image, top row first, and what is done with one: PNG encoding (libpng,
// level 1 + SUB filter: about 6x faster than the default at the same pixels),
// decoding, and comparison against a reference within stated tolerances.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace magchain {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0) {}
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
};

// An 8-bit RGBA PNG in memory (what write_png writes). Throws std::runtime_error.
std::vector<std::uint8_t> encode_png(const Image& image, int compression_level = 1);
// Writes an 8-bit RGBA PNG. Throws std::runtime_error naming the path.
void write_png(const std::string& path, const Image& image, int compression_level = 1);
// Reads any PNG as 8-bit RGBA. Throws std::runtime_error naming the path.
Image read_png(const std::string& path);

// How far an image is from a reference.
struct ImageDiff {
  bool same_size = false;
  int max_channel_diff = 0;      // largest |a - b| over all channels (alpha included)
  std::int64_t differing = 0;    // pixels with some channel differing by more than the threshold
  double differing_fraction = 0; // differing / pixels
  double psnr = 0;               // dB over RGB; +inf when identical
};
ImageDiff compare_images(const Image& actual, const Image& expected, int channel_threshold);

// |actual - expected| per channel, amplified (x4, clamped) on a black background; pixels
// beyond the threshold are marked magenta so single-pixel changes are visible.
Image diff_image(const Image& actual, const Image& expected, int channel_threshold);

struct ImageTolerance {
  int channel_threshold = 2;        // a pixel differs when a channel differs by more
  double max_differing_fraction = 0; // fraction of differing pixels allowed
  double min_psnr = 0;              // dB
  int max_channel_diff = 255;       // largest channel difference allowed anywhere
};
// "" when within tolerance, else a one-line account of what is out of it.
std::string check_tolerance(const ImageDiff& d, const ImageTolerance& tol);

}  // namespace magchain
