// colour_field (render/field_pixels.hpp), the Fig. 2 view's CPU colouring: every pixel
// against the colour it should have, worked out here in double precision (bilinear mix
// of the samples at the pixel centre, clamped at the edges, divided by vmax, and the
// colour table mixed linearly between its entries: what shaders/field.frag does on the
// GPU); and every SIMD target this CPU runs against the portable one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "engine/sph/simd_target.hpp"
#include "render/colormap.hpp"
#include "render/field_pixels.hpp"

namespace {

using namespace magchain;

struct Case {
  std::vector<float> speed;
  int nx, nz;
  double x0, z0, x1, z1, vmax, cx, cz, ppu;
  int w, h;
};

// Random speeds in [-0.1, 1.3] vmax (below 0 and above the top clamp), a few NaN, on a
// grid of its own size and place, partly outside the frame.
Case random_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Case c;
  c.nx = 5 + static_cast<int>(40 * u(rng));
  c.nz = 3 + static_cast<int>(30 * u(rng));
  c.vmax = 0.2 + 2 * u(rng);
  for (int i = 0; i < c.nx * c.nz; ++i)
    c.speed.push_back(u(rng) < 0.01 ? std::numeric_limits<float>::quiet_NaN()
                                    : static_cast<float>((1.4 * u(rng) - 0.1) * c.vmax));
  const double spacing = 0.05 + 0.3 * u(rng);
  c.x0 = -0.6 * c.nx * spacing + 0.3 * u(rng);
  c.z0 = -0.4 * c.nz * spacing - 0.3 * u(rng);
  c.x1 = c.x0 + c.nx * spacing;
  c.z1 = c.z0 + c.nz * spacing;
  c.w = 97 + static_cast<int>(100 * u(rng));
  c.h = 61 + static_cast<int>(80 * u(rng));
  c.ppu = 0.9 * c.w / (c.x1 - c.x0) * (0.7 + 0.6 * u(rng));
  c.cx = 0.2 * u(rng);
  c.cz = -0.1 * u(rng);
  return c;
}

FieldPixels colour(const Case& c, const ColorTable& t, sph::SimdTarget simd) {
  FieldPixels out;
  colour_field(c.speed, c.nx, c.nz, c.x0, c.z0, c.x1, c.z1, c.vmax, t, c.cx, c.cz, c.ppu, c.w,
               c.h, out, simd);
  return out;
}

// The samples of an axis at a pixel centre: the two either side, clamped, and the weight
// of the second (GL_LINEAR with GL_CLAMP_TO_EDGE).
void taps(double centre, double e0, double e1, int n, int& a, int& b, double& f) {
  const double t = (centre - e0) / (e1 - e0) * n - 0.5;
  const double fl = std::floor(t);
  a = std::clamp(static_cast<int>(fl), 0, n - 1);
  b = std::clamp(static_cast<int>(fl) + 1, 0, n - 1);
  f = t - fl;
}

TEST(FieldPixels, EveryPixelIsTheSamplesMixedAndColouredWithinOneLevel) {
  for (const char* map : {"jet", "viridis", "gray"}) {
    const ColorTable& table = color_table(map);
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
      SCOPED_TRACE(std::string(map) + " seed " + std::to_string(seed));
      const Case c = random_case(seed);
      const FieldPixels px = colour(c, table, sph::kSimdAuto);
      ASSERT_GT(px.width, 0);
      ASSERT_GT(px.height, 0);
      // The block: the pixels whose centres the samples' rectangle covers, clipped.
      const double ex0 = (c.x0 - c.cx) * c.ppu + 0.5 * c.w, ex1 = (c.x1 - c.cx) * c.ppu + 0.5 * c.w;
      const double ey0 = (c.z0 - c.cz) * c.ppu + 0.5 * c.h, ey1 = (c.z1 - c.cz) * c.ppu + 0.5 * c.h;
      EXPECT_EQ(px.x, std::clamp(static_cast<int>(std::ceil(ex0 - 0.5)), 0, c.w));
      EXPECT_EQ(px.x + px.width, std::clamp(static_cast<int>(std::ceil(ex1 - 0.5)), 0, c.w));
      EXPECT_EQ(px.y, std::clamp(static_cast<int>(std::ceil(ey0 - 0.5)), 0, c.h));
      EXPECT_EQ(px.y + px.height, std::clamp(static_cast<int>(std::ceil(ey1 - 0.5)), 0, c.h));
      ASSERT_EQ(px.rgba.size(), static_cast<std::size_t>(px.width) * px.height * 4);
      int worst = 0;
      for (int q = 0; q < px.height; ++q)
        for (int p = 0; p < px.width; ++p) {
          int ia, ib, ka, kb;
          double fx, fz;
          taps(px.x + p + 0.5, ex0, ex1, c.nx, ia, ib, fx);
          taps(px.y + q + 0.5, ey0, ey1, c.nz, ka, kb, fz);
          auto s = [&](int i, int k) {
            return static_cast<double>(c.speed[static_cast<std::size_t>(k * c.nx + i)]);
          };
          const double ra = s(ia, ka) + fz * (s(ia, kb) - s(ia, ka));
          const double rb = s(ib, ka) + fz * (s(ib, kb) - s(ib, ka));
          const double v = ra + fx * (rb - ra);
          // NaN: the bottom of the scale.
          const double t = std::isnan(v) ? 0.0 : 255 * std::clamp(v / c.vmax, 0.0, 1.0);
          const int k0 = std::min(254, static_cast<int>(t));
          const double f = t - k0;
          const std::uint8_t* got = px.rgba.data() + (static_cast<std::size_t>(q) * px.width + p) * 4;
          for (std::size_t ch = 0; ch < 3; ++ch) {
            const double want = (1 - f) * table[static_cast<std::size_t>(k0)][ch] +
                                f * table[static_cast<std::size_t>(k0 + 1)][ch];
            worst = std::max(worst, static_cast<int>(std::ceil(std::abs(got[ch] - want) - 1e-9)));
          }
          ASSERT_EQ(got[3], 255) << "pixel " << p << "," << q << " is not opaque";
        }
      EXPECT_LE(worst, 1);
    }
  }
}

TEST(FieldPixels, EverySimdTargetGivesThePortableTargetsPixels) {
  const std::vector<sph::SimdTarget> targets = sph::available_simd_targets();
  const sph::SimdTarget portable = targets.back();
  const ColorTable& jet = color_table("jet");
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    const Case c = random_case(100 + seed);
    const FieldPixels ref = colour(c, jet, portable);
    for (const sph::SimdTarget t : targets) {
      SCOPED_TRACE(sph::simd_target_name(t) + " seed " + std::to_string(seed));
      const FieldPixels got = colour(c, jet, t);
      ASSERT_EQ(got.width, ref.width);
      ASSERT_EQ(got.height, ref.height);
      ASSERT_EQ(got.rgba.size(), ref.rgba.size());
      // The same operations in every target; a last-bit rounding may move a speed across
      // one step of the fine table (at most one level).
      std::size_t differing = 0;
      int worst = 0;
      for (std::size_t i = 0; i < ref.rgba.size(); ++i) {
        const int d = std::abs(got.rgba[i] - ref.rgba[i]);
        differing += d != 0;
        worst = std::max(worst, d);
      }
      EXPECT_LE(worst, 1);
      EXPECT_LE(differing, ref.rgba.size() / 1000);
    }
  }
}

TEST(FieldPixels, ARectangleOutsideTheFrameGivesAnEmptyBlock) {
  Case c = random_case(7);
  c.x0 += 1e3;
  c.x1 += 1e3;
  const FieldPixels px = colour(c, color_table("jet"), sph::kSimdAuto);
  EXPECT_EQ(px.width * px.height, 0);
  EXPECT_TRUE(px.rgba.empty());
}

}  // namespace
