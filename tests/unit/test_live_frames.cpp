// What `magchain live` keeps from frame to frame: the published frame's buffer handed
// back once no reader holds it (app/live/live_frames.hpp), and one JPEG compressor with
// its buffer (app/live/jpeg_frame.hpp), which must give the bytes a fresh one gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "app/live/jpeg_frame.hpp"
#include "app/live/live_frames.hpp"

namespace {

using namespace magchain;

Image pattern(int w, int h, int seed) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 3 + seed);
      p[1] = static_cast<std::uint8_t>(y * 5 + 7 * seed);
      p[2] = static_cast<std::uint8_t>((x ^ y) + seed);
      p[3] = 255;
    }
  return img;
}

TEST(LiveFrames, APublishedFramesBufferComesBackOnlyOnceNoReaderHoldsIt) {
  LiveFrames frames;
  Image a = pattern(64, 32, 1);
  const std::uint8_t* a_buffer = a.rgba.data();
  const Image a_copy = a;
  EXPECT_TRUE(frames.publish({}, std::move(a), 1, 0.1, nlohmann::json::object()).rgba.empty());
  // Nobody holds frame 1: its buffer (its pixels intact) is what publishing frame 2 gives.
  const Image back = frames.publish({}, pattern(64, 32, 2), 2, 0.2, nlohmann::json::object());
  EXPECT_EQ(back.rgba.data(), a_buffer);
  EXPECT_EQ(back.rgba, a_copy.rgba);
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 32);
  // A reader holds frame 2: publishing frame 3 leaves it alone.
  const PublishedFrame held = frames.newest();
  ASSERT_EQ(held.seq, 2);
  EXPECT_TRUE(frames.publish({}, pattern(64, 32, 3), 3, 0.3, nlohmann::json::object()).rgba.empty());
  EXPECT_EQ(held.image->rgba, pattern(64, 32, 2).rgba);
  EXPECT_EQ(frames.newest().seq, 3);
}

TEST(JpegEncoder, AKeptCompressorGivesTheBytesOfAFreshOneAtEverySize) {
  JpegEncoder kept;
  // Small, larger (the buffer grows), small again (it does not shrink), other qualities.
  const struct {
    int w, h, seed, quality;
  } frames[] = {{48, 32, 1, 85}, {320, 200, 2, 85}, {40, 24, 3, 60}, {320, 200, 4, 95}};
  for (const auto& f : frames) {
    SCOPED_TRACE(std::to_string(f.w) + "x" + std::to_string(f.h));
    const Image img = pattern(f.w, f.h, f.seed);
    const std::vector<std::uint8_t> got = kept.encode(img, f.quality);
    ASSERT_GE(got.size(), 4u);
    EXPECT_EQ(got[0], 0xFF);  // SOI
    EXPECT_EQ(got[1], 0xD8);
    EXPECT_EQ(got[got.size() - 2], 0xFF);  // EOI
    EXPECT_EQ(got[got.size() - 1], 0xD9);
    EXPECT_EQ(got, JpegEncoder().encode(img, f.quality));
  }
}

}  // namespace
