#include "render/field_pixels_rows.hpp"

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
  const hn::CappedTag<float, kPixelLanes> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto vscale = hn::Set(d, scale), vtop = hn::Set(d, top), half = hn::Set(d, 0.5f);
  const auto zero = hn::Zero(d);
  const int width = columns.n;
  const std::int32_t* HWY_RESTRICT ia = columns.a.data();
  const std::int32_t* HWY_RESTRICT ib = columns.b.data();
  const float* HWY_RESTRICT fw = columns.f.data();
  // The samples' row at a pixel row's height, padded to whole blocks of lanes.
  std::vector<float> mixed(static_cast<std::size_t>(nx) + kPixelLanes);
  float* HWY_RESTRICT r = mixed.data();
  HWY_ALIGN std::uint32_t last[kPixelLanes];
  for (int q = lo; q < hi; ++q) {
    const float* HWY_RESTRICT a = speed + static_cast<std::size_t>(rows.a[q]) * nx;
    const float* HWY_RESTRICT b = speed + static_cast<std::size_t>(rows.b[q]) * nx;
    const auto fz = hn::Set(d, rows.f[q]);
    int i = 0;
    for (; i + lanes <= nx; i += lanes) {
      const auto va = hn::LoadU(d, a + i);
      hn::StoreU(hn::Add(va, hn::Mul(fz, hn::Sub(hn::LoadU(d, b + i), va))), d, r + i);
    }
    for (; i < nx; ++i) r[i] = a[i] + rows.f[q] * (b[i] - a[i]);
    std::uint8_t* HWY_RESTRICT out = dst + static_cast<std::size_t>(q) * width * 4;
    auto pixels = [&](int p) {
      const auto ra = hn::GatherIndex(d, r, hn::LoadU(di, ia + p));
      const auto rb = hn::GatherIndex(d, r, hn::LoadU(di, ib + p));
      const auto v = hn::Add(ra, hn::Mul(hn::LoadU(d, fw + p), hn::Sub(rb, ra)));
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
