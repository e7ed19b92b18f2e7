// Render benchmark (issue 5): milliseconds per 1280 x 720 frame for 30k and 300k
// fluid particles and for the bead-level views, PNG encoding per frame, and the
// engine's steps/s with frames on and off (through the same pipeline as `run`:
// render thread + PNG writer thread behind bounded queues).
//   ./build/bench/bench_render [--reps N]
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fmt/core.h>
#include <string>

#include "bench/bench_cli.hpp"
#include "app/pipeline/frame_pipeline.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/sph/simd_target.hpp"
#include "engine/simulation.hpp"
#include "render/colormap.hpp"
#include "render/field_pixels.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/sph_slice_field.hpp"
#include "render/row_bands.hpp"
#include "tests/render/render_scenes.hpp"

using namespace magchain;
namespace rs = magchain::render_scenes;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void frame_case(const char* label, RenderSettings s, const Snapshot& snap, const FrameInfo& info, int reps) {
  Renderer r(s);
  rs::fill_history(r);
  auto t0 = Clock::now();
  Image img = r.render(snap, info);  // first frame: shader compilation, font atlas
  const double first = since(t0);
  t0 = Clock::now();
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  // Each frame a snapshot of its own time, as a run's frames are (a frame of the same
  // snapshot again would take the renderer's cached SPH field).
  Snapshot frame = snap;
  for (int i = 0; i < reps; ++i) {
    frame.t = snap.t + 1e-9 * (i + 1);
    img = r.render(frame, info);
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double render_ms = 1e3 * since(t0) / reps;
  // CPU time of the whole process: the render thread and llvmpipe's rasterizer threads.
  const double cpu_ms = 1e3 *
                        (static_cast<double>(c1.tv_sec - c0.tv_sec) +
                         1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec)) /
                        reps;
  const std::string png = (std::filesystem::temp_directory_path() / "magchain_bench_frame.png").string();
  t0 = Clock::now();
  for (int i = 0; i < reps; ++i) write_png(png, img);
  const double png_ms = 1e3 * since(t0) / reps;
  const auto bytes = std::filesystem::file_size(png);
  std::filesystem::remove(png);
  fmt::print("  {:44} {:8.1f} ms render ({:.1f} ms CPU) {:8.1f} ms PNG ({:.0f} KiB)   first frame {:.0f} ms\n", label,
             render_ms, cpu_ms, png_ms, static_cast<double>(bytes) / 1024.0, 1e3 * first);
}

struct EngineRun {
  double steps_per_second = 0;
  FramePipelineStats stats;
};

// steps of sim, a frame every `every` steps (0: no frames).
EngineRun run_engine(Simulation& sim, std::int64_t steps, std::int64_t every, const RenderSettings& s,
                     const FrameInfo& base, const std::string& dir) {
  std::unique_ptr<FramePipeline> pipe;
  if (every > 0) {
    std::filesystem::create_directories(dir);
    pipe = std::make_unique<FramePipeline>(s, dir);
    pipe->wait_ready();
  }
  const auto t0 = Clock::now();
  std::int64_t frame = 0;
  for (std::int64_t i = 0; i < steps; ++i) {
    sim.step();
    if (pipe && i % every == 0) {
      FrameJob job;
      job.index = frame++;
      job.snapshot = sim.snapshot();
      job.info = base;
      pipe->submit(std::move(job));
    }
  }
  const double engine_s = since(t0);
  EngineRun r;
  if (pipe) r.stats = pipe->finish();
  r.steps_per_second = static_cast<double>(steps) / engine_s;
  std::filesystem::remove_all(dir);
  return r;
}

// Where a field frame's time goes: the interpolation alone, in CPU time of the process (the
// render thread and its row bands), summed at every sample and refined from every second
// one (what the renderer draws, sph_slice_field.hpp), and how far the two speeds differ.
void field_cost(const RenderSettings& s, const Snapshot& snap, const FrameInfo& info, int reps) {
  Renderer r(s);
  const ViewGeometry g = r.view_geometry(snap, info);
  const double h = info.smoothing_length > 0 ? info.smoothing_length : info.particle_spacing;
  const SliceGrid grid = view_slice_grid(g.cx, g.cz, g.y0, g.ppu, s.width, s.height, s.grid, h);
  std::size_t near = 0;
  for (const auto& x : snap.fluid->x) near += std::abs(x.y() - g.y0) < 3 * h;
  auto ms = [reps](const timespec& a, const timespec& b) {
    return 1e3 * (static_cast<double>(b.tv_sec - a.tv_sec) + 1e-9 * static_cast<double>(b.tv_nsec - a.tv_nsec)) / reps;
  };
  SliceField fields[2];
  for (int refined = 0; refined < 2; ++refined) {
    timespec c0{}, c1{}, w0{}, w1{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    clock_gettime(CLOCK_MONOTONIC, &w0);
    for (int k = 0; k < reps; ++k)
      fields[refined] = refined ? sph_slice_field_refined(*snap.fluid, snap.beads, info.box, h, info.particle_spacing, grid)
                                : sph_slice_field(*snap.fluid, snap.beads, info.box, h, info.particle_spacing, grid);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    fmt::print("    of which the SPH interpolation, {:22} {:.1f} ms ({:.1f} ms CPU, {} threads; {} x {} samples, {} "
               "particles within 3h)\n",
               refined ? "refined (drawn):" : "every sample summed:", ms(w0, w1), ms(c0, c1), row_band_threads(), grid.nx,
               grid.nz, near);
  }
  double umax = 0, worst = 0;
  for (std::size_t c = 0; c < fields[0].u.size(); ++c)
    if (!fields[0].no_fluid[c] && !fields[1].no_fluid[c]) {
      umax = std::max(umax, fields[0].u[c].norm());
      worst = std::max(worst, std::abs(fields[1].u[c].norm() - fields[0].u[c].norm()));
    }
  fmt::print("    refined against summed: max |speed difference| = {:.2g} of the largest speed\n", worst / umax);
  // The colouring of those speeds into the frame's pixels (field_pixels.hpp), on each SIMD target.
  std::vector<float> speed(fields[1].u.size());
  for (std::size_t c = 0; c < speed.size(); ++c) speed[c] = static_cast<float>(fields[1].u[c].norm());
  const double vmax = umax > 0 ? umax : 1.0;
  std::string line;
  for (const sph::SimdTarget t : sph::available_simd_targets()) {
    FieldPixels px;
    auto colour = [&] {
      colour_field(speed, grid.nx, grid.nz, grid.x0, grid.z0, grid.x0 + grid.nx * grid.spacing,
                   grid.z0 + grid.nz * grid.spacing, vmax, color_table(s.colormap), g.cx, g.cz, g.ppu, s.width,
                   s.height, px, t);
    };
    colour();  // untimed: the block's buffer allocated, as the renderer keeps it
    timespec c0{}, c1{}, w0{}, w1{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    clock_gettime(CLOCK_MONOTONIC, &w0);
    for (int k = 0; k < reps; ++k) colour();
    clock_gettime(CLOCK_MONOTONIC, &w1);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    line += fmt::format("{}{} {:.2f} ms ({:.2f} CPU)", line.empty() ? "" : ", ", sph::simd_target_name(t), ms(w0, w1),
                        ms(c0, c1));
  }
  fmt::print("    of which the colouring ({} x {} px): {}\n", s.width, s.height, line);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 10;
  CLI::App app{"Render benchmark: frame times of the Fig. 2 and Fig. 4 views"};
  bool sph_only = false;
  app.add_option("--reps", reps, "frames timed per case")->check(bench::kCount);
  app.add_flag("--sph-only", sph_only, "only the SPH field frames (no bead-level frames, no engine runs)");
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;

  RenderSettings hd;  // 1280 x 720, fig2, overlay on
  {
    Renderer probe(hd);
    fmt::print("render benchmark, {} x {} px, {}\n", hd.width, hd.height, probe.context_description());
  }
  fmt::print("ms per frame (mean of {} frames after the first; PNG: libpng level 1, SUB filter)\n", reps);
  const Vec3 box(50, 25, 50);
  for (std::size_t n : {std::size_t(30000), std::size_t(300000)}) {
    const Snapshot snap = rs::random_fluid(n, box);
    FrameInfo info = rs::info_for(snap, 1, box, 0.33);
    RenderSettings field = hd;
    field.whole_box = true;
    {
      // The SPH interpolant (render.fluid = "field") with the particles' own spacing as dx = h.
      FrameInfo fi = info;
      fi.particle_spacing = std::cbrt(box.prod() / static_cast<double>(n));
      frame_case(fmt::format("fig2 field, {}k particles (h = {:.2f} a)", n / 1000, fi.particle_spacing).c_str(),
                 field, snap, fi, reps);
      field_cost(field, snap, fi, reps);
    }
    RenderSettings slab = field;
    slab.fluid = "points";
    std::size_t in_slab = 0;
    for (const auto& x : snap.fluid->x) in_slab += std::abs(x.y() - 12.5f) <= 1.0f;
    frame_case(fmt::format("fig2, {}k particles, slab 2 a ({} drawn)", n / 1000, in_slab).c_str(), slab, snap, info,
               reps);
    RenderSettings all = slab;
    all.slab = 1e3;
    frame_case(fmt::format("fig2, {}k particles, all drawn", n / 1000).c_str(), all, snap, info, reps);
  }
  {
    // The live benchmark's SPH chain (scripts/bench_live.py): sph_fig3_1.6w in a
    // 40 x 19 x 40 box at dx = a/2 (30 148 particles), 20 steps from rest, in the
    // default chain-centred view.
    const Scenario sc = load_scenario(std::string(MAGCHAIN_SOURCE_DIR) + "/assets/scenarios/sph_fig3_1.6w.toml",
                                      {"box.ly=9.5", "fluid.threads=2"});
    auto sim = make_simulation(sc.params);
    for (int i = 0; i < 20; ++i) sim->step();
    const Snapshot snap = sim->snapshot();
    FrameInfo info;
    info.particle_spacing = sc.params.fluid.dx;
    info.smoothing_length = sc.params.fluid.h_over_dx * sc.params.fluid.dx;
    info.box = Vec3(sc.params.box.lx, sc.params.box.ly, sc.params.box.lz);
    info.omega_c = sim->setup().omega_c_eq27;
    frame_case(fmt::format("fig2 field, SPH chain, {} particles", snap.fluid->x.size()).c_str(), hd, snap, info,
               reps);
    field_cost(hd, snap, info, reps);
  }
  if (!sph_only) {
    const Snapshot snap = rs::s_chain();
    const FrameInfo info = rs::info_for(snap);
    frame_case("fig2, bead-level (stokes flow on a 4 px grid)", hd, snap, info, reps);
    RenderSettings f4 = hd;
    f4.view = "fig4";
    frame_case("fig4, bead-level", f4, snap, info, reps);
    RenderSettings bare = hd;
    bare.overlay.enabled = false;
    frame_case("fig2, bead-level, no overlay", bare, snap, info, reps);
  }

  if (sph_only) return 0;
  fmt::print("\nengine steps/s with frames off and on (1280 x 720, fig2, render + PNG threads)\n");
  const std::string tmp = (std::filesystem::temp_directory_path() / "magchain_bench_frames").string();
  {
    // SPH fluid, 14 x 14 x 6 box at dx = 1/3: 31752 particles (Taylor-Green vortex).
    const std::string path = std::string(MAGCHAIN_SOURCE_DIR) + "/assets/scenarios/sph_taylor_green.toml";
    const Scenario sc = load_scenario(path, {"box.lx=14", "box.ly=14", "box.lz=6", "time.duration=1000"});
    FrameInfo info;
    info.particle_spacing = sc.params.fluid.dx;
    info.smoothing_length = sc.params.fluid.h_over_dx * sc.params.fluid.dx;
    info.box = Vec3(sc.params.box.lx, sc.params.box.ly, sc.params.box.lz);
    RenderSettings s = hd;
    s.slab = 1.0;
    const std::int64_t steps = 60;
    auto off_sim = make_simulation(sc.params);
    const EngineRun off = run_engine(*off_sim, steps, 0, s, info, tmp);
    for (std::int64_t every : {10, 5, 1}) {
      auto on_sim = make_simulation(sc.params);
      const EngineRun on = run_engine(*on_sim, steps, every, s, info, tmp);
      fmt::print("  sph fluid, {} particles, a frame every {:2} steps: {:7.2f} steps/s off, {:7.2f} on ({:+.1f} %), "
                 "{:.1f} ms render + {:.1f} ms PNG per frame, engine waited {:.2f} s\n",
                 off_sim->fluid_summary()->particles, every, off.steps_per_second, on.steps_per_second,
                 100.0 * (on.steps_per_second / off.steps_per_second - 1), 1e3 * on.stats.render_seconds / std::max<double>(1, static_cast<double>(on.stats.frames)),
                 1e3 * on.stats.write_seconds / std::max<double>(1, static_cast<double>(on.stats.frames)), on.stats.wait_seconds);
    }
  }
  {
    // The quick scenario's chain (stokes), frames as in its [render] section.
    const Scenario sc = load_scenario(std::string(MAGCHAIN_SOURCE_DIR) + "/assets/scenarios/quick.toml");
    auto off_sim = make_simulation(sc.params);
    const std::int64_t steps = off_sim->setup().steps;
    FrameInfo info;
    info.omega_c = off_sim->setup().omega_c_eq27;
    info.breakup_gap = breakup_threshold(*off_sim);
    const EngineRun off = run_engine(*off_sim, steps, 0, sc.render, info, tmp);
    auto on_sim = make_simulation(sc.params);
    const std::int64_t every = on_sim->setup().sample_every * sc.render.frame_every;
    const EngineRun on = run_engine(*on_sim, steps, every, sc.render, info, tmp);
    fmt::print("  stokes quick chain, a frame every {} steps: {:.0f} steps/s off, {:.0f} on: the renderer bounds it "
               "({} frames, {:.1f} ms render + {:.1f} ms PNG per frame, engine waited {:.2f} s)\n",
               every, off.steps_per_second, on.steps_per_second, on.stats.frames,
               1e3 * on.stats.render_seconds / std::max<double>(1, static_cast<double>(on.stats.frames)),
               1e3 * on.stats.write_seconds / std::max<double>(1, static_cast<double>(on.stats.frames)), on.stats.wait_seconds);
  }
  return 0;
}
