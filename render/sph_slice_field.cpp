#include "render/sph_slice_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "engine/sph/kernel_quintic.hpp"

namespace magchain {

namespace {

// The offsets k L that bring [p - r, p + r] into [lo, hi] at least in part (only 0, or
// none, when L = 0): the periodic images of a particle the grid can see. At most
// kMaxImages (a view may span several boxes; more are not drawn).
constexpr int kMaxImages = 8;
int image_offsets(double p, double r, double L, double lo, double hi, double (&out)[kMaxImages]) {
  int n = 0;
  if (!(L > 0)) {
    if (p + r >= lo && p - r <= hi) out[n++] = 0;
    return n;
  }
  // The image nearest the grid's lower edge, then every image up to its upper edge.
  for (double k = std::floor((lo - r - p) / L); p + k * L - r <= hi && n < kMaxImages; k += 1)
    if (p + k * L + r >= lo) out[n++] = k * L;
  return n;
}

// W(r) as a function of r^2 / rc^2, tabulated and interpolated linearly: the field is a
// ratio of kernel sums, so the table's relative error (below 1e-6 with these entries)
// stays far below what a pixel's colour can show, and no square root is taken.
class KernelTable {
 public:
  KernelTable(const sph::QuinticKernel& w, double volume) : scale_(kEntries / (w.rcut * w.rcut)) {
    for (int e = 0; e <= kEntries; ++e)
      table_[static_cast<std::size_t>(e)] =
          volume * w.w(w.rcut * std::sqrt(static_cast<double>(e) / kEntries));
  }
  double operator()(double r2) const {  // r2 < rc^2
    const double u = r2 * scale_;
    const auto e = static_cast<std::size_t>(u);
    const double f = u - static_cast<double>(e);
    return table_[e] + f * (table_[e + 1] - table_[e]);
  }

 private:
  static constexpr int kEntries = 4096;
  double scale_;
  std::array<double, kEntries + 2> table_{};
};

}  // namespace

SliceGrid view_slice_grid(double cx, double cz, double y0, double ppu, int w, int h,
                          int px_per_sample, double smoothing_length) {
  SliceGrid g;
  g.spacing = std::max(px_per_sample / ppu, 0.25 * smoothing_length);
  g.nx = static_cast<int>(std::ceil(w / (g.spacing * ppu)));
  g.nz = static_cast<int>(std::ceil(h / (g.spacing * ppu)));
  g.x0 = cx - 0.5 * w / ppu;
  g.z0 = cz - 0.5 * h / ppu;
  g.y0 = y0;
  return g;
}

SliceField sph_slice_field(const FluidState& fluid, const BeadState& beads, const Vec3& box,
                           double h, double dx, const SliceGrid& g) {
  const std::size_t cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.nz);
  SliceField f;
  f.u.assign(cells, Vec3::Zero());
  f.shepard.assign(cells, 0.0);
  f.no_fluid.assign(cells, 0);
  if (cells == 0 || !(h > 0) || !(g.spacing > 0)) return f;
  const sph::QuinticKernel w(h);
  const KernelTable weight(w, dx * dx * dx);
  const double rc = w.rcut, rc2 = rc * rc, s = g.spacing;
  const double xlo = g.x0, xhi = g.x0 + g.nx * s, zlo = g.z0, zhi = g.z0 + g.nz * s;
  // Scatter: each particle within 3h of the plane adds to the samples within its reach.
  for (std::size_t j = 0; j < fluid.x.size(); ++j) {
    const Vec3 xj = fluid.x[j].cast<double>();
    double dy = xj.y() - g.y0;
    if (box.y() > 0) dy -= box.y() * std::nearbyint(dy / box.y());
    const double r2_plane = rc2 - dy * dy;
    if (r2_plane <= 0) continue;
    const double reach = std::sqrt(r2_plane);
    const Vec3 vj = j < fluid.v.size() ? Vec3(fluid.v[j].cast<double>()) : Vec3::Zero();
    double ox[kMaxImages], oz[kMaxImages];
    const int nox = image_offsets(xj.x(), reach, box.x(), xlo, xhi, ox);
    const int noz = image_offsets(xj.z(), reach, box.z(), zlo, zhi, oz);
    for (int a = 0; a < nox; ++a)
      for (int b = 0; b < noz; ++b) {
        const double px = xj.x() + ox[a], pz = xj.z() + oz[b];
        const int i0 = std::max(0, static_cast<int>(std::ceil((px - reach - g.x0) / s - 0.5)));
        const int i1 =
            std::min(g.nx - 1, static_cast<int>(std::floor((px + reach - g.x0) / s - 0.5)));
        const int k0 = std::max(0, static_cast<int>(std::ceil((pz - reach - g.z0) / s - 0.5)));
        const int k1 =
            std::min(g.nz - 1, static_cast<int>(std::floor((pz + reach - g.z0) / s - 0.5)));
        for (int k = k0; k <= k1; ++k) {
          const double ez = g.z0 + (k + 0.5) * s - pz;
          const double rz2 = ez * ez + dy * dy;
          const std::size_t row = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.nx);
          for (int i = i0; i <= i1; ++i) {
            const double ex = g.x0 + (i + 0.5) * s - px;
            const double r2 = ex * ex + rz2;
            if (r2 >= rc2) continue;
            const double wv = weight(r2);
            const std::size_t c = row + static_cast<std::size_t>(i);
            f.shepard[c] += wv;
            f.u[c] += wv * vj;
          }
        }
      }
  }
  for (std::size_t c = 0; c < cells; ++c) {
    if (f.shepard[c] < kMinShepard) {
      f.no_fluid[c] = 1;
      f.u[c] = Vec3::Zero();
    } else {
      f.u[c] /= f.shepard[c];
    }
  }
  // Bead interiors: the liquid is not there (the beads are drawn over them).
  const double a2 = beads.radius * beads.radius;
  for (const Vec3& b : beads.x)
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        Vec3 d(g.x0 + (i + 0.5) * s - b.x(), g.y0 - b.y(), g.z0 + (k + 0.5) * s - b.z());
        for (int a = 0; a < 3; ++a)
          if (box[a] > 0) d[a] -= box[a] * std::nearbyint(d[a] / box[a]);
        if (d.squaredNorm() < a2) {
          const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.nx) +
                                static_cast<std::size_t>(i);
          f.no_fluid[c] = 1;
          f.u[c] = Vec3::Zero();
        }
      }
  return f;
}

bool sample_slice_field(const SliceField& f, const SliceGrid& g, double x, double z, Vec3& u) {
  const double fx = (x - g.x0) / g.spacing - 0.5, fz = (z - g.z0) / g.spacing - 0.5;
  if (!(fx >= 0 && fz >= 0 && fx <= g.nx - 1 && fz <= g.nz - 1)) return false;
  const int i = std::min(static_cast<int>(fx), std::max(0, g.nx - 2));
  const int k = std::min(static_cast<int>(fz), std::max(0, g.nz - 2));
  const int i1 = std::min(i + 1, g.nx - 1), k1 = std::min(k + 1, g.nz - 1);
  const double tx = fx - i, tz = fz - k;
  auto at = [&](int a, int b) {
    return static_cast<std::size_t>(b) * static_cast<std::size_t>(g.nx) +
           static_cast<std::size_t>(a);
  };
  for (const std::size_t c : {at(i, k), at(i1, k), at(i, k1), at(i1, k1)})
    if (f.no_fluid[c]) return false;
  u = (1 - tz) * ((1 - tx) * f.u[at(i, k)] + tx * f.u[at(i1, k)]) +
      tz * ((1 - tx) * f.u[at(i, k1)] + tx * f.u[at(i1, k1)]);
  return true;
}

}  // namespace magchain
