// The inner loops of the Fig. 2 view's CPU colouring (field_pixels.hpp), in the vector
// lanes of the best SIMD target this CPU has (Google Highway, chosen at run time as the
// SPH pair passes choose theirs: engine/sph/simd_dispatch.hpp): each sample row the band
// needs is mixed along x at every pixel column first; then each pixel is the mix of the
// two such rows either side of its height, scaled, clamped and looked up in the fine
// colour table. The pixel loop reads contiguous rows (a gather per pixel and sample was
// slower than the scalar code on AVX-512: bench_render, "of which the colouring").
// Every target does the same operations in the same order as the portable one; they can
// differ by a rounding of the last bit, so by one step of the fine table (at most one
// colour level) where a speed falls on a step's boundary.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/sph/simd_target.hpp"

namespace magchain {

// Where each pixel along an axis falls among the samples: pixel i mixes samples a[i]
// and b[i] with weight f[i] of the second. Padded past n to a whole number of the widest
// target's lanes (the padding reads sample 0; nothing of it is stored).
struct PixelTaps {
  int n = 0;
  std::vector<std::int32_t> a, b;
  std::vector<float> f;
};
inline constexpr int kPixelLanes = 16;

// Pixel rows [lo, hi) of a block columns.n pixels wide, 4 bytes a pixel (row q at
// dst + 4 q columns.n): pixel (i, q) = fine[round(clamp(s scale, 0, top))] (NaN counts
// as 0), s the samples of `speed` (rows of nx) mixed by column tap i, then by row tap q.
// fine has top + 1 entries.
void colour_pixel_rows(const float* speed, int nx, const PixelTaps& rows,
                       const PixelTaps& columns, const std::uint32_t* fine, float scale,
                       float top, std::uint8_t* dst, int lo, int hi,
                       sph::SimdTarget simd = sph::kSimdAuto);

}  // namespace magchain
