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

void ScatterSliceStamps(const std::vector<SliceStamp>& stamps, const SliceRowGrid& g, double h,
                        double volume, const SliceSums& sums) {
  const hn::CappedTag<double, kSliceLanes> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const sph::QuinticKernel kernel(h);
  const double rc2 = kernel.rcut * kernel.rcut, s = g.spacing;
  const auto inv_h = hn::Set(d, kernel.inv_h), scale = hn::Set(d, volume * kernel.sigma);
  const auto m6 = hn::Set(d, -6.0), p15 = hn::Set(d, 15.0);
  // The lanes' offsets from a block's first sample, in world units: 0, s, 2 s, ...
  const auto offsets = hn::Mul(hn::Iota(d, 0.0), hn::Set(d, s));
  const auto block_step = hn::Set(d, lanes * s);
  for (const SliceStamp& p : stamps) {
    const double r2_plane = rc2 - p.dy2;
    if (r2_plane <= 0) continue;
    const double reach = std::sqrt(r2_plane);
    const int k0 = std::max(0, static_cast<int>(std::ceil((p.pz - reach - g.z0) / s - 0.5)));
    const int k1 =
        std::min(g.nz - 1, static_cast<int>(std::floor((p.pz + reach - g.z0) / s - 0.5)));
    const auto vx = hn::Set(d, p.vx), vy = hn::Set(d, p.vy), vz = hn::Set(d, p.vz);
    for (int k = k0; k <= k1; ++k) {
      const double ez = g.z0 + (k + 0.5) * s - p.pz;
      const double rem = r2_plane - ez * ez;  // the row's half-chord, squared
      if (rem <= 0) continue;
      const double half = std::sqrt(rem);
      const int i0 = std::max(0, static_cast<int>(std::ceil((p.px - half - g.x0) / s - 0.5)));
      const int i1 =
          std::min(g.nx - 1, static_cast<int>(std::floor((p.px + half - g.x0) / s - 0.5)));
      if (i0 > i1) continue;
      const auto rz2 = hn::Set(d, ez * ez + p.dy2);
      const std::size_t row = static_cast<std::size_t>(k) * sums.stride;
      double* HWY_RESTRICT w = sums.w + row;
      double* HWY_RESTRICT ux = sums.ux + row;
      double* HWY_RESTRICT uy = sums.uy + row;
      double* HWY_RESTRICT uz = sums.uz + row;
      // ex of the block's samples: the first block starts at sample i0.
      auto ex = hn::Add(hn::Set(d, g.x0 + (i0 + 0.5) * s - p.px), offsets);
      const int end = i0 + ((i1 - i0) / kSliceLanes + 1) * kSliceLanes;  // whole blocks
      for (int i = i0; i < end; i += lanes, ex = hn::Add(ex, block_step)) {
        const auto q = hn::Mul(hn::Sqrt(hn::MulAdd(ex, ex, rz2)), inv_h);
        hn::Vec<decltype(d)> a, b, c;
        sph::HWY_NAMESPACE::QuinticBrackets(d, q, a, b, c);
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

namespace magchain {

void scatter_slice_stamps(const std::vector<SliceStamp>& stamps, const SliceRowGrid& grid, double h,
                          double volume, const SliceSums& sums) {
  using Fn = decltype(HWY_STATIC_DISPATCH(ScatterSliceStamps));
  static const sph::SimdEntry<Fn> table[] = MAGCHAIN_SIMD_TABLE(ScatterSliceStamps);
  sph::pick_simd(sph::kSimdAuto, table)(stamps, grid, h, volume, sums);
}

}  // namespace magchain
#endif  // HWY_ONCE
