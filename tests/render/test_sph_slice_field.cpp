// The Fig. 2 view's smooth field (render.fluid = "field", render/sph_slice_field.hpp): the
// SPH interpolant on the slice plane against velocity fields given to the particles (a
// uniform flow, a linear shear, a rotlet outside a bead), and a fluid at rest rendered as
// the colour of zero speed everywhere; and every sample against the brute-force sum over
// all particles and their periodic images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/sph/kernel_quintic.hpp"
#include "render/colormap.hpp"
#include "render/renderer.hpp"
#include "render/sph_slice_field.hpp"

using namespace magchain;

namespace {

// A simple cubic lattice of spacing dx filling [0, L) (cell-centred), velocity v(x).
template <class F>
FluidState lattice(const Vec3& L, double dx, F v) {
  FluidState f;
  const int n[3] = {static_cast<int>(std::lround(L.x() / dx)),
                    static_cast<int>(std::lround(L.y() / dx)),
                    static_cast<int>(std::lround(L.z() / dx))};
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const Vec3 x = dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
        f.x.push_back(x.cast<float>());
        const Vec3 vx = v(x);
        f.v.push_back(vx.cast<float>());
      }
  return f;
}

// A grid of spacing s over [x0, x1] x [z0, z1] on the plane y0 (off the lattice's planes).
SliceGrid grid_over(double x0, double x1, double z0, double z1, double y0, double s) {
  SliceGrid g;
  g.x0 = x0;
  g.z0 = z0;
  g.y0 = y0;
  g.spacing = s;
  g.nx = static_cast<int>(std::lround((x1 - x0) / s));
  g.nz = static_cast<int>(std::lround((z1 - z0) / s));
  return g;
}

Vec3 sample_point(const SliceGrid& g, int i, int k) {
  return Vec3(g.x0 + (i + 0.5) * g.spacing, g.y0, g.z0 + (k + 0.5) * g.spacing);
}

constexpr double kDx = 0.5, kH = 0.5;  // the paper's h = dx, at dx = a/2

}  // namespace

TEST(SphSliceField, AUniformFlowIsReproducedExactlyEverywhereInAPeriodicBox) {
  const Vec3 L(8, 6, 8), U(0.3, -0.1, 0.2);
  const FluidState f = lattice(L, kDx, [&](const Vec3&) { return U; });
  // A grid larger than the box: the periodic images fill it.
  const SliceGrid g = grid_over(-3, 11, -2, 10, 2.37, 0.13);
  const SliceField s = sph_slice_field(f, BeadState{}, L, kH, kDx, g);
  double worst = 0, shepard_lo = 1e9, shepard_hi = 0;
  for (std::size_t c = 0; c < s.u.size(); ++c) {
    ASSERT_FALSE(s.no_fluid[c]);
    worst = std::max(worst, (s.u[c] - Vec3(U.cast<float>().cast<double>())).norm());
    shepard_lo = std::min(shepard_lo, s.shepard[c]);
    shepard_hi = std::max(shepard_hi, s.shepard[c]);
  }
  std::printf("uniform flow: max |u - U| = %.2e; Shepard sum %.6f..%.6f\n", worst, shepard_lo,
              shepard_hi);
  // Normalised: exact to the round-off of the single-precision sums (the field is for the
  // picture: a colour level is 1/255 of the scale).
  EXPECT_LT(worst, 1e-5);
  // dx^3 sum_j W(x - x_j) over the lattice at h = dx: 1 to a part in a thousand anywhere.
  EXPECT_GT(shepard_lo, 0.999);
  EXPECT_LT(shepard_hi, 1.001);
}

TEST(SphSliceField, ALinearShearIsReproducedAtInteriorSamples) {
  // u = gamma (z - 5) x on a block with no periodic wrap; samples more than 3h from the
  // block's edges. The normalised interpolant of a linear field errs by gamma times the
  // kernel-weighted first moment of the lattice about the sample, which is small but not
  // zero off the lattice points: allowed 0.1 % of gamma dx.
  const Vec3 L(10, 4, 10);
  const double gamma = 0.04;
  const FluidState f =
      lattice(L, kDx, [&](const Vec3& x) { return Vec3(gamma * (x.z() - 5), 0, 0); });
  const SliceGrid g = grid_over(1.6, 8.4, 1.6, 8.4, 2.11, 0.07);
  const SliceField s = sph_slice_field(f, BeadState{}, Vec3::Zero(), kH, kDx, g);
  double worst = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const Vec3 x = sample_point(g, i, k);
      const Vec3 want(gamma * (x.z() - 5), 0, 0);
      worst = std::max(worst, (s.u[static_cast<std::size_t>(k * g.nx + i)] - want).norm());
    }
  std::printf("linear shear: max |u - u_exact| = %.3e = %.4f gamma dx\n", worst,
              worst / (gamma * kDx));
  EXPECT_LT(worst, 0.001 * gamma * kDx);
}

TEST(SphSliceField, ARotletOutsideABeadIsReproducedAwayFromItsSurface) {
  // u = T x r / r^3 about a bead of radius 1 at the centre of a 16 x 8 x 16 block (no
  // particles inside the bead). Samples inside the bead are flagged; samples at r >= 2.5
  // (more than 3h from the surface, and from the block's edges) match the rotlet within
  // 0.2 % of the local speed. A radial kernel averages a harmonic field (the rotlet is one)
  // to its centre value (the mean-value property), so the O(h^2 u'') smoothing error of
  // the interpolant vanishes and what is left is the lattice's discreteness.
  const Vec3 L(16, 8, 16), c(8, 4, 8), T(0, 1, 0);
  const auto rotlet = [&](const Vec3& x) {
    const Vec3 r = x - c;
    return Vec3(T.cross(r) / std::pow(r.norm(), 3));
  };
  FluidState f = lattice(L, kDx, rotlet);
  FluidState outside;
  for (std::size_t j = 0; j < f.x.size(); ++j)
    if ((f.x[j].cast<double>() - c).norm() > 1.0) {
      outside.x.push_back(f.x[j]);
      outside.v.push_back(f.v[j]);
    }
  BeadState bead;
  bead.radius = 1.0;
  bead.x.push_back(c);
  const SliceGrid g = grid_over(2, 14, 2, 14, c.y(), 0.1);
  const SliceField s = sph_slice_field(outside, bead, Vec3::Zero(), kH, kDx, g);
  double worst = 0;
  int flagged = 0, checked = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t cell = static_cast<std::size_t>(k * g.nx + i);
      const Vec3 x = sample_point(g, i, k);
      const double r = (x - c).norm();
      if (r < 1.0) {
        EXPECT_TRUE(s.no_fluid[cell]) << "a sample inside the bead is not flagged";
        ++flagged;
      }
      if (r < 2.5 || r > 4.5) continue;
      const Vec3 want = rotlet(x);
      worst = std::max(worst, (s.u[cell] - want).norm() / want.norm());
      ++checked;
    }
  std::printf(
      "rotlet: %d samples in 2.5 <= r <= 4.5, max relative error %.4f; %d flagged in the bead\n",
      checked, worst, flagged);
  EXPECT_GT(checked, 1000);
  EXPECT_GT(flagged, 200);
  EXPECT_LT(worst, 0.002);
}

TEST(SphSliceField, AFluidAtRestRendersTheColourOfZeroEverywhere) {
  const Vec3 L(12, 4, 8);
  Snapshot snap;
  snap.fluid =
      std::make_shared<FluidState>(lattice(L, kDx, [](const Vec3&) { return Vec3::Zero(); }));
  RenderSettings rs;
  rs.width = 160;
  rs.height = 96;
  rs.whole_box = true;
  rs.overlay.enabled = false;
  FrameInfo info;
  info.box = L;
  info.particle_spacing = kDx;
  Renderer r(rs);
  const Image img = r.render(snap, info);
  const auto& zero = color_table(rs.colormap)[0];
  int off = 0;
  for (std::size_t p = 0; p < img.rgba.size(); p += 4)
    for (int ch = 0; ch < 3; ++ch)
      off += std::abs(static_cast<int>(img.rgba[p + static_cast<std::size_t>(ch)]) -
                      zero[static_cast<std::size_t>(ch)]) > 1;
  EXPECT_EQ(off, 0) << "pixel channels away from the colour of zero speed";
}

TEST(SphSliceField, EverySampleIsTheBruteForceSumOverAllParticlesAndImages) {
  // The fast scatter (row spans in SIMD blocks, sph_slice_rows.hpp) against the formula
  // summed the obvious way: for every sample, every particle and every periodic image
  // within 3h, V W(r) and V W(r) v with the kernel of the engine. Random particles and
  // velocities in a 5 x 4 x 6 periodic box seen through a grid larger than the box (so
  // images on both sides count), plus a bead whose interior (and its images) is flagged.
  const Vec3 L(5, 4, 6);
  FluidState f;
  unsigned seed = 12345;
  auto uniform = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
  };
  for (int j = 0; j < 900; ++j) {
    f.x.push_back(Vec3(L.x() * uniform(), L.y() * uniform(), L.z() * uniform()).cast<float>());
    f.v.push_back(Vec3(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5).cast<float>());
  }
  BeadState bead;
  bead.radius = 0.8;
  bead.x.push_back(Vec3(4.6, 1.9, 0.3));  // near the box's corner: its images show
  const SliceGrid g = grid_over(-2.3, 7.9, -1.7, 8.2, 1.85, 0.0913);
  const SliceField s = sph_slice_field(f, bead, L, kH, kDx, g);
  const sph::QuinticKernel w(kH);
  const double volume = kDx * kDx * kDx;
  double worst_u = 0, worst_w = 0;
  int flagged = 0, mismatched_flags = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const Vec3 x = sample_point(g, i, k);
      double sw = 0;
      Vec3 su = Vec3::Zero();
      for (std::size_t j = 0; j < f.x.size(); ++j)
        for (int nx = -3; nx <= 3; ++nx)
          for (int ny = -1; ny <= 1; ++ny)
            for (int nz = -3; nz <= 3; ++nz) {
              const Vec3 xj = f.x[j].cast<double>() + Vec3(nx * L.x(), ny * L.y(), nz * L.z());
              const double r = (x - xj).norm();
              if (r >= w.rcut) continue;
              sw += volume * w.w(r);
              su += volume * w.w(r) * f.v[j].cast<double>();
            }
      bool inside = false;
      for (int nx = -3; nx <= 3; ++nx)
        for (int ny = -1; ny <= 1; ++ny)
          for (int nz = -3; nz <= 3; ++nz)
            inside |= (x - bead.x[0] - Vec3(nx * L.x(), ny * L.y(), nz * L.z())).norm() < 0.8;
      const std::size_t c = static_cast<std::size_t>(k * g.nx + i);
      worst_w = std::max(worst_w, std::abs(s.shepard[c] - sw));
      const bool flag = inside || sw < kMinShepard;
      mismatched_flags += flag != static_cast<bool>(s.no_fluid[c]);
      flagged += flag;
      if (!flag) worst_u = std::max(worst_u, (s.u[c] - su / sw).norm());
    }
  std::printf(
      "brute force: %d x %d samples, max |Shepard - sum| = %.2e, max |u - u_sum| = %.2e; %d "
      "flagged\n",
      g.nx, g.nz, worst_w, worst_u, flagged);
  EXPECT_EQ(mismatched_flags, 0);
  EXPECT_GT(flagged, 100);
  // The sums are single precision (sph_slice_rows.hpp): round-off of a few tens of terms.
  EXPECT_LT(worst_w, 1e-5);
  EXPECT_LT(worst_u, 1e-5);
}

TEST(SphSliceField, TheRendererRecomputesTheFieldWhenOneParticleChanges) {
  // The renderer keeps the last frame's field for a frame of the same snapshot (the live
  // panel while paused); a snapshot that differs in one particle's velocity only, at the
  // same step and time, must not be drawn from it.
  const Vec3 L(12, 4, 8);
  Snapshot snap;
  FluidState f = lattice(L, kDx, [](const Vec3& x) { return Vec3(0.01 * x.z(), 0, 0); });
  snap.fluid = std::make_shared<FluidState>(f);
  RenderSettings rs;
  rs.width = 160;
  rs.height = 96;
  rs.whole_box = true;
  rs.overlay.enabled = false;
  rs.color_max = 0.2;
  FrameInfo info;
  info.box = L;
  info.particle_spacing = kDx;
  Renderer r(rs);
  const Image first = r.render(snap, info);
  EXPECT_EQ(compare_images(r.render(snap, info), first, 0).max_channel_diff, 0);
  // The particle nearest the plane's centre, turned fast.
  std::size_t near = 0;
  for (std::size_t j = 0; j < f.x.size(); ++j)
    if ((f.x[j].cast<double>() - Vec3(6, 2, 4)).norm() <
        (f.x[near].cast<double>() - Vec3(6, 2, 4)).norm())
      near = j;
  f.v[near] = Vec3(0.2, 0, 0).cast<float>();
  snap.fluid = std::make_shared<FluidState>(f);
  const ImageDiff d = compare_images(r.render(snap, info), first, 2);
  EXPECT_GT(d.differing, 10) << "a changed particle was drawn from the cached field";
}

TEST(SphSliceField, TheRefinedFieldIsTheSummedOneWithinAColourLevel) {
  // What the renderer draws (sph_slice_field_refined: the sums taken at every second sample,
  // the others their six-point midpoints) against every sample summed, on the flow of the
  // live benchmark's kind: a lattice at dx = h = a/2 jittered by up to 0.2 dx, a bead of
  // radius 1 turning in a shear flow (no particles inside it), random velocity noise of
  // 5 % of the shear's largest speed, in a periodic box, at the renderer's finest spacing
  // h/4. Each speed within 0.5 % of the largest one (1.3 levels of the automatic colour
  // scale's 255), and the same samples flagged.
  const Vec3 L(12, 6, 12), c(6.1, 3.05, 5.9);
  unsigned seed = 777;
  auto uniform = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24) - 0.5;
  };
  const double gamma = 0.2, spin = 0.1;  // shear rate and the bead's rate of turning
  const FluidState f0 =
      lattice(L, kDx, [&](const Vec3& x) { return Vec3(gamma * (x.z() - 0.5 * L.z()), 0.0, 0.0); });
  FluidState f;
  for (std::size_t j = 0; j < f0.x.size(); ++j) {
    const Vec3 x = f0.x[j].cast<double>() + 0.4 * kDx * Vec3(uniform(), uniform(), uniform());
    const Vec3 r = x - c;
    if (r.norm() < 1.0) continue;
    // The bead's rotation, fading with distance, on the shear and noise.
    const Vec3 v = f0.v[j].cast<double>() + spin * Vec3(0, 1, 0).cross(r) / std::pow(r.norm(), 3) +
                   0.05 * gamma * 0.5 * L.z() * Vec3(uniform(), uniform(), uniform());
    f.x.push_back(x.cast<float>());
    f.v.push_back(v.cast<float>());
  }
  BeadState bead;
  bead.radius = 1.0;
  bead.x.push_back(c);
  const SliceGrid g = grid_over(-1, 13, -1, 13, c.y(), 0.25 * kH);
  const SliceField direct = sph_slice_field(f, bead, L, kH, kDx, g);
  const SliceField refined = sph_slice_field_refined(f, bead, L, kH, kDx, g);
  ASSERT_EQ(refined.u.size(), direct.u.size());
  double umax = 0, worst = 0;
  int mismatched_flags = 0;
  for (std::size_t k = 0; k < direct.u.size(); ++k) {
    mismatched_flags += direct.no_fluid[k] != refined.no_fluid[k];
    if (direct.no_fluid[k] || refined.no_fluid[k]) continue;
    umax = std::max(umax, direct.u[k].norm());
    worst = std::max(worst, std::abs(refined.u[k].norm() - direct.u[k].norm()));
  }
  std::printf("refined field: %d x %d samples, max |speed - summed speed| = %.4f of the largest\n",
              g.nx, g.nz, worst / umax);
  EXPECT_EQ(mismatched_flags, 0);
  EXPECT_GT(umax, 0.5 * gamma * 0.5 * L.z());
  EXPECT_LT(worst, 0.005 * umax);
  // A grid coarser than the refinement allows is summed at every sample.
  const SliceGrid coarse = grid_over(-1, 13, -1, 13, c.y(), 0.3 * kH);
  EXPECT_EQ(sph_slice_field_refined(f, bead, L, kH, kDx, coarse).u,
            sph_slice_field(f, bead, L, kH, kDx, coarse).u);
}
