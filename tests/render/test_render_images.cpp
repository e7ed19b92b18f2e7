// Image tests of the renderer: exact pixels of a known picture (colour ramps),
// reference images of small scenes of each view and model within stated tolerances,
// non-blank and moving frames, the implied Stokes flow against its formula, and a
// demonstration that moving one bead by one pixel fails the comparison.
//
// Regenerate the references (after an intended change of the pictures):
//   MAGCHAIN_UPDATE_REFERENCES=1 ./build/tests/magchain_render_tests
// On a failure the actual, expected and diff images are written to
// build/tests/render-failures/ (MAGCHAIN_FAILURE_DIR).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"
#include "render/colormap.hpp"
#include "render/image.hpp"
#include "render/implied_flow.hpp"
#include "render/renderer.hpp"
#include "tests/render/reference_images.hpp"
#include "tests/render/render_scenes.hpp"
#include "tests/support/scenes.hpp"

namespace fs = std::filesystem;
using namespace magchain;
namespace rs = magchain::render_scenes;
using namespace magchain::reference_images;

namespace {

RenderSettings small(const std::string& view, int w = 320, int h = 240) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.view = view;
  return s;
}

struct Scene {
  std::string name;
  RenderSettings settings;
  Snapshot snapshot;
  FrameInfo info;
  bool broken_history = false;
};

std::vector<Scene> reference_scenes() {
  std::vector<Scene> v;
  const Vec3 box(24, 6, 18);
  const Snapshot st = rs::s_chain();
  const Snapshot st_broken = rs::s_chain(0.9, 0.6);
  const Snapshot sph = rs::sph_chain(0.5, box);
  v.push_back({"fig2_stokes", small("fig2"), st, rs::info_for(st)});
  v.push_back({"fig4_stokes", small("fig4"), st, rs::info_for(st)});
  v.push_back({"fig4_stokes_broken", small("fig4"), st_broken, rs::info_for(st_broken, 2), true});
  v.push_back({"fig2_sph", small("fig2"), sph, rs::info_for(sph, 1, box, 0.5)});
  RenderSettings whole = small("fig2");
  whole.whole_box = true;
  whole.colormap = "viridis";
  v.push_back({"fig2_sph_box", whole, sph, rs::info_for(sph, 1, box, 0.5)});
  v.push_back({"fig4_sph", small("fig4"), sph, rs::info_for(sph, 1, box, 0.5)});
  RenderSettings marks = small("fig2", 480, 360);
  marks.arrows = true;
  marks.flow_lines = true;
  marks.overlay.enabled = false;
  v.push_back({"fig2_sph_marks", marks, sph, rs::info_for(sph, 1, box, 0.5)});
  RenderSettings bare = small("fig2", 160, 120);
  bare.overlay.enabled = false;
  v.push_back({"fig2_stokes_bare", bare, st, rs::info_for(st)});
  return v;
}

Image render_scene(const Scene& sc) {
  Renderer r(sc.settings);
  rs::fill_history(r, sc.snapshot.t, sc.broken_history);
  return r.render(sc.snapshot, sc.info);
}

}  // namespace

TEST(ColourRamp, ExactPixelsThroughTheShaderPath) {
  Renderer r(small("fig2", 64, 16));
  for (const std::string map : {"jet", "viridis", "gray"}) {
    const int w = 256, h = 8;
    const Image img = r.render_ramp(map, w, h);
    ASSERT_EQ(img.width, w);
    const ColorTable& top = color_table(map);
    const ColorTable& bottom = color_table("gray");
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto& c = y < h / 2 ? top[static_cast<std::size_t>(x)] : bottom[static_cast<std::size_t>(x)];
        const std::uint8_t* p = img.pixel(x, y);
        if (p[0] != c[0] || p[1] != c[1] || p[2] != c[2] || p[3] != 255) ++wrong;
      }
    EXPECT_EQ(wrong, 0) << map << ": pixels differing from the colour table";
    // The known colours themselves (jet: blue at 0, red at the top; rows top first).
    if (map == "jet") {
      EXPECT_EQ(img.pixel(0, 0)[2], 128);  // jet(0) = (0, 0, 0.5)
      EXPECT_EQ(img.pixel(255, 0)[0], 128);  // jet(1) = (0.5, 0, 0)
      EXPECT_EQ(img.pixel(255, h - 1)[1], 255);  // bottom half: gray(1) = white
    }
    // PNG write and read give back the same bytes.
    const fs::path png = fs::temp_directory_path() / ("magchain_ramp_" + map + ".png");
    write_png(png.string(), img);
    EXPECT_EQ(read_png(png.string()).rgba, img.rgba);
    fs::remove(png);
  }
}

TEST(ImageCompare, CountsPixelsMaxDifferenceAndPsnr) {
  Image a(10, 10), b(10, 10);
  for (auto& c : a.rgba) c = 100;
  b = a;
  ImageDiff d = compare_images(a, b, 2);
  EXPECT_EQ(d.differing, 0);
  EXPECT_TRUE(std::isinf(d.psnr));
  b.pixel(3, 4)[1] = 102;  // within the threshold
  b.pixel(5, 5)[0] = 200;  // beyond
  d = compare_images(a, b, 2);
  EXPECT_EQ(d.max_channel_diff, 100);
  EXPECT_EQ(d.differing, 1);
  EXPECT_DOUBLE_EQ(d.differing_fraction, 0.01);
  const double mse = (4.0 + 10000.0) / 300.0;
  EXPECT_NEAR(d.psnr, 10 * std::log10(255.0 * 255.0 / mse), 1e-9);
  EXPECT_FALSE(check_tolerance(d, kTolerance).empty());
  EXPECT_TRUE(check_tolerance(compare_images(a, a, 2), kTolerance).empty());
}

TEST(ImpliedFlow, StokesletAndRotletMatchTheFormula) {
  BeadState b;
  b.radius = 1.0;
  b.x = {Vec3(0, 0, 0)};
  b.v = {Vec3(0.2, 0, 0)};
  b.w = {Vec3::Zero()};
  // Along V: u = (3a/4)(1/r + 1/r) V = 1.5 a V / r; across: 0.75 a V / r.
  EXPECT_NEAR(stokes_implied_velocity(b, Vec3(3, 0, 0)).x(), 1.5 * 0.2 / 3, 1e-15);
  EXPECT_NEAR(stokes_implied_velocity(b, Vec3(0, 0, 4)).x(), 0.75 * 0.2 / 4, 1e-15);
  EXPECT_NEAR(stokes_implied_velocity(b, Vec3(0, 0, 4)).z(), 0.0, 1e-15);
  // Rotlet of Omega = (0, 0.3, 0): u = a^3 Omega x r / r^3; at r = (2, 0, 0): (0, 0, -0.6)/8.
  b.v = {Vec3::Zero()};
  b.w = {Vec3(0, 0.3, 0)};
  EXPECT_NEAR(stokes_implied_velocity(b, Vec3(2, 0, 0)).z(), -0.6 / 8, 1e-15);
  // Inside the bead: the rigid motion.
  EXPECT_NEAR(stokes_implied_velocity(b, Vec3(0.5, 0, 0)).z(), -0.15, 1e-15);

  // Two beads on the grid against the formula written out independently here.
  BeadState two;
  two.radius = 1.0;
  two.x = {Vec3(-2, 0, 0.5), Vec3(2.5, 0, -0.5)};
  two.v = {Vec3(0.1, 0, -0.05), Vec3(-0.02, 0, 0.08)};
  two.w = {Vec3(0, 0.04, 0), Vec3(0, -0.03, 0)};
  const int nx = 9, nz = 7;
  const double x0 = -6, z0 = -4, h = 1.3, y0 = 0.25;
  const auto grid = stokes_speed_grid(two, x0, z0, y0, h, nx, nz);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const double X = x0 + (i + 0.5) * h, Y = y0, Z = z0 + (k + 0.5) * h;
      double ux = 0, uy = 0, uz = 0;
      bool inside = false;
      for (int n = 0; n < 2; ++n) {
        const double rx = X - two.x[n].x(), ry = Y - two.x[n].y(), rz = Z - two.x[n].z();
        const double r = std::sqrt(rx * rx + ry * ry + rz * rz);
        inside = inside || r < 1.0;
        const double vx = two.v[n].x(), vy = two.v[n].y(), vz = two.v[n].z();
        const double rv = rx * vx + ry * vy + rz * vz;
        ux += 0.75 * (vx / r + rx * rv / (r * r * r));
        uy += 0.75 * (vy / r + ry * rv / (r * r * r));
        uz += 0.75 * (vz / r + rz * rv / (r * r * r));
        const double wy = two.w[n].y();  // Omega x r with Omega = (0, wy, 0)
        ux += wy * rz / (r * r * r);
        uz += -wy * rx / (r * r * r);
      }
      if (inside) continue;
      EXPECT_NEAR(grid[static_cast<std::size_t>(k * nx + i)], std::sqrt(ux * ux + uy * uy + uz * uz), 1e-6)
          << "sample " << i << "," << k;
    }
}

// rpy: the beads' loads from the model's mobility, each sphere's Rotne-Prager field; for
// a lone sphere that is Stokes's exact solution (translation: u = V (3a/(2r) - a^3/(2r^3))
// along V, V (3a/(4r) + a^3/(4r^3)) across; rotation: a^3 Omega x r / r^3), so the flow
// meets the sphere's rigid motion on its surface.
TEST(ImpliedFlow, RpyDrawsEachSpheresRotnePragerFieldExactForALoneSphere) {
  BeadState b;
  b.radius = 1.0;
  b.x = {Vec3(0, 0, 0)};
  b.v = {Vec3(0.2, 0, 0)};
  b.w = {Vec3(0, 0.3, 0)};
  const BeadLoads loads = rpy_bead_loads(b);
  EXPECT_NEAR(loads.force[0].x(), 6 * M_PI * 0.2, 1e-12);   // 6 pi eta a V over eta
  EXPECT_NEAR(loads.torque[0].y(), 8 * M_PI * 0.3, 1e-12);  // 8 pi eta a^3 Omega over eta
  const Vec3 along = rpy_implied_velocity(b, loads, Vec3(3, 0, 0));
  EXPECT_NEAR(along.x(), 0.2 * (1.5 / 3 - 0.5 / 27), 1e-14);
  EXPECT_NEAR(along.z(), -0.3 / 9, 1e-14);  // the rotlet: 0.3 y x 3 x / 27
  const Vec3 across = rpy_implied_velocity(b, loads, Vec3(0, 0, 3));
  EXPECT_NEAR(across.x(), 0.2 * (0.75 / 3 + 0.25 / 27) + 0.3 / 9, 1e-14);
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0.6, 0, 0.8)}) {
    const Vec3 p = dir * (1 + 1e-12);
    EXPECT_LT((rpy_implied_velocity(b, loads, p) - (b.v[0] + b.w[0].cross(p))).norm(), 1e-10);
  }
  // The renderer draws it for a frame of the rpy model, stokes's otherwise.
  RenderSettings s = small("fig2", 160, 120);
  s.overlay.enabled = false;
  s.color_max = 0.2;
  Snapshot snap;
  snap.beads.radius = 1;
  snap.beads.x = {Vec3(-1.5, 0, 0), Vec3(1.5, 0, 0.4)};
  snap.beads.v = {Vec3(0.1, 0, 0), Vec3(-0.05, 0, 0.02)};
  snap.beads.w = {Vec3::Zero(), Vec3(0, 0.02, 0)};
  snap.beads.q = {Quat::Identity(), Quat::Identity()};
  Renderer r(s);
  FrameInfo rpy;
  rpy.implied_flow = ImpliedFlow::rotne_prager;
  const Image a = r.render(snap, FrameInfo{}), c = r.render(snap, rpy);
  EXPECT_GT(compare_images(a, c, 2).differing_fraction, 0.1);
}

TEST(ImpliedFlow, RenderedColourIsTheFormulasSpeed) {
  // One bead moving along x, fig2, one flow sample per pixel, fixed colour scale:
  // the pixel at a known point shows the colour of the analytic speed there.
  RenderSettings s = small("fig2", 160, 120);
  s.grid = 1;
  s.color_max = 0.2;
  s.extent = 6;
  s.overlay.enabled = false;
  Snapshot snap;
  snap.beads.radius = 1;
  snap.beads.x = {Vec3(0, 0, 0)};
  snap.beads.v = {Vec3(0.1, 0, 0)};
  snap.beads.w = {Vec3::Zero()};
  snap.beads.q = {Quat::Identity()};
  Renderer r(s);
  const Image img = r.render(snap, FrameInfo{});
  const ViewGeometry g = r.view_geometry(snap, FrameInfo{});
  const ColorTable& jet = color_table("jet");
  int checked = 0;
  for (const auto& [col, row] : std::vector<std::pair<int, int>>{{130, 60}, {100, 30}, {80, 100}, {20, 59}}) {
    // pixel centre -> world (rows top first)
    const double X = g.cx + (col + 0.5 - 0.5 * s.width) / g.ppu;
    const double Z = g.cz + (0.5 * s.height - (row + 0.5)) / g.ppu;
    const double rx = X, rz = Z, rr = std::hypot(rx, rz);
    if (rr < 1.2) continue;
    const double ux = 0.75 * 0.1 * (1 / rr + rx * rx / (rr * rr * rr)), uz = 0.75 * 0.1 * (rx * rz / (rr * rr * rr));
    const double speed = std::hypot(ux, uz);
    // The colour table is sampled linearly between entries (as the shader does).
    const double u = std::min(1.0, speed / s.color_max) * 255;
    const int k0 = std::min(254, static_cast<int>(u));
    const double f = u - k0;
    const std::uint8_t* p = img.pixel(col, row);
    int best = 0;
    for (int c = 0; c < 3; ++c) {
      const double want = (1 - f) * jet[static_cast<std::size_t>(k0)][static_cast<std::size_t>(c)] +
                          f * jet[static_cast<std::size_t>(k0 + 1)][static_cast<std::size_t>(c)];
      best = std::max(best, static_cast<int>(std::ceil(std::abs(p[c] - want) - 1e-9)));
    }
    EXPECT_LE(best, 1) << "pixel " << col << "," << row << " speed " << speed;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

TEST(ReferenceImages, EachViewAndModelWithinTolerance) {
  for (const Scene& sc : reference_scenes()) {
    SCOPED_TRACE(sc.name);
    const Image img = render_scene(sc);
    expect_not_blank(img);
    expect_matches_reference(sc.name, img);
  }
}

TEST(ReferenceImages, SameInputSameBits) {
  const Scene sc = reference_scenes()[3];  // fig2_sph: particles, beads, overlay
  EXPECT_EQ(render_scene(sc).rgba, render_scene(sc).rgba);
}

TEST(ReferenceImages, OnePixelShiftOfOneBeadFails) {
  // The end bead moved by exactly one pixel, the view pinned (it would otherwise follow
  // the chain's mean): the comparison must fail.
  for (const std::string view : {"fig2", "fig4"}) {
    SCOPED_TRACE(view);
    RenderSettings s = small(view);
    s.overlay.enabled = false;
    const Snapshot a = rs::s_chain();
    const FrameInfo info = rs::info_for(a);
    Renderer r(s);
    const ViewGeometry g = r.view_geometry(a, info);
    Snapshot b = a;
    b.beads.x[6].x() += 1.0 / g.ppu;
    const Image ia = r.render(a, info, &g);
    const Image ib = r.render(b, info, &g);
    EXPECT_EQ(ia.rgba, render_scene({view, s, a, info}).rgba) << "pinning the view changed the picture";
    const ImageDiff d = compare_images(ib, ia, kTolerance.channel_threshold);
    const std::string why = check_tolerance(d, kTolerance);
    std::cout << view << ", end bead moved by one pixel: " << why << "\n";
    EXPECT_FALSE(why.empty()) << "a one-pixel move passed the tolerance";
  }
}

TEST(ReferenceImages, OnePixelShiftOfOneBeadFailsInTheFieldView) {
  // The SPH scene's smooth field (render.fluid = "field", the default): the end bead moved
  // by one pixel, the fluid particles and the view kept.
  const Vec3 box(24, 6, 18);
  RenderSettings s = small("fig2");
  s.overlay.enabled = false;
  ASSERT_EQ(s.fluid, "field");
  const Snapshot a = rs::sph_chain(0.5, box);
  const FrameInfo info = rs::info_for(a, 1, box, 0.5);
  Renderer r(s);
  const ViewGeometry g = r.view_geometry(a, info);
  Snapshot b = a;
  b.beads.x[6].x() += 1.0 / g.ppu;
  const ImageDiff d = compare_images(r.render(b, info, &g), r.render(a, info, &g), kTolerance.channel_threshold);
  const std::string why = check_tolerance(d, kTolerance);
  std::cout << "fig2 field, end bead moved by one pixel: " << why << "\n";
  EXPECT_FALSE(why.empty()) << "a one-pixel move passed the tolerance";
}
