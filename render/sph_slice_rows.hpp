// The inner loop of the SPH slice field (sph_slice_field.hpp): every particle image within
// 3h of the plane adds V W(r) and V W(r) v to the samples of each grid row within its
// reach, each row across the same whole blocks of kSliceLanes samples (the square of
// samples around the particle) in the vector lanes of the best SIMD target this CPU has
// (Google Highway, chosen at run time as the SPH pair passes choose theirs:
// engine/sph/simd_dispatch.hpp). Beyond the cut-off the weight is exactly zero, so the
// samples of the square outside the particle's circle, and the blocks' extra samples (the
// rows' padding), change nothing; a row then costs no square root or span of its own. The
// lanes and the sums are single precision: the field is for the picture (8-bit colour),
// and twice the lanes halve the blocks of a row (a square is 10-30 samples wide).
#pragma once
#include <cstddef>
#include <vector>

namespace magchain {

inline constexpr int kSliceLanes = 16;  // a multiple of every target's float lane count

// A particle, or one of its periodic images, in reach of the plane.
struct SliceStamp {
  double px, pz;      // its place on the plane
  double dy2;         // its distance from the plane, squared
  double vx, vy, vz;  // its velocity
};

struct SliceSums {
  float *w, *ux, *uy, *uz;  // nz rows of `stride` >= nx + kSliceLanes samples each
  std::size_t stride;
};

struct SliceRowGrid {
  double x0, z0, spacing;
  int nx, nz;
};

// sums += the stamps' weights (h the smoothing length, volume V = dx^3), in bands of rows
// (row_bands.hpp).
void scatter_slice_stamps(const std::vector<SliceStamp>& stamps, const SliceRowGrid& grid, double h,
                          double volume, const SliceSums& sums);

}  // namespace magchain
