#include "render/sph_slice_field.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sph/kernel_quintic.hpp"
#include "render/sph_slice_rows.hpp"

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

// The samples of grid row k whose centres lie within `reach` of x = px: [i0, i1] (empty
// when i0 > i1).
void row_span(const SliceGrid& g, double px, double reach, int& i0, int& i1) {
  i0 = std::max(0, static_cast<int>(std::ceil((px - reach - g.x0) / g.spacing - 0.5)));
  i1 = std::min(g.nx - 1, static_cast<int>(std::floor((px + reach - g.x0) / g.spacing - 0.5)));
}

// Flags the samples inside a bead of radius a at b (and its periodic images).
void flag_bead_interior(const Vec3& b, double a, const Vec3& box, const SliceGrid& g,
                        SliceField& f) {
  double dy = g.y0 - b.y();
  if (box.y() > 0) dy -= box.y() * std::nearbyint(dy / box.y());
  const double r2_plane = a * a - dy * dy;
  if (r2_plane <= 0) return;
  const double reach = std::sqrt(r2_plane), s = g.spacing;
  const double xlo = g.x0, xhi = g.x0 + g.nx * s, zlo = g.z0, zhi = g.z0 + g.nz * s;
  double ox[kMaxImages], oz[kMaxImages];
  const int nox = image_offsets(b.x(), reach, box.x(), xlo, xhi, ox);
  const int noz = image_offsets(b.z(), reach, box.z(), zlo, zhi, oz);
  for (int m = 0; m < noz; ++m) {
    const double pz = b.z() + oz[m];
    const int k0 = std::max(0, static_cast<int>(std::ceil((pz - reach - g.z0) / s - 0.5)));
    const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor((pz + reach - g.z0) / s - 0.5)));
    for (int l = 0; l < nox; ++l) {
      const double px = b.x() + ox[l];
      for (int k = k0; k <= k1; ++k) {
        const double ez = g.z0 + (k + 0.5) * s - pz;
        const double rem = r2_plane - ez * ez;
        if (rem <= 0) continue;
        int i0 = 0, i1 = -1;
        row_span(g, px, std::sqrt(rem), i0, i1);
        for (int i = i0; i <= i1; ++i) {
          const double ex = g.x0 + (i + 0.5) * s - px;
          if (ex * ex + ez * ez + dy * dy >= a * a) continue;
          const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.nx) +
                                static_cast<std::size_t>(i);
          f.no_fluid[c] = 1;
          f.u[c] = Vec3::Zero();
        }
      }
    }
  }
}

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

namespace {

// The four kernel sums at the samples of a grid: row k of each at k * stride.
struct SliceSumGrid {
  std::size_t stride = 0;
  std::vector<float> w, ux, uy, uz;
};

SliceSumGrid slice_sums(const FluidState& fluid, const Vec3& box, double h, double dx,
                        const SliceGrid& g) {
  // Each row padded by kSliceLanes samples (the scatter's blocks run past a span's end).
  SliceSumGrid out;
  out.stride = static_cast<std::size_t>(g.nx) + kSliceLanes;
  const std::size_t padded = out.stride * static_cast<std::size_t>(g.nz);
  out.w.assign(padded, 0.0f);
  out.ux.assign(padded, 0.0f);
  out.uy.assign(padded, 0.0f);
  out.uz.assign(padded, 0.0f);
  const sph::QuinticKernel w(h);
  const double rc = w.rcut, rc2 = rc * rc, s = g.spacing;
  const double xlo = g.x0, xhi = g.x0 + g.nx * s, zlo = g.z0, zhi = g.z0 + g.nz * s;
  // Every particle image in reach of the plane (sph_slice_rows.hpp adds them up).
  std::vector<SliceStamp> stamps;
  const double Ly = box.y();
  for (std::size_t j = 0; j < fluid.x.size(); ++j) {
    const Vec3 xj = fluid.x[j].cast<double>();
    double dy = xj.y() - g.y0;
    // The nearest image (nearbyint(dy / Ly) is 0 whenever |dy| <= Ly / 2: not called then).
    if (Ly > 0 && std::abs(dy) > 0.5 * Ly) dy -= Ly * std::nearbyint(dy / Ly);
    const double r2_plane = rc2 - dy * dy;
    if (r2_plane <= 0) continue;
    const double reach = std::sqrt(r2_plane);
    const Vec3 vj = j < fluid.v.size() ? Vec3(fluid.v[j].cast<double>()) : Vec3::Zero();
    double ox[kMaxImages], oz[kMaxImages];
    const int nox = image_offsets(xj.x(), reach, box.x(), xlo, xhi, ox);
    const int noz = image_offsets(xj.z(), reach, box.z(), zlo, zhi, oz);
    for (int b = 0; b < noz; ++b)
      for (int a = 0; a < nox; ++a)
        stamps.push_back({xj.x() + ox[a], xj.z() + oz[b], dy * dy, vj.x(), vj.y(), vj.z()});
  }
  scatter_slice_stamps(
      stamps, SliceRowGrid{g.x0, g.z0, s, g.nx, g.nz}, h, dx * dx * dx,
      SliceSums{out.w.data(), out.ux.data(), out.uy.data(), out.uz.data(), out.stride});
  return out;
}

// The value midway between the middle two of six equally spaced samples f[0..5]: the
// quintic through the six (error 5/1024 S^6 f^(6) at spacing S).
inline float midpoint(const float* f, std::size_t step) {
  return (150.0f * (f[2 * step] + f[3 * step]) - 25.0f * (f[step] + f[4 * step]) +
          3.0f * (f[0] + f[5 * step])) *
         (1.0f / 256.0f);
}

// The grid of twice g's spacing that refine_sums reads: its sample I + 2 is sample 2 I of
// g along both axes, with two samples more before and enough after for the stencils.
SliceGrid coarse_grid(const SliceGrid& g) {
  SliceGrid c = g;
  c.spacing = 2 * g.spacing;
  c.x0 = g.x0 - 4.5 * g.spacing;
  c.z0 = g.z0 - 4.5 * g.spacing;
  c.nx = g.nx / 2 + 5;
  c.nz = g.nz / 2 + 5;
  return c;
}

// One sum on g from the same sum on coarse_grid(g): g's even samples taken, its odd ones
// the midpoint of the six around them, along x and then along z.
std::vector<float> refine_sums(const std::vector<float>& coarse, std::size_t cstride, int ncz,
                               const SliceGrid& g) {
  const std::size_t nx = static_cast<std::size_t>(g.nx);
  std::vector<float> rows(nx * static_cast<std::size_t>(ncz));
  for (int K = 0; K < ncz; ++K) {
    const float* c = coarse.data() + static_cast<std::size_t>(K) * cstride;
    float* r = rows.data() + static_cast<std::size_t>(K) * nx;
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t m = i / 2;
      r[i] = i % 2 == 0 ? c[m + 2] : midpoint(c + m, 1);
    }
  }
  std::vector<float> fine(nx * static_cast<std::size_t>(g.nz));
  for (int k = 0; k < g.nz; ++k) {
    const float* r0 = rows.data() + static_cast<std::size_t>(k / 2) * nx;
    float* out = fine.data() + static_cast<std::size_t>(k) * nx;
    if (k % 2 == 0)
      std::copy_n(r0 + 2 * nx, nx, out);
    else
      for (std::size_t i = 0; i < nx; ++i) out[i] = midpoint(r0 + i, nx);
  }
  return fine;
}

// Every sample zero and not flagged (also what a grid with no samples or h = 0 gives).
SliceField empty_field(const SliceGrid& g) {
  const std::size_t cells = static_cast<std::size_t>(std::max(g.nx, 0)) *
                            static_cast<std::size_t>(std::max(g.nz, 0));
  SliceField f;
  f.u.assign(cells, Vec3::Zero());
  f.shepard.assign(cells, 0.0);
  f.no_fluid.assign(cells, 0);
  return f;
}

// The field from the sums, the samples without fluid and inside beads flagged.
SliceField field_from_sums(const SliceSumGrid& sums, const BeadState& beads, const Vec3& box,
                           const SliceGrid& g) {
  SliceField f = empty_field(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.nx) +
                            static_cast<std::size_t>(i);
      const std::size_t p =
          static_cast<std::size_t>(k) * sums.stride + static_cast<std::size_t>(i);
      const float sw = sums.w[p];
      f.shepard[c] = sw;
      if (sw < kMinShepard)
        f.no_fluid[c] = 1;
      else
        f.u[c] = Vec3(sums.ux[p], sums.uy[p], sums.uz[p]) / static_cast<double>(sw);
    }
  // Bead interiors: the liquid is not there (the beads are drawn over them).
  for (const Vec3& b : beads.x) flag_bead_interior(b, beads.radius, box, g, f);
  return f;
}

bool usable(const SliceGrid& g, double h) {
  return g.nx > 0 && g.nz > 0 && h > 0 && g.spacing > 0;
}

}  // namespace

SliceField sph_slice_field(const FluidState& fluid, const BeadState& beads, const Vec3& box,
                           double h, double dx, const SliceGrid& g) {
  if (!usable(g, h)) return empty_field(g);
  return field_from_sums(slice_sums(fluid, box, h, dx, g), beads, box, g);
}

SliceField sph_slice_field_refined(const FluidState& fluid, const BeadState& beads,
                                   const Vec3& box, double h, double dx, const SliceGrid& g) {
  if (!usable(g, h)) return empty_field(g);
  if (2 * g.spacing > kMaxRefinedSpacing * h * (1 + 1e-9))
    return sph_slice_field(fluid, beads, box, h, dx, g);
  const SliceGrid c = coarse_grid(g);
  const SliceSumGrid coarse = slice_sums(fluid, box, h, dx, c);
  SliceSumGrid fine;
  fine.stride = static_cast<std::size_t>(g.nx);
  fine.w = refine_sums(coarse.w, coarse.stride, c.nz, g);
  fine.ux = refine_sums(coarse.ux, coarse.stride, c.nz, g);
  fine.uy = refine_sums(coarse.uy, coarse.stride, c.nz, g);
  fine.uz = refine_sums(coarse.uz, coarse.stride, c.nz, g);
  return field_from_sums(fine, beads, box, g);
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
