#include "render/field_pixels_rows.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>

// Compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/field_pixels_rows.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magchain::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void ColourPixelRows(const float* HWY_RESTRICT speed, int nx, const PixelTaps& rows,
                     const PixelTaps& columns, const std::uint32_t* HWY_RESTRICT fine,
                     float scale, float top, std::uint8_t* HWY_RESTRICT dst, int lo, int hi) {
  if (lo >= hi) return;
  const hn::CappedTag<float, kPixelLanes> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto vscale = hn::Set(d, scale), vtop = hn::Set(d, top), half = hn::Set(d, 0.5f);
  const auto zero = hn::Zero(d);
  const int width = columns.n;
  const std::size_t padded = columns.a.size();  // width, up to whole blocks of lanes
  // The sample rows these pixel rows mix (the taps rise with the row).
  const int k0 = std::min(rows.a[lo], rows.b[lo]), k1 = std::max(rows.a[hi - 1], rows.b[hi - 1]);
  // Each of them mixed along x at every pixel column first (the same bilinear mix).
  std::vector<float> across(static_cast<std::size_t>(k1 - k0 + 1) * padded);
  for (int k = k0; k <= k1; ++k) {
    const float* HWY_RESTRICT s = speed + static_cast<std::size_t>(k) * nx;
    float* HWY_RESTRICT out = across.data() + static_cast<std::size_t>(k - k0) * padded;
    for (std::size_t i = 0; i < padded; ++i) {
      const float a = s[columns.a[i]], b = s[columns.b[i]];
      out[i] = a + columns.f[i] * (b - a);
    }
  }
  HWY_ALIGN std::uint32_t last[kPixelLanes];
  for (int q = lo; q < hi; ++q) {
    const float* HWY_RESTRICT a = across.data() + static_cast<std::size_t>(rows.a[q] - k0) * padded;
    const float* HWY_RESTRICT b = across.data() + static_cast<std::size_t>(rows.b[q] - k0) * padded;
    const auto fz = hn::Set(d, rows.f[q]);
    std::uint8_t* HWY_RESTRICT out = dst + static_cast<std::size_t>(q) * width * 4;
    auto pixels = [&](int p) {
      const auto va = hn::LoadU(d, a + p);
      const auto v = hn::Add(va, hn::Mul(fz, hn::Sub(hn::LoadU(d, b + p), va)));
      const auto x = hn::Mul(v, vscale);
      // Clamped to [0, top]; NaN (it compares greater than nothing) takes 0.
      const auto c = hn::IfThenElseZero(hn::Gt(x, zero), hn::Min(x, vtop));
      return hn::GatherIndex(du, fine, hn::ConvertTo(di, hn::Add(c, half)));
    };
    int p = 0;
    for (; p + lanes <= width; p += lanes)
      hn::StoreU(pixels(p), du, reinterpret_cast<std::uint32_t*>(out + 4 * p));
    if (p < width) {  // the row's last pixels: the taps are padded, the block's row is not
      hn::Store(pixels(p), du, last);
      std::memcpy(out + 4 * p, last, 4 * static_cast<std::size_t>(width - p));
    }
  }
}

}  // namespace magchain::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/sph/simd_dispatch.hpp"

namespace magchain {

void colour_pixel_rows(const float* speed, int nx, const PixelTaps& rows,
                       const PixelTaps& columns, const std::uint32_t* fine, float scale,
                       float top, std::uint8_t* dst, int lo, int hi, sph::SimdTarget simd) {
  using Fn = decltype(HWY_STATIC_DISPATCH(ColourPixelRows));
  static const sph::SimdEntry<Fn> table[] = MAGCHAIN_SIMD_TABLE(ColourPixelRows);
  sph::pick_simd(simd, table)(speed, nx, rows, columns, fine, scale, top, dst, lo, hi);
}

}  // namespace magchain
#endif  // HWY_ONCE
