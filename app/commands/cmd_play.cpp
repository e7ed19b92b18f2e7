// `magchain play STREAM`: prints the header and index of a state stream (--info),
// re-renders its frames with any view settings (--out), exports them as VTK XML
// (--vtk), selects one frame (--frame, --time) or a range (--from/--to,
// --from-time/--to-time), and follows a stream that is still being written (--follow).
#include <fmt/core.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/pipeline/frame_pipeline.hpp"
#include "app/record/run_output.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "app/play/stream_view.hpp"
#include "app/scenario/view_overrides.hpp"
#include "app/play/vtk_export.hpp"
#include "engine/chain_diagnostics.hpp"
#include "engine/io/state_stream_reader.hpp"

namespace magchain {

namespace {

std::atomic<bool> g_play_interrupted{false};
extern "C" void on_play_sigint(int) { g_play_interrupted = true; }

using stream::StateStreamReader;
using stream::StreamError;
using stream::StreamHeader;

void prepare_dir(const std::string& option, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(option + " " + dir + ": cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
  const std::string probe = dir + "/.magchain-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw std::runtime_error(option + " " + dir + ": the folder is not writable");
  }
  fs::remove(probe, ec);
}

std::string storage_text(const StreamHeader& h) {
  std::string s = stream::fluid_storage_name(h.fluid);
  if (h.fluid == stream::FluidStorage::Slice) s += fmt::format(" |y - {:g}| <= {:g}", h.slice_y0, 0.5 * h.slice_thickness);
  if (h.fluid != stream::FluidStorage::None)
    s += h.lossy() ? fmt::format(", lossy (positions to {:g}, velocities to {:g}; 0 = float32)", h.quantum_x, h.quantum_v)
                   : ", float32 (lossless)";
  return s;
}

nlohmann::json info_json(const StateStreamReader& r) {
  const StreamHeader& h = r.header();
  nlohmann::json j;
  j["path"] = r.path();
  j["bytes"] = r.file_size();
  j["version"] = h.version;
  j["indexed"] = r.indexed();
  j["model"] = h.model;
  j["beads"] = h.bead_count;
  j["fluid_particles"] = h.fluid_particles;
  j["fluid_storage"] = stream::fluid_storage_name(h.fluid);
  j["slice_thickness"] = h.slice_thickness;
  j["slice_y0"] = h.slice_y0;
  j["lossy"] = h.lossy();
  j["quantum_x"] = h.quantum_x;
  j["quantum_v"] = h.quantum_v;
  nlohmann::json setup = nlohmann::json::object();
  for (const auto& [k, v] : h.setup) setup[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  j["setup"] = setup;
  nlohmann::json bp = nlohmann::json::array();
  for (const auto& b : h.bead_particles) bp.push_back(b.size());
  j["bead_particles"] = bp;
  j["warnings"] = r.warnings();
  nlohmann::json idx = nlohmann::json::array();
  for (std::size_t k = 0; k < r.frames(); ++k) {
    const auto& e = r.entries()[k];
    idx.push_back({{"frame", k}, {"offset", e.offset}, {"bytes", e.size}, {"t", e.t}, {"step", e.step},
                   {"checkpoint", (e.flags & stream::kHasCheckpoint) != 0}});
  }
  j["frames"] = idx;
  j["scenario"] = h.scenario;
  return j;
}

void print_info(const StateStreamReader& r) {
  const StreamHeader& h = r.header();
  fmt::print("stream: {} ({} bytes)\n", r.path(), r.file_size());
  fmt::print("format: version {}, {}\n", h.version,
             r.indexed() ? "closed (seek index present)" : "not closed (no index: frames found by scanning)");
  fmt::print("model: {}, {} beads, {} fluid particles\n", h.model, h.bead_count, h.fluid_particles);
  fmt::print("fluid stored: {}\n", storage_text(h));
  std::string setup;
  for (const auto& [k, v] : h.setup) setup += fmt::format("{}{} = {:.10g}", setup.empty() ? "" : ", ", k, v);
  fmt::print("setup: {}\n", setup);
  if (!h.bead_particles.empty()) {
    std::size_t total = 0;
    for (const auto& b : h.bead_particles) total += b.size();
    fmt::print("bead particles: {} in {} beads\n", total, h.bead_particles.size());
  }
  std::size_t checkpoints = 0;
  for (const auto& e : r.entries()) checkpoints += (e.flags & stream::kHasCheckpoint) ? 1 : 0;
  if (r.frames() > 0)
    fmt::print("frames: {} (t = {:.6g} .. {:.6g}, steps {} .. {}), {} with a checkpoint\n", r.frames(),
               r.entries().front().t, r.entries().back().t, r.entries().front().step, r.entries().back().step, checkpoints);
  else
    fmt::print("frames: 0\n");
  fmt::print("index:\n  {:>7} {:>12} {:>9} {:>14} {:>10}  checkpoint\n", "frame", "offset", "bytes", "t", "step");
  for (std::size_t k = 0; k < r.frames(); ++k) {
    const auto& e = r.entries()[k];
    fmt::print("  {:>7} {:>12} {:>9} {:>14.8g} {:>10}  {}\n", k, e.offset, e.size, e.t, e.step,
               (e.flags & stream::kHasCheckpoint) ? "yes" : "-");
  }
  fmt::print("scenario:\n");
  std::size_t start = 0;
  while (start < h.scenario.size()) {
    const std::size_t end = h.scenario.find('\n', start);
    fmt::print("  {}\n", h.scenario.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

// Which frames to play: a predicate on (k, t) plus where to stop.
struct Selection {
  std::int64_t first = 0, last = std::numeric_limits<std::int64_t>::max();
  double t_first = -std::numeric_limits<double>::infinity(), t_last = std::numeric_limits<double>::infinity();
  bool wants(std::int64_t k, double t) const { return k >= first && k <= last && t >= t_first && t <= t_last; }
  bool past(std::int64_t k, double t) const { return k > last || t > t_last; }
};

}  // namespace

int cmd_play(const PlayOptions& o) {
  const bool have_frame = o.frame >= 0, have_time = !std::isnan(o.time);
  const bool have_range = o.from >= 0 || o.to >= 0 || !std::isnan(o.from_time) || !std::isnan(o.to_time);
  if (int(have_frame) + int(have_time) + int(have_range) > 1) {
    fmt::print(stderr, "error: --frame, --time and --from/--to/--from-time/--to-time select frames in different ways: give one\n");
    return kExitBadInput;
  }
  // Options that would be ignored: a selection without anything to do with the frames, a
  // look without frames to render.
  const bool have_look = !o.size.empty() || !o.view.empty() || !o.colormap.empty() || !std::isnan(o.slab) ||
                         !std::isnan(o.color_max) || o.whole_box || o.no_overlay || !o.overrides.empty();
  if ((have_frame || have_time || have_range) && o.out.empty() && o.vtk.empty() && !o.follow) {
    fmt::print(stderr, "error: --frame, --time and --from/--to select the frames to render (--out DIR) or export "
                       "(--vtk DIR); without either, play prints the header and the whole index (--info)\n");
    return kExitBadInput;
  }
  if (have_look && o.out.empty()) {
    fmt::print(stderr, "error: --size, --view, --colormap, --slab, --color-max, --whole-box, --no-overlay and --set "
                       "change how frames are rendered: give --out DIR\n");
    return kExitBadInput;
  }
  if (have_time && o.follow) {
    fmt::print(stderr, "error: --time needs the whole stream; with --follow use --from-time/--to-time\n");
    return kExitBadInput;
  }
  g_play_interrupted = false;
  auto previous = std::signal(SIGINT, on_play_sigint);
  struct Restore {
    void (*h)(int);
    ~Restore() { std::signal(SIGINT, h); }
  } restore{previous};

  // Open (with --follow, wait for the header of a stream that is being created).
  std::unique_ptr<StateStreamReader> reader;
  try {
    reader = open_stream(o.stream, o.follow, o.timeout, g_play_interrupted);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return g_play_interrupted ? kExitInterrupted : kExitBadInput;
  }
  StateStreamReader& r = *reader;
  const StreamHeader& h = r.header();
  for (const auto& w : r.warnings()) fmt::print(stderr, "warning: {}: {}\n", o.stream, w);

  const bool render = !o.out.empty(), vtk = !o.vtk.empty();
  if (o.info || (!render && !vtk && !o.follow)) {
    if (o.json)
      fmt::print("{}\n", info_json(r).dump(2));
    else
      print_info(r);
    if (!render && !vtk && !o.follow) return kExitOk;
  }

  // What the frames look like: the stream's [render] section, then --set, then the options.
  Scenario sc;
  try {
    sc = stream_render_scenario(h, o.stream, o, o.overrides);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", m);
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  if (render && h.fluid == stream::FluidStorage::Slice && sc.render.view == "fig2" &&
      sc.render.slab > h.slice_thickness + 1e-12 && h.slice_thickness < h.setup_value("box.ly", 0))
    fmt::print(stderr, "warning: the stream stores only the fluid slice |y - {:g}| <= {:g} (output.stream_slice); "
                       "the view shows no particle outside it\n", h.slice_y0, 0.5 * h.slice_thickness);

  // Which frames.
  Selection sel;
  auto frame_range_error = [&](const std::string& what) {
    fmt::print(stderr, "error: {}: the stream has {} frames{}\n", what, r.frames(),
               r.frames() ? fmt::format(" (0..{}, t = {:.6g} .. {:.6g})", r.frames() - 1, r.entries().front().t, r.entries().back().t) : "");
    return kExitBadInput;
  };
  if (have_frame) {
    if (!o.follow && static_cast<std::size_t>(o.frame) >= r.frames()) return frame_range_error(fmt::format("--frame {}", o.frame));
    sel.first = sel.last = o.frame;
  } else if (have_time) {
    const auto k = r.frame_at_time(o.time);
    if (!k) return frame_range_error(fmt::format("--time {:g}: before the first frame", o.time));
    sel.first = sel.last = static_cast<std::int64_t>(*k);
  } else if (have_range) {
    if (o.from >= 0) sel.first = o.from;
    if (o.to >= 0) sel.last = o.to;
    if (!std::isnan(o.from_time)) sel.t_first = o.from_time - 1e-9 * std::max(1.0, std::fabs(o.from_time));
    if (!std::isnan(o.to_time)) sel.t_last = o.to_time + 1e-9 * std::max(1.0, std::fabs(o.to_time));
    if (sel.first > sel.last || sel.t_first > sel.t_last) {
      fmt::print(stderr, "error: --from/--to: an empty range\n");
      return kExitBadInput;
    }
    if (!o.follow && static_cast<std::size_t>(sel.first) >= r.frames())
      return frame_range_error(fmt::format("--from {}", sel.first));
    if (!o.follow && o.to >= 0 && static_cast<std::size_t>(o.to) >= r.frames())
      fmt::print(stderr, "note: --to {} is past the stream's last frame, {}: the range ends there\n", o.to,
                 r.frames() - 1);
  }

  // The output folders, once the selection is known to be good (a refused play
  // leaves no empty folder behind).
  try {
    if (render) prepare_dir("--out", o.out);
    if (vtk) {
      prepare_dir("--vtk", o.vtk);
      // series.pvd lists this export's frames: an earlier export's .vtp files go.
      remove_numbered_frames(o.vtk, ".vtp");
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }

  std::unique_ptr<FramePipeline> pipeline;
  if (render) {
    try {
      pipeline = std::make_unique<FramePipeline>(sc.render, o.out);
      pipeline->wait_ready();
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: the renderer does not start: {}\n", e.what());
      return kExitFailure;
    }
  }
  const FrameInfo base = stream_frame_info(h);
  auto geometry_of = [&](const Snapshot& s) { return frame_geometry(s, base); };

  std::vector<std::pair<double, std::string>> pvd;
  std::int64_t played = 0, first_played = -1, last_played = -1;
  std::size_t history_next = 0;  // frames before this one are in the renderer's theta(t) plot
  std::size_t k = 0;
  bool stop = false, interrupted = false;
  int code = kExitOk;
  auto idle_since = std::chrono::steady_clock::now();
  try {
    while (!stop) {
      for (; k < r.frames() && !stop; ++k) {
        if (g_play_interrupted) {
          interrupted = stop = true;
          break;
        }
        const auto& e = r.entries()[k];
        const auto ki = static_cast<std::int64_t>(k);
        if (sel.past(ki, e.t)) {
          stop = true;
          break;
        }
        if (!sel.wants(ki, e.t)) continue;
        stream::StreamFrame f;
        try {
          f = r.read(k);
        } catch (const StreamError& err) {
          // A frame the stream lists that does not read back is corrupt: the frames before
          // it are kept, and the exit says the file is bad (2). Following a stream still
          // being written, it is where the writer stopped: a warning.
          fmt::print(stderr, "{}: {}: {}; stopped after frame {}\n", o.follow ? "warning" : "error", o.stream,
                     err.what(), last_played >= 0 ? std::to_string(last_played) : std::string("(none)"));
          if (!o.follow) code = kExitBadInput;
          stop = true;
          break;
        }
        if (pipeline) {
          FrameJob job;
          job.index = ki;
          // The theta(t) plot: every frame up to this one, as the run plotted its samples.
          for (; history_next < k; ++history_next) {
            const Snapshot bs = r.read_beads(history_next).snapshot;
            job.history.emplace_back(bs.t, geometry_of(bs).central_angle);
          }
          const ChainGeometry g = geometry_of(f.snapshot);
          job.history.emplace_back(f.snapshot.t, g.central_angle);
          history_next = k + 1;
          job.info = base;
          job.info.central_angle = g.central_angle;
          job.info.fragments = g.fragments;
          job.snapshot = f.snapshot;
          if (!pipeline->submit(std::move(job))) throw std::runtime_error("the renderer stopped");
        }
        if (vtk) {
          std::string name = frame_file_name(ki);
          name.replace(name.size() - 4, 4, ".vtp");
          write_vtp(o.vtk + "/" + name, h, f);
          pvd.emplace_back(f.snapshot.t, name);
        }
        if (o.follow && !o.quiet) fmt::print("frame {} t = {:.6g} step {}\n", k, f.snapshot.t, f.snapshot.step);
        if (first_played < 0) first_played = ki;
        last_played = ki;
        ++played;
      }
      if (stop || !o.follow || r.indexed()) break;
      // Follow: wait for more frames (or the index) of a stream still being written.
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (g_play_interrupted) {
        interrupted = true;
        break;
      }
      // Whether the writer is gone, asked before looking for new frames: frames it wrote
      // before it went are then still read by this refresh.
      const bool writer_gone = !r.writer_alive();
      if (r.refresh() > 0 || r.indexed()) {
        idle_since = std::chrono::steady_clock::now();
      } else if (writer_gone) {
        fmt::print(stderr, "warning: {}: its writer is gone and left no index (killed or crashed?); stopping with its "
                   "{} whole frames\n", o.stream, r.frames());
        break;
      } else if (std::chrono::duration<double>(std::chrono::steady_clock::now() - idle_since).count() > o.timeout) {
        fmt::print(stderr, "warning: {}: no new frame for {:g} s and no index yet; stopping (--timeout)\n", o.stream, o.timeout);
        break;
      }
    }
    if (o.follow)
      for (const auto& w : r.warnings())
        if (!r.indexed()) fmt::print(stderr, "warning: {}: {}\n", o.stream, w);
    if (vtk) write_pvd(o.vtk + "/series.pvd", pvd);
    FramePipelineStats stats;
    if (pipeline) stats = pipeline->finish();
    const std::string range = played ? fmt::format(" ({}..{})", first_played, last_played) : "";
    auto frames = [](std::int64_t n) { return fmt::format("{} frame{}", n, n == 1 ? "" : "s"); };
    if (render) fmt::print("play: {}{} rendered into {} ({:.1f} ms render per frame)\n", frames(stats.frames), range, o.out,
                           stats.frames ? 1e3 * stats.render_seconds / static_cast<double>(stats.frames) : 0.0);
    if (vtk) fmt::print("play: {}{} exported to {}/frame_NNNNNN.vtp and {}/series.pvd\n", frames(played), range, o.vtk, o.vtk);
    if (!render && !vtk) fmt::print("play: {}{} read{}\n", frames(played), range, r.indexed() ? ", stream closed" : "");
    if (played == 0 && (have_range || have_frame)) fmt::print(stderr, "warning: no frame in the selected range\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    code = kExitFailure;
  }
  if (interrupted && code == kExitOk) code = kExitInterrupted;
  return code;
}

}  // namespace magchain
