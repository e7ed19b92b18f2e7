#include "render/field_pixels.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "render/field_pixels_rows.hpp"
#include "render/row_bands.hpp"

namespace magchain {

namespace {

// The pixels [p0, p1) of a frame axis whose centres fall in [e0, e1) (GL's rule for
// the pixels a rectangle covers), clipped to [0, n).
void covered(double e0, double e1, int n, int& p0, int& p1) {
  p0 = std::clamp(static_cast<int>(std::ceil(e0 - 0.5)), 0, n);
  p1 = std::clamp(static_cast<int>(std::ceil(e1 - 0.5)), 0, n);
}

// Where a pixel centre falls among n samples spread over [e0, e1): the two samples
// either side of it (clamped to the edge) and the weight of the second.
struct Tap {
  int a, b;
  float f;
};
Tap tap(double centre, double e0, double e1, int n) {
  const double t = (centre - e0) / (e1 - e0) * n - 0.5;
  const double fl = std::floor(t);
  const int i = static_cast<int>(fl);
  return {std::clamp(i, 0, n - 1), std::clamp(i + 1, 0, n - 1), static_cast<float>(t - fl)};
}

constexpr int kFineEntries = 4096;

// The colour at t = 255 j / (kFineEntries - 1) for every j: entries k and k + 1 of the
// table mixed by the fraction of t, rounded, with alpha 255, in the frame's byte order.
std::vector<std::uint32_t> fine_table(const ColorTable& colors) {
  std::vector<std::uint32_t> out(kFineEntries);
  for (int j = 0; j < kFineEntries; ++j) {
    const double t = 255.0 * j / (kFineEntries - 1);
    const auto k = std::min<std::size_t>(static_cast<std::size_t>(t), 254);
    const double f = t - static_cast<double>(k);
    std::uint8_t rgba[4] = {0, 0, 0, 255};
    for (std::size_t ch = 0; ch < 3; ++ch) {
      const double lo = colors[k][ch], hi = colors[k + 1][ch];
      rgba[ch] = static_cast<std::uint8_t>(lo + f * (hi - lo) + 0.5);
    }
    std::memcpy(&out[static_cast<std::size_t>(j)], rgba, 4);
  }
  return out;
}

}  // namespace

void colour_field(const std::vector<float>& speed, int nx, int nz, double x0, double z0, double x1,
                  double z1, double vmax, const ColorTable& colors, double cx, double cz,
                  double ppu, int w, int h, FieldPixels& out, sph::SimdTarget simd) {
  out.x = out.y = out.width = out.height = 0;
  if (nx <= 0 || nz <= 0 || speed.size() < static_cast<std::size_t>(nx) * nz) {
    out.rgba.clear();
    return;
  }
  // The rectangle in frame pixels (GL: x right, y up from the bottom row).
  const double ex0 = (x0 - cx) * ppu + 0.5 * w, ex1 = (x1 - cx) * ppu + 0.5 * w;
  const double ey0 = (z0 - cz) * ppu + 0.5 * h, ey1 = (z1 - cz) * ppu + 0.5 * h;
  int px0, px1, py0, py1;
  covered(ex0, ex1, w, px0, px1);
  covered(ey0, ey1, h, py0, py1);
  if (px1 <= px0 || py1 <= py0) {
    out.rgba.clear();
    return;
  }
  out.x = px0;
  out.y = py0;
  out.width = px1 - px0;
  out.height = py1 - py0;
  out.rgba.resize(static_cast<std::size_t>(out.width) * out.height * 4);
  // Where each pixel centre falls among the samples, along each axis.
  auto taps = [](int p0, int p1, double e0, double e1, int n) {
    PixelTaps t;
    t.n = p1 - p0;
    const std::size_t padded = static_cast<std::size_t>((t.n + kPixelLanes - 1) / kPixelLanes * kPixelLanes);
    t.a.assign(padded, 0);
    t.b.assign(padded, 0);
    t.f.assign(padded, 0.0f);
    for (int p = p0; p < p1; ++p) {
      const Tap k = tap(p + 0.5, e0, e1, n);
      const auto i = static_cast<std::size_t>(p - p0);
      t.a[i] = k.a;
      t.b[i] = k.b;
      t.f[i] = k.f;
    }
    return t;
  };
  const PixelTaps columns = taps(px0, px1, ex0, ex1, nx), rows = taps(py0, py1, ey0, ey1, nz);
  // The colour table, linearly interpolated between its 256 entries, tabulated at
  // kFineEntries points as packed RGBA: one load a pixel. Rounding the speed to the nearest
  // point moves t by at most 0.031 of an entry, so a channel by less than one level where
  // neighbouring entries differ by fewer than 16 levels.
  const std::vector<std::uint32_t> fine = fine_table(colors);
  const float top = static_cast<float>(kFineEntries - 1);
  const float scale = static_cast<float>(top / vmax);
  for_row_bands(out.height, [&](int lo, int hi) {
    colour_pixel_rows(speed.data(), nx, rows, columns, fine.data(), scale, top, out.rgba.data(),
                      lo, hi, simd);
  });
}

}  // namespace magchain
