// The Fig. 2 view's speed field coloured on the CPU, pixel by pixel, as the field shader
// (shaders/field.frag) colours it on the GPU: the samples interpolated bilinearly at each
// pixel centre of the rectangle they cover (a GL_LINEAR texture clamped to its edges),
// divided by vmax and clamped to [0, 1], and mapped through the colour table with linear
// interpolation between its 256 entries (tabulated at 4096 points: one lookup a pixel, at
// most one level from the exact mix). The renderer copies the block into the frame
// (llvmpipe spends several times as long shading the same rectangle through two filtered
// texture fetches per pixel).
#pragma once
#include <cstdint>
#include <vector>

#include "engine/sph/simd_target.hpp"
#include "render/colormap.hpp"

namespace magchain {

// A block of pixels in the frame's GL order (row 0 at the bottom).
struct FieldPixels {
  int x = 0, y = 0, width = 0, height = 0;  // its place in the frame and its size
  std::vector<std::uint8_t> rgba;           // width * height * 4, opaque
};

// speed: nx * nz samples, row 0 at z0; the rectangle [x0, x1] x [z0, z1] of the plane seen
// at ppu pixels per unit around (cx, cz), in a w x h frame. Into `out`, whose buffer is
// reused from frame to frame (every pixel of the block is written; an empty block when
// the rectangle is outside the frame).
void colour_field(const std::vector<float>& speed, int nx, int nz, double x0, double z0, double x1,
                  double z1, double vmax, const ColorTable& colors, double cx, double cz,
                  double ppu, int w, int h, FieldPixels& out,
                  sph::SimdTarget simd = sph::kSimdAuto);

}  // namespace magchain
