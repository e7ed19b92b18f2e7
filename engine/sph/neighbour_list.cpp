#include "engine/sph/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#ifndef MAGCHAIN_SPH_CANDIDATE_RUN
#define MAGCHAIN_SPH_CANDIDATE_RUN
namespace magchain::sph {
constexpr int kGroup = 4;  // particles of a cell filtered together (CompactGroup)
// A run of m candidates for the distance filter (positions and indices), readable
// kFilterLanes past m. The positions are in single precision (CopyShifted); see
// NeighbourList::build for the thresholds that make the filter keep every pair within
// the list radius.
struct CandidateRun {
  const float *x, *y, *z;
  const std::int32_t* j;
  int m;
};
// The filter's vectors hold twice the lanes of the passes' (floats, not doubles); its
// candidate arrays and output buffers are readable and writable this far past their ends.
constexpr int kFilterLanes = 2 * NeighbourList::kRowPad;
// With 4 or 8 lanes (AVX2, SSE4, the portable target, NEON; SVE and RVV up to 256 bits):
// for each mask of kept lanes, the lanes in the order that moves the kept ones first (then
// the others), for TableLookupLanes. At namespace scope: a local table (as Highway's own
// Compress tables) may be copied onto the stack at every call.
template <int L>
struct KeptFirst {
  std::uint8_t lane[1 << L][L];
  constexpr KeptFirst() : lane{} {
    for (int m = 0; m < (1 << L); ++m) {
      int k = 0;
      for (int b = 0; b < L; ++b)
        if (m >> b & 1) lane[m][k++] = static_cast<std::uint8_t>(b);
      for (int b = 0; b < L; ++b)
        if (!(m >> b & 1)) lane[m][k++] = static_cast<std::uint8_t>(b);
    }
  }
};
inline constexpr KeptFirst<4> kKeptFirst4{};
inline constexpr KeptFirst<8> kKeptFirst8{};
}  // namespace magchain::sph
#endif

// The distance filter of the build, compiled once per SIMD target
// (engine/sph/simd_target.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/sph/neighbour_list.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magchain::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// For the G particles p of one cell (at xi[p], yi[p], zi[p]), which share their
// candidates: writes the candidates with squared distance below r2, run after run, in
// candidate order, those at f2 or beyond to far + p * stride (kSplit) and the others to
// near + p * stride, and how many to n_far[p] and n_near[p]. Each particle finds itself
// among the near ones (at distance 0; the caller takes it out). Each vector of candidates
// is loaded once for the G particles. Lanes past a run's end are left out; each particle's
// far and near have room for the runs' candidates and kFilterLanes entries more.
// Single precision (twice the lanes of double): the caller's thresholds r2 and f2 hold the
// bound of the roundings (NeighbourList::build). The squared distance is (dx^2 + dy^2) +
// dz^2 without fused multiply-adds on every target (this file is compiled with
// -ffp-contract=off), so all targets keep the same candidates.
// On AVX2, GCC's SLP vectorizer packs the four particles' output pointers (of, on) into
// vectors kept on the stack, and takes them apart again at every store: 20.4-21.0 ms a
// build without it against 23.2-23.9 (TG3D nx = 46, one thread). SSE4 is the same speed
// either way, and AVX-512 keeps it (without it for the whole file, AVX-512's builds were
// 3 % slower), so AVX2 alone. The file's -ffp-contract=off still holds in this
// function (objdump shows no fused multiply-add in it). GCC's attribute (clang has no such
// switch and would warn).
#if HWY_TARGET == HWY_AVX2 && defined(__GNUC__) && !defined(__clang__)
#define MAGCHAIN_FILTER_ATTR __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define MAGCHAIN_FILTER_ATTR
#endif
template <int G, bool kSplit>
MAGCHAIN_FILTER_ATTR void CompactGroup(const double* xi, const double* yi, const double* zi,
                                       const CandidateRun* runs, int nruns, float r2, float f2,
                                       std::int32_t* far, std::int32_t* near, std::int64_t stride,
                                       int* n_far, int* n_near) {
  const hn::CappedTag<float, kFilterLanes> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto vr2 = hn::Set(d, r2), vf2 = hn::Set(d, f2);
  // Where each particle's next far and near entries go.
  std::int32_t *of[G], *on[G];
  for (int p = 0; p < G; ++p) {
    of[p] = far + p * stride;
    on[p] = near + p * stride;
  }
  const float *cx = nullptr, *cy = nullptr, *cz = nullptr;
  const std::int32_t* cj = nullptr;
  // The lanes of a mask as the bits of an integer.
  const auto bits = [](auto tag, auto mask) HWY_ATTR -> unsigned {
#if HWY_TARGET <= HWY_AVX3
    (void)tag;
    return _cvtmask16_u32(mask.raw);  // straight from the mask register
#else
    std::uint8_t b[8] = {};
    hn::StoreMaskBits(tag, mask, b);
    return b[0] | unsigned{b[1]} << 8;
#endif
  };
  // Stores the lanes of j set in keep, moved to the front of the vector, at o; the vector
  // is stored whole (the lanes past the kept ones are overwritten next or left past the
  // count).
  // (j was loaded from src).
  const auto store_kept = [&](unsigned keep, hn::Vec<decltype(di)> j, const std::int32_t* src,
                              std::int32_t* o) HWY_ATTR {
#if HWY_TARGET <= HWY_AVX3
    // vpcompressd in a register (Highway's CompressStore stores through memory, which is
    // slow on some CPUs).
    (void)src;
    hn::StoreU(hn::VFromD<decltype(di)>{_mm512_maskz_compress_epi32(_cvtu32_mask16(keep), j.raw)},
               di, o);
#elif HWY_TARGET == HWY_SCALAR
    (void)keep;
    (void)src;
    hn::StoreU(j, di, o);
#else
    if (lanes > 8) {  // scalable vectors wider than the tables (SVE at 512 bits): one by one
      for (unsigned left = keep; left != 0; left &= left - 1) *o++ = src[__builtin_ctz(left)];
    } else {
      const hn::Rebind<std::uint8_t, decltype(di)> du8;
      const std::uint8_t* order = lanes == 8 ? kKeptFirst8.lane[keep] : kKeptFirst4.lane[keep];
      const auto idx = hn::PromoteTo(di, hn::LoadU(du8, order));
      hn::StoreU(hn::TableLookupLanes(j, hn::IndicesFromVec(di, idx)), di, o);
    }
#endif
  };
  // The particles' positions broadcast once, before the loops (in registers: broadcast
  // from memory in the loop, each was a load a vector). Scalable vectors cannot be held in
  // arrays; there the broadcasts stay in the loop.
#if HWY_HAVE_SCALABLE
  const auto px = [&](int p) HWY_ATTR { return hn::Set(d, static_cast<float>(xi[p])); };
  const auto py = [&](int p) HWY_ATTR { return hn::Set(d, static_cast<float>(yi[p])); };
  const auto pz = [&](int p) HWY_ATTR { return hn::Set(d, static_cast<float>(zi[p])); };
#else
  hn::Vec<decltype(d)> bx[G], by[G], bz[G];
  for (int p = 0; p < G; ++p) {
    bx[p] = hn::Set(d, static_cast<float>(xi[p]));
    by[p] = hn::Set(d, static_cast<float>(yi[p]));
    bz[p] = hn::Set(d, static_cast<float>(zi[p]));
  }
  const auto px = [&](int p) HWY_ATTR { return bx[p]; };
  const auto py = [&](int p) HWY_ATTR { return by[p]; };
  const auto pz = [&](int p) HWY_ATTR { return bz[p]; };
#endif
  // One vector of candidates from k on; `in`: the lanes that are candidates (all but in the
  // last vector).
  const auto one = [&](int k, unsigned in) HWY_ATTR {
    const auto X = hn::LoadU(d, cx + k), Y = hn::LoadU(d, cy + k), Z = hn::LoadU(d, cz + k);
    const auto j = hn::LoadU(di, cj + k);
    for (int p = 0; p < G; ++p) {
      const auto dx = hn::Sub(px(p), X);
      const auto dy = hn::Sub(py(p), Y);
      const auto dz = hn::Sub(pz(p), Z);
      const auto d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
      const unsigned keep = bits(d, hn::Lt(d2, vr2)) & in;
      if (kSplit) {
        const unsigned keep_far = keep & bits(d, hn::Ge(d2, vf2)), keep_near = keep & ~keep_far;
        store_kept(keep_far, j, cj + k, of[p]);
        of[p] += __builtin_popcount(keep_far);
        store_kept(keep_near, j, cj + k, on[p]);
        on[p] += __builtin_popcount(keep_near);
      } else {
        store_kept(keep, j, cj + k, on[p]);
        on[p] += __builtin_popcount(keep);
      }
    }
  };
  const unsigned all = (1u << lanes) - 1;
  for (int r = 0; r < nruns; ++r) {
    cx = runs[r].x;
    cy = runs[r].y;
    cz = runs[r].z;
    cj = runs[r].j;
    const int m = runs[r].m;
    int k = 0;
    for (; k + lanes <= m; k += lanes) one(k, all);
    if (k < m) one(k, (1u << (m - k)) - 1);
  }
  for (int p = 0; p < G; ++p) {
    n_far[p] = static_cast<int>(of[p] - (far + p * stride));
    n_near[p] = static_cast<int>(on[p] - (near + p * stride));
  }
}

#undef MAGCHAIN_FILTER_ATTR

// CompactGroup for a group of 1 to kGroup particles, split at f2 unless split is false.
void CompactWithin(int group, const double* xi, const double* yi, const double* zi,
                   const CandidateRun* runs, int nruns, float r2, float f2, bool split,
                   std::int32_t* far, std::int32_t* near, std::int64_t stride, int* n_far,
                   int* n_near) {
  const auto run = [&](auto g, auto with_split) HWY_ATTR {
    CompactGroup<decltype(g)::value, decltype(with_split)::value>(xi, yi, zi, runs, nruns, r2, f2,
                                                                  far, near, stride, n_far, n_near);
  };
  const auto with = [&](auto with_split) HWY_ATTR {
    switch (group) {
      case 1:
        return run(std::integral_constant<int, 1>{}, with_split);
      case 2:
        return run(std::integral_constant<int, 2>{}, with_split);
      case 3:
        return run(std::integral_constant<int, 3>{}, with_split);
      default:
        return run(std::integral_constant<int, 4>{}, with_split);
    }
  };
  if (split)
    with(std::true_type{});
  else
    with(std::false_type{});
}

// Copies the len particles of one cell (positions moved by a periodic shift and rounded
// to single precision, and their list entries: index times NeighbourList::kEntryScale)
// into the candidate arrays, in whole vectors: the sources are readable, and the
// destinations writable, up to a whole vector of kRowPad past len (the lanes past len are
// written over by the next cell or left past the candidates).
void CopyShifted(const double* HWY_RESTRICT x0, const double* HWY_RESTRICT y0,
                 const double* HWY_RESTRICT z0, const std::int32_t* HWY_RESTRICT j0, int len,
                 double shx, double shy, double shz, float* HWY_RESTRICT X, float* HWY_RESTRICT Y,
                 float* HWY_RESTRICT Z, std::int32_t* HWY_RESTRICT J) {
  const hn::CappedTag<double, NeighbourList::kRowPad> d;
  const hn::Rebind<float, decltype(d)> df;
  const hn::Rebind<std::int32_t, decltype(d)> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  static_assert(NeighbourList::kEntryScale == 1 << 3, "entries are indices shifted by 3");
  const auto vx = hn::Set(d, shx), vy = hn::Set(d, shy), vz = hn::Set(d, shz);
  for (int k = 0; k < len; k += lanes) {
    hn::StoreU(hn::DemoteTo(df, hn::Add(hn::LoadU(d, x0 + k), vx)), df, X + k);
    hn::StoreU(hn::DemoteTo(df, hn::Add(hn::LoadU(d, y0 + k), vy)), df, Y + k);
    hn::StoreU(hn::DemoteTo(df, hn::Add(hn::LoadU(d, z0 + k), vz)), df, Z + k);
    hn::StoreU(hn::ShiftLeft<3>(hn::LoadU(di, j0 + k)), di, J + k);
  }
}

}  // namespace magchain::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "engine/core_loan.hpp"
#include "engine/sph/simd_dispatch.hpp"

namespace magchain::sph {

NeighbourList::NeighbourList(const PeriodicBox& box, double rcut, double skin, int threads,
                             SimdTarget simd, double inner)
    : box_(box),
      rcut_(rcut),
      skin_(skin),
      inner_(std::max(inner, 0.0)),
      threads_(threads > 0 ? threads : omp_get_max_threads()),
      simd_(resolve(simd)) {
  for (int k = 0; k < 3; ++k) {
    if (box.L[k] < 3 * rcut * (1 - 1e-12))
      throw std::invalid_argument("box length " + std::to_string(box.L[k]) +
                                  " holds fewer than 3 cells of the cut-off " +
                                  std::to_string(rcut));
    // The skin shrinks if needed so that 3 cells of rcut + skin still fit.
    skin_ = std::min(skin_, box.L[k] / 3 - rcut);
  }
  skin_ = std::max(skin_, 0.0);
  radius_ = rcut_ + skin_;
  reach_ = 2;
  for (int k = 0; k < 3; ++k)
    if (std::floor(box.L[k] / (0.5 * radius_) * (1 + 1e-12)) < 5) reach_ = 1;
  const double min_cell = radius_ / reach_;
  for (int k = 0; k < 3; ++k) {
    n_[k] =
        std::max(2 * reach_ + 1, static_cast<int>(std::floor(box.L[k] / min_cell * (1 + 1e-12))));
    cell_size_[k] = box.L[k] / n_[k];
  }
}

int NeighbourList::cell_of(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(box_.wrap(p[k], k) / cell_size_[k]);
    if (c[k] >= n_[k]) c[k] = n_[k] - 1;  // x just below L rounding to L
  }
  return (c[0] * n_[1] + c[1]) * n_[2] + c[2];
}

std::vector<std::int32_t> NeighbourList::cell_order(const std::vector<double>& x,
                                                    const std::vector<double>& y,
                                                    const std::vector<double>& z) const {
  const std::size_t n = x.size();
  const int ncell = n_[0] * n_[1] * n_[2];
  std::vector<std::int32_t> count(ncell + 1, 0), cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = cell_of(x[i], y[i], z[i]);
    ++count[cell[i] + 1];
  }
  for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
  std::vector<std::int32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[count[cell[i]]++] = static_cast<std::int32_t>(i);
  return order;
}

void NeighbourList::build(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& z) {
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  if (n > kMaxParticles)
    throw std::length_error("neighbour list: " + std::to_string(n) +
                            " particles, more than the list's entries can address (" +
                            std::to_string(kMaxParticles) + ")");
  const int ncell = n_[0] * n_[1] * n_[2];
  // The O(n) loops run on the build's threads, each over its own rows, as the passes do
  // (a serial loop would pull every row into one core's cache).
  const int team = threads_for_pass(threads_);
  std::vector<std::int32_t> cell(n);
#pragma omp parallel for schedule(static) num_threads(team)
  for (std::int64_t i = 0; i < n; ++i) cell[i] = cell_of(x[i], y[i], z[i]);
  // Counting sort of the particles into cells (stable: particle order within a cell).
  cell_start_.assign(ncell + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) ++cell_start_[cell[i] + 1];
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  // Padded by a whole vector (readable past the last cell: CopyShifted).
  cell_particles_.assign(static_cast<std::size_t>(n) + kRowPad, 0);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::int64_t i = 0; i < n; ++i)
      cell_particles_[fill[cell[i]]++] = static_cast<std::int32_t>(i);
  }
  const double L[3] = {box_.L[0], box_.L[1], box_.L[2]};
  // The filter's thresholds on its single-precision squared distances. Its coordinates
  // (within 2 L of 0: the positions are in the box, the images of the stencil within one
  // box length of it) are each rounded by at most u M (u = 2^-24, M = 2 max L + radius), so
  // its r_ij is within E = 2 sqrt(3) u M (times a margin) of the double one's, and the
  // rounding of the difference, the squares and the sums scale r^2 by at most (1 + 6u):
  // a pair at distance r has d2 <= (r + E)^2 (1 + 6u). So with threshold (R + E)^2 (1 + 8u)
  // (rounded up) every pair nearer than R passes; a few more, within E of R, may too, which
  // the passes give exact zeros (beyond the cut-off, as the skin's).
  const double u = std::ldexp(1.0, -24);
  const double E = 2 * std::sqrt(3.0) * u * (2 * std::max({L[0], L[1], L[2]}) + radius_) * 1.01;
  const auto threshold = [&](double R) {
    const double v = (R + E) * (R + E) * (1 + 8 * u);
    float t = static_cast<float>(v);
    if (static_cast<double>(t) < v) t = std::nextafter(t, std::numeric_limits<float>::infinity());
    return t;
  };
  const float r2 = threshold(radius_);
  // The far entries: at least inner + skin away (with a relative margin beyond the
  // roundings of the passes' distance), so beyond inner while every particle moves less
  // than skin/2; none without an inner radius. A pair at or beyond the threshold of that
  // distance is at least as far (the bound above, read the other way); a pair just
  // inside it goes with the near ones, which gives it the same value.
  const bool split = inner_ > 0;
  const float f2 = split ? threshold((inner_ + skin_) * std::sqrt(1 + 1e-9)) : 0.0f;
  // The rows that need no periodic image (interior()): at least radius + skin from every
  // periodic face.
  interior_.resize(static_cast<std::size_t>(n));
  {
    const double m = radius_ + skin_;
    const std::vector<double>* c[3] = {&x, &y, &z};
#pragma omp parallel for schedule(static) num_threads(team)
    for (std::int64_t i = 0; i < n; ++i) {
      bool inside = true;
      for (int k = 0; k < 3; ++k)
        if (L[k] > 0) {
          const double v = (*c[k])[i];
          inside = inside && 2 * m < L[k] && v >= m && v <= L[k] - m;
        }
      interior_[i] = inside;
    }
  }
  // Positions in cell order, so the candidates of a row of cells are contiguous.
  // Kept after the build: build_positions() gives them back for checkpoints.
  sx_.assign(static_cast<std::size_t>(n) + kRowPad, 0.0);
  sy_.assign(static_cast<std::size_t>(n) + kRowPad, 0.0);
  sz_.assign(static_cast<std::size_t>(n) + kRowPad, 0.0);
#pragma omp parallel for schedule(static) num_threads(team)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int32_t j = cell_particles_[k];
    sx_[k] = x[j];
    sy_[k] = y[j];
    sz_[k] = z[j];
  }
  const std::vector<double>&sx = sx_, &sy = sy_, &sz = sz_;
  // Periodic shift of the image of cell index c + o (o within the stencil): the cells
  // past an edge are the ones of the other side, moved by one box length.
  auto shift = [&](int c, int o, int k) {
    const int m = c + o;
    return m < 0 ? -L[k] : (m >= n_[k] ? L[k] : 0.0);
  };
  // One pass into rows of a fixed stride (a multiple of kRowPad); if a row overflows,
  // grow the stride and redo.
  count_.assign(n, 0);
  far_.assign(n, 0);
  if (stride_ == 0) stride_ = 64;
  static const SimdEntry<decltype(HWY_STATIC_DISPATCH(CompactWithin))> table[] =
      MAGCHAIN_SIMD_TABLE(CompactWithin);
  const auto compact_within = pick_simd(simd_, table);
  static const SimdEntry<decltype(HWY_STATIC_DISPATCH(CopyShifted))> copy_table[] =
      MAGCHAIN_SIMD_TABLE(CopyShifted);
  const auto copy_shifted = pick_simd(simd_, copy_table);
  const int nx = n_[0], ny = n_[1], nz = n_[2], slabs = nz + 2 * reach_, width = 2 * reach_ + 1;
  // The work of a build: the rows of columns (the columns ix, iy along y), each split in
  // y_parts pieces when there are few rows, so that the threads' shares stay even.
  const int y_parts = std::min(ny, std::max(1, (16 * team + nx - 1) / nx));
  const int items = nx * y_parts;
  // The candidates of one z index around a piece of a row of columns: a block for each
  // y index, appended in order, holding the cells (ix + ox, y) for ox = -reach .. reach,
  // each as the image nearest to the row (the cells past an end are those of the other
  // side, moved by one box length). block[b] .. block[b + 1] is block b; the arrays are
  // readable kFilterLanes past the last block.
  struct Slab {
    std::vector<float> x, y, z;
    std::vector<std::int32_t> j;
    std::vector<int> block;
    int used = 0;
  };
  for (;;) {
    const std::size_t entries = static_cast<std::size_t>(n) * stride_;
    if (neighbours_.size() != entries) {
      // Every row is written again, so the old entries are not kept: a resize would copy
      // them into the new array and hold both at once (at the first build, when the rows
      // outgrow the first guess of the stride).
      std::vector<std::int32_t>().swap(neighbours_);
      neighbours_.resize(entries);
    }
    int longest = 0;
#pragma omp parallel num_threads(team) reduction(max : longest)
    {
      // The candidates of column iy in slab s (z index s - reach) are its blocks
      // iy - reach .. iy + reach, contiguous; those of a cell iz are the runs of slabs
      // iz .. iz + 2 reach. Moving to the next column appends one block to each slab, so
      // each particle is copied once a row of columns instead of once a column.
      std::vector<Slab> slab(static_cast<std::size_t>(slabs));
      std::vector<std::int32_t> found;
      std::vector<CandidateRun> runs(static_cast<std::size_t>(width));
      // Guided: each thread takes a run of items while the rest are shared out in smaller
      // runs, so a thread on a slower core (a shared machine) takes fewer instead of holding
      // the other at the end of the build (on two cores, the second one busy with another
      // program: 19-24 against 30-31 ms a build; the same with both free). A row's entries do
      // not depend on which thread builds it.
#pragma omp for schedule(guided)
      for (int item = 0; item < items; ++item) {
        const int ix = item / y_parts, part = item % y_parts;
        const int y0 = part * ny / y_parts, y1 = (part + 1) * ny / y_parts;
        for (Slab& S : slab) {
          S.used = 0;
          S.block.assign(1, 0);
        }
        const auto append = [&](int yy) {  // the blocks of y index yy
          const int wy = (yy + ny) % ny;
          const double shy = shift(0, yy, 1);
          for (int sl = 0; sl < slabs; ++sl) {
            Slab& S = slab[static_cast<std::size_t>(sl)];
            const int oz = sl - reach_, wz = (oz + nz) % nz;
            const double shz = shift(0, oz, 2);
            for (int ox = -reach_; ox <= reach_; ++ox) {
              const int nc = (((ix + ox + nx) % nx) * ny + wy) * nz + wz;
              const int from = cell_start_[nc], len = cell_start_[nc + 1] - from;
              if (static_cast<int>(S.x.size()) < S.used + len + kFilterLanes) {
                const std::size_t grown = 2 * static_cast<std::size_t>(S.used + len + kFilterLanes);
                S.x.resize(grown);
                S.y.resize(grown);
                S.z.resize(grown);
                S.j.resize(grown);
              }
              const int at = S.used;
              copy_shifted(sx.data() + from, sy.data() + from, sz.data() + from,
                           cell_particles_.data() + from, len, shift(ix, ox, 0), shy, shz,
                           S.x.data() + at, S.y.data() + at, S.z.data() + at, S.j.data() + at);
              S.used += len;
            }
            S.block.push_back(S.used);
          }
        };
        for (int yy = y0 - reach_; yy < y0 + reach_; ++yy) append(yy);
        for (int iy = y0; iy < y1; ++iy) {
          append(iy + reach_);
          const int row0 = (ix * ny + iy) * nz, b0 = iy - y0;
          for (int iz = 0; iz < nz; ++iz) {
            const int first = cell_start_[row0 + iz], last = cell_start_[row0 + iz + 1];
            if (first == last) continue;
            int wm = 0;
            for (int oz = 0; oz < width; ++oz) {
              const Slab& S = slab[static_cast<std::size_t>(iz + oz)];
              const int at = S.block[b0];
              runs[oz] = {S.x.data() + at, S.y.data() + at, S.z.data() + at, S.j.data() + at,
                          S.block[b0 + width] - at};
              wm += runs[oz].m;
            }
            // The cell's particles in groups of up to kGroup. A row: its far entries in
            // whole vectors, then the rest of them and the near ones, then i up to a whole
            // vector.
            const std::int64_t room = wm + kFilterLanes;
            if (found.size() < static_cast<std::size_t>(2 * kGroup * room))
              found.resize(static_cast<std::size_t>(2 * kGroup * room));
            std::int32_t* far = found.data();
            std::int32_t* near = far + kGroup * room;
            for (int s0 = first; s0 < last; s0 += kGroup) {
              const int group = std::min(kGroup, last - s0);
              int n_far[kGroup], n_near[kGroup];
              compact_within(group, sx.data() + s0, sy.data() + s0, sz.data() + s0, runs.data(),
                             width, r2, f2, split, far, near, room, n_far, n_near);
              for (int p = 0; p < group; ++p) {
                const std::int32_t i = cell_particles_[s0 + p], self = entry_of(i);
                // i itself, among its near candidates (once: the stencil holds each cell
                // once), taken out.
                std::int32_t* const own = near + p * room;
                std::int32_t* const at = std::find(own, own + n_near[p], self);
                if (at != own + n_near[p]) {
                  std::copy(at + 1, own + n_near[p], at);
                  --n_near[p];
                }
                const int cnt = n_far[p] + n_near[p];
                std::int32_t* row = neighbours_.data() + i * stride_;
                const int kept_far = std::min(n_far[p], stride_);
                const int kept_near = std::min(n_near[p], stride_ - kept_far);
                std::copy_n(far + p * room, kept_far, row);
                std::copy_n(near + p * room, kept_near, row + kept_far);
                const int padded = std::min((cnt + kRowPad - 1) / kRowPad * kRowPad, stride_);
                std::fill(row + kept_far + kept_near, row + padded, self);
                count_[i] = cnt;
                far_[i] = n_far[p] / kRowPad * kRowPad;
                longest = std::max(longest, cnt);
              }
            }
          }
        }
      }
    }
    if (longest + kRowPad - 1 <= stride_) break;
    stride_ = (longest + longest / 8 + 2 * kRowPad) / kRowPad * kRowPad;
  }
}

void NeighbourList::build_positions(std::vector<double>& x, std::vector<double>& y,
                                    std::vector<double>& z) const {
  const std::size_t n = count_.size();
  x.resize(n);
  y.resize(n);
  z.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(cell_particles_[k]);
    x[j] = sx_[k];
    y[j] = sy_[k];
    z[j] = sz_[k];
  }
}

std::int64_t NeighbourList::pairs() const {
  return std::accumulate(count_.begin(), count_.end(), std::int64_t{0});
}

std::int64_t NeighbourList::far_pairs() const {
  return std::accumulate(far_.begin(), far_.end(), std::int64_t{0});
}

}  // namespace magchain::sph
#endif  // HWY_ONCE
