#include "engine/sph/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace magchain::sph {

NeighbourList::NeighbourList(const PeriodicBox& box, double rcut, double skin, int threads)
    : box_(box), rcut_(rcut), skin_(skin), threads_(threads > 0 ? threads : omp_get_max_threads()) {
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
    n_[k] = std::max(2 * reach_ + 1,
                     static_cast<int>(std::floor(box.L[k] / min_cell * (1 + 1e-12))));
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
  const int ncell = n_[0] * n_[1] * n_[2];
  // Counting sort of the particles into cells (stable: particle order within a cell).
  std::vector<std::int32_t> cell(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) {
    cell[i] = cell_of(x[i], y[i], z[i]);
    ++cell_start_[cell[i] + 1];
  }
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particles_.resize(n);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::int64_t i = 0; i < n; ++i) cell_particles_[fill[cell[i]]++] = static_cast<std::int32_t>(i);
  }
  const double r2 = radius_ * radius_;
  const double Lx = box_.L[0], Ly = box_.L[1], Lz = box_.L[2];
  const double ix = box_.inv[0], iy = box_.inv[1], iz = box_.inv[2];
  // Positions in cell order, so the candidates of a row of cells are contiguous.
  // Kept after the build: build_positions() gives them back for checkpoints.
  sx_.resize(static_cast<std::size_t>(n));
  sy_.resize(static_cast<std::size_t>(n));
  sz_.resize(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int32_t j = cell_particles_[k];
    sx_[k] = x[j];
    sy_[k] = y[j];
    sz_[k] = z[j];
  }
  const double* SX = sx_.data();
  const double* SY = sy_.data();
  const double* SZ = sz_.data();
  // Visits the candidates of i in a fixed order (cell by cell, in cell order). Adjacent
  // cells along z are scanned as one contiguous run; the squared distances of a run are
  // computed in a vectorised loop into buf and handed to f(buf, first, count).
  auto visit = [&](std::int64_t i, std::vector<double>& buf, auto&& f) {
    const int c = cell[i];
    const int cx = c / (n_[1] * n_[2]), cy = (c / n_[2]) % n_[1], cz = c % n_[2];
    const double xi = x[i], yi = y[i], zi = z[i];
    auto scan = [&](int first, int last) {  // candidates [first, last) of the sorted arrays
      const int m = last - first;
      if (m <= 0) return;
      if (static_cast<int>(buf.size()) < m) buf.resize(static_cast<std::size_t>(2 * m));
      double* b = buf.data();
#pragma omp simd
      for (int k = 0; k < m; ++k) {
        const double dx = PeriodicBox::image(xi - SX[first + k], Lx, ix);
        const double dy = PeriodicBox::image(yi - SY[first + k], Ly, iy);
        const double dz = PeriodicBox::image(zi - SZ[first + k], Lz, iz);
        b[k] = dx * dx + dy * dy + dz * dz;
      }
      f(b, first, m);
    };
    for (int ox = -reach_; ox <= reach_; ++ox)
      for (int oy = -reach_; oy <= reach_; ++oy) {
        const int nx = (cx + ox + n_[0]) % n_[0], ny = (cy + oy + n_[1]) % n_[1];
        const int row = (nx * n_[1] + ny) * n_[2];
        int run_first = -1, run_last = -1, prev = -2;
        for (int oz = -reach_; oz <= reach_; ++oz) {
          const int nz = (cz + oz + n_[2]) % n_[2];
          if (nz == prev + 1) {
            run_last = cell_start_[row + nz + 1];
          } else {
            scan(run_first, run_last);
            run_first = cell_start_[row + nz];
            run_last = cell_start_[row + nz + 1];
          }
          prev = nz;
        }
        scan(run_first, run_last);
      }
  };
  // One pass into rows of a fixed stride; if a row overflows, grow the stride and redo.
  count_.assign(n, 0);
  if (stride_ == 0) stride_ = 64;
  for (;;) {
    neighbours_.resize(static_cast<std::size_t>(n) * stride_);
    int longest = 0;
#pragma omp parallel num_threads(threads_) reduction(max : longest)
    {
      std::vector<double> buf(256);
      std::vector<std::int32_t> found(1024);
#pragma omp for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) {
        int c = 0;
        // Branch-free compaction of the candidates of a run: every candidate is written,
        // the count advances only for the ones within the radius (no mispredictions).
        visit(i, buf, [&](const double* b, int first, int m) {
          if (static_cast<int>(found.size()) < c + m) found.resize(static_cast<std::size_t>(2 * (c + m)));
          std::int32_t* out = found.data();
          for (int k = 0; k < m; ++k) {
            const std::int32_t j = cell_particles_[first + k];
            out[c] = j;
            c += (b[k] < r2) & (j != i);
          }
        });
        std::copy(found.begin(), found.begin() + std::min(c, stride_),
                  neighbours_.begin() + i * stride_);
        count_[i] = c;
        longest = std::max(longest, c);
      }
    }
    if (longest <= stride_) break;
    stride_ = longest + longest / 8 + 8;
  }
}

void NeighbourList::build_positions(std::vector<double>& x, std::vector<double>& y,
                                    std::vector<double>& z) const {
  const std::size_t n = cell_particles_.size();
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

}  // namespace magchain::sph
