#include "render/sph_slice_rows.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sph/kernel_quintic.hpp"

// Compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/sph_slice_rows.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "engine/sph/neighbour_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace magchain::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The rows [row0, row1) of the grid only.
void ScatterSliceStamps(const std::vector<SliceStamp>& stamps, const SliceRowGrid& g, double h,
                        double volume, const SliceSums& sums, int row0, int row1) {
  const hn::CappedTag<float, kSliceLanes> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const sph::QuinticKernel kernel(h);
  const double rc2 = kernel.rcut * kernel.rcut, s = g.spacing, inv_s = 1.0 / s;
  const auto inv_h = hn::Set(d, static_cast<float>(kernel.inv_h));
  const auto scale = hn::Set(d, static_cast<float>(volume * kernel.sigma));
  const auto m6 = hn::Set(d, -6.0f), p15 = hn::Set(d, 15.0f);
  // The lanes' offsets from a block's first sample, in world units: 0, s, 2 s, ...
  const auto offsets = hn::Mul(hn::Iota(d, 0.0f), hn::Set(d, static_cast<float>(s)));
  const auto block_step = hn::Set(d, static_cast<float>(lanes * s));
  for (const SliceStamp& p : stamps) {
    const double r2_plane = rc2 - p.dy2;
    if (r2_plane <= 0) continue;
    const double reach = std::sqrt(r2_plane);
    const int k0 =
        std::max(row0, static_cast<int>(std::ceil((p.pz - reach - g.z0) * inv_s - 0.5)));
    const int k1 =
        std::min(row1 - 1, static_cast<int>(std::floor((p.pz + reach - g.z0) * inv_s - 0.5)));
    // The stamp's square of samples: every row takes the same whole blocks across it (a
    // sample beyond the cut-off has weight exactly zero and adds nothing), so a row costs
    // no square root and no span of its own.
    const int i0 = std::max(0, static_cast<int>(std::ceil((p.px - reach - g.x0) * inv_s - 0.5)));
    const int i1 =
        std::min(g.nx - 1, static_cast<int>(std::floor((p.px + reach - g.x0) * inv_s - 0.5)));
    if (i0 > i1 || k0 > k1) continue;
    const int end = i0 + ((i1 - i0) / kSliceLanes + 1) * kSliceLanes;  // whole blocks
    const auto vx = hn::Set(d, static_cast<float>(p.vx));
    const auto vy = hn::Set(d, static_cast<float>(p.vy));
    const auto vz = hn::Set(d, static_cast<float>(p.vz));
    // ex of the first block's samples.
    const auto ex0 = hn::Add(hn::Set(d, static_cast<float>(g.x0 + (i0 + 0.5) * s - p.px)), offsets);
    for (int k = k0; k <= k1; ++k) {
      const double ez = g.z0 + (k + 0.5) * s - p.pz;
      if (ez * ez >= r2_plane) continue;  // the row is out of reach
      const auto rz2 = hn::Set(d, static_cast<float>(ez * ez + p.dy2));
      const std::size_t row = static_cast<std::size_t>(k) * sums.stride;
      float* HWY_RESTRICT w = sums.w + row;
      float* HWY_RESTRICT ux = sums.ux + row;
      float* HWY_RESTRICT uy = sums.uy + row;
      float* HWY_RESTRICT uz = sums.uz + row;
      auto ex = ex0;
      for (int i = i0; i < end; i += lanes, ex = hn::Add(ex, block_step)) {
        hn::Vec<decltype(d)> a, b, c;
        sph::HWY_NAMESPACE::QuinticBrackets(d, hn::Sqrt(hn::MulAdd(ex, ex, rz2)), inv_h, a, b, c);
        const auto a2 = hn::Mul(a, a), b2 = hn::Mul(b, b), c2 = hn::Mul(c, c);
        const auto wv = hn::Mul(scale, hn::MulAdd(p15, hn::Mul(hn::Mul(c2, c2), c),
                                                  hn::MulAdd(m6, hn::Mul(hn::Mul(b2, b2), b),
                                                             hn::Mul(hn::Mul(a2, a2), a))));
        hn::StoreU(hn::Add(hn::LoadU(d, w + i), wv), d, w + i);
        hn::StoreU(hn::MulAdd(wv, vx, hn::LoadU(d, ux + i)), d, ux + i);
        hn::StoreU(hn::MulAdd(wv, vy, hn::LoadU(d, uy + i)), d, uy + i);
        hn::StoreU(hn::MulAdd(wv, vz, hn::LoadU(d, uz + i)), d, uz + i);
      }
    }
  }
}

}  // namespace magchain::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/sph/simd_dispatch.hpp"
#include "render/row_bands.hpp"

namespace magchain {

void scatter_slice_stamps(const std::vector<SliceStamp>& stamps, const SliceRowGrid& grid, double h,
                          double volume, const SliceSums& sums) {
  using Fn = decltype(HWY_STATIC_DISPATCH(ScatterSliceStamps));
  static const sph::SimdEntry<Fn> table[] = MAGCHAIN_SIMD_TABLE(ScatterSliceStamps);
  const auto scatter = sph::pick_simd(sph::kSimdAuto, table);
  // Bands of rows (row_bands.hpp): every sample's sum is added in the stamps' order.
  for_row_bands(grid.nz, [&](int lo, int hi) { scatter(stamps, grid, h, volume, sums, lo, hi); });
}

}  // namespace magchain
#endif  // HWY_ONCE
