// Neighbour search for SPH in a periodic box: a cell grid and a Verlet list, each
// particle's neighbours within rcut + skin (the distance filter is in single precision,
// twice the lanes of double: it keeps every pair within that radius and may keep a few
// more within its rounding bound beyond it, about 4e-7 of the box length; the passes give
// those, as the skin's, exact zeros) in a fixed order (the stencil's cells by z
// offset, then y and x offset; in particle order within a cell; with an inner radius,
// the far entries first: far_end()), so the sums over them are the same for any thread
// count. Cells are half the list radius wide (a 5 x 5 x 5 stencil) when at least 5 fit
// across the box, else the full radius (3 x 3 x 3, at least 3 cells). The build walks
// the columns of cells (the cells of one x, y along z) along y, a row of columns at a
// time: for each z index it keeps the particles of the cells around the row as the
// images nearest to it, in blocks of one y index each, and appends one block a column;
// the stencil of a cell is then one contiguous run of blocks for each z offset, which
// every particle of the cell scans. The list is stored in rows of a fixed stride (row i
// at i * stride, count[i] entries), filled in one pass; after its entries, each row is
// padded up to a multiple of kRowPad with the row's own entry, so vectorised passes run
// whole vectors: a particle paired with itself is at r = 0, where W'(0) = 0 gives the
// force passes an exact zero (the density pass leaves those lanes out). The list is
// rebuilt when a particle has moved more than skin/2 since the last build. Particles can
// be reordered along the cells for memory locality.
#pragma once
#include <cstdint>
#include <numeric>
#include <vector>

#include "engine/sph/periodic_box.hpp"
#include "engine/sph/simd_target.hpp"

namespace magchain::sph {

class NeighbourList {
 public:
  // Throws std::invalid_argument when the box has fewer than 3 cells of size rcut.
  // threads: OpenMP threads of the build (0 = the OpenMP default); simd: the instruction
  // set of the distance filter (engine/sph/simd_target.hpp; the list is the same for all).
  // inner (0: none): each row starts with whole vectors of kRowPad entries that were at
  // least inner + skin away at the build (far_end()), so that they stay beyond inner for as
  // long as the list is used; the pair passes give them the kernel's outer term alone.
  NeighbourList(const PeriodicBox& box, double rcut, double skin, int threads = 0,
                SimdTarget simd = kSimdAuto, double inner = 0);

  // A list entry is the neighbour's index times kEntryScale: times 8 it is the byte offset
  // of the neighbour's record of 8 doubles, times 4 that of a record of 4, so the passes'
  // loads take it as the scaled index of their addresses, without a shift a lane. It caps
  // the particles at kMaxParticles (build throws std::length_error beyond).
  static constexpr std::int32_t kEntryScale = 8;
  static constexpr std::int64_t kMaxParticles = INT32_MAX / kEntryScale;
  static constexpr std::int32_t entry_of(std::int32_t j) { return j * kEntryScale; }
  // (Entries are not negative: as unsigned, the division is one shift, not a signed one's
  // rounding fix-up, in the scans over every entry.)
  static constexpr std::int32_t index_of(std::int32_t entry) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(entry) / kEntryScale);
  }

  // Builds the list for positions (x, y, z) (wrapped into the box).
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>& z);

  // A permutation that sorts particles by cell (order[k] = old index of new particle k).
  std::vector<std::int32_t> cell_order(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<double>& z) const;

  static constexpr int kRowPad = 8;
  // The entries of i's neighbours: neighbours()[begin(i) .. end(i)); up to padded_end(i)
  // the row holds i's own entry. padded_end(i, lanes): end(i) rounded up to whole vectors of
  // `lanes` (a divisor of kRowPad), the entries a vectorised pass runs over.
  std::int64_t begin(std::int64_t i) const { return i * stride_; }
  std::int64_t end(std::int64_t i) const { return i * stride_ + count_[i]; }
  std::int64_t padded_end(std::int64_t i, std::int64_t lanes = kRowPad) const {
    return i * stride_ + (count_[i] + lanes - 1) / lanes * lanes;
  }
  int count(std::int64_t i) const { return count_[i]; }
  // Row i's entries from begin(i) to far_end(i) (a whole number of kRowPad) were at least
  // inner() + skin() from i at the build; the rest of the row (the nearer entries and the
  // far ones that did not fill a vector) follows.
  std::int64_t far_end(std::int64_t i) const { return i * stride_ + far_[i]; }
  double inner() const { return inner_; }
  const std::vector<std::int32_t>& neighbours() const { return neighbours_; }
  // interior()[i] is 1 when row i needs no periodic image for as long as the list is used:
  // at the build, its particle was at least radius() + skin() from every periodic face
  // (and the box longer than twice that), so its neighbours' coordinates are their nearest
  // images, and neither it nor they cross a face while every particle moves less than
  // skin/2. The plain difference x_i - x_j is then the minimum image, bit for bit.
  const std::uint8_t* interior() const { return interior_.data(); }
  double radius() const { return radius_; }
  double skin() const { return skin_; }
  std::int64_t pairs() const;      // entries of the list (each pair counted from both sides)
  std::int64_t far_pairs() const;  // the entries before far_end() of their rows
  int cells(int k) const { return n_[k]; }
  // The positions of the last build, in particle order (exact checkpoints: building
  // again from them gives the same list, entry for entry).
  void build_positions(std::vector<double>& x, std::vector<double>& y,
                       std::vector<double>& z) const;
  int reach() const { return reach_; }
  SimdTarget simd() const { return simd_; }

 private:
  int cell_of(double x, double y, double z) const;

  PeriodicBox box_;
  double rcut_, skin_, radius_, inner_ = 0;
  int n_[3];
  int reach_ = 1;  // stencil half-width in cells
  int threads_ = 0;
  SimdTarget simd_ = kSimdAuto;
  double cell_size_[3];
  int stride_ = 0;
  std::vector<std::int32_t> count_, far_;
  std::vector<std::int32_t> neighbours_;
  std::vector<std::uint8_t> interior_;
  std::vector<std::int32_t> cell_start_, cell_particles_;
  std::vector<double> sx_, sy_, sz_;  // positions of the last build, in cell order
};

}  // namespace magchain::sph
