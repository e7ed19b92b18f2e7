// `magchain play STREAM`: prints the header and index of a state stream (--info),
// re-renders its frames with any view settings (--out), exports them as VTK XML
// (--vtk), selects one frame (--frame, --time) or a range (--from/--to,
// --from-time/--to-time), and follows a stream that is still being written (--follow).
// The pieces: app/play/stream_info (--info), app/play/frame_selection, app/play/stream_view
// (the look of the frames), app/play/stream_player (the frames loop).
#include <fmt/core.h>

#include <atomic>
#include <csignal>
#include <memory>

#include "app/commands/commands.hpp"
#include "app/pipeline/frame_pipeline.hpp"
#include "app/play/frame_selection.hpp"
#include "app/play/stream_info.hpp"
#include "app/play/stream_player.hpp"
#include "app/play/stream_view.hpp"
#include "app/play/vtk_export.hpp"
#include "app/record/run_output.hpp"
#include "app/run/output_folder.hpp"
#include "app/scenario/scenario_loader.hpp"

namespace magchain {

namespace {

std::atomic<bool> g_play_interrupted{false};
extern "C" void on_play_sigint(int) { g_play_interrupted = true; }

// What the frames look like: the stream's [render] section, then --set, then the options.
// Exit code on bad input (printed).
int render_scenario(const PlayOptions& o, const stream::StreamHeader& h, Scenario& sc) {
  if (!stream_render_scenario_or_say(h, o.stream, o, o.overrides, sc)) return kExitBadInput;
  if (!o.out.empty() && h.fluid == stream::FluidStorage::Slice && sc.render.view == "fig2" &&
      sc.render.slab > h.slice_thickness + 1e-12 && h.slice_thickness < h.setup_value("box.ly", 0))
    fmt::print(
        stderr,
        "warning: the stream stores only the fluid slice |y - {:g}| <= {:g} (output.stream_slice); "
        "the view shows no particle outside it\n",
        h.slice_y0, 0.5 * h.slice_thickness);
  return kExitOk;
}

// The output folders, once the selection is known to be good (a refused play leaves no
// empty folder behind).
int prepare_folders(const PlayOptions& o) {
  try {
    if (!o.out.empty()) prepare_folder("--out " + o.out, o.out, "");
    if (!o.vtk.empty()) {
      prepare_folder("--vtk " + o.vtk, o.vtk, "");
      // series.pvd lists this export's frames: an earlier export's .vtp files go.
      remove_numbered_frames(o.vtk, ".vtp");
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

// The frames played, rendered and exported; the last lines.
int play(const PlayOptions& o, stream::StateStreamReader& r, const Selection& sel,
         FramePipeline* pipeline) {
  StreamPlayer player(r, o, sel, pipeline, stream_frame_info(r.header()), g_play_interrupted);
  try {
    player.run();
    if (o.follow)
      for (const auto& w : r.warnings())
        if (!r.indexed()) fmt::print(stderr, "warning: {}: {}\n", o.stream, w);
    const bool render = !o.out.empty(), vtk = !o.vtk.empty();
    if (vtk) write_pvd(o.vtk + "/series.pvd", player.pvd);
    FramePipelineStats stats;
    if (pipeline) stats = pipeline->finish();
    const std::string range =
        player.played ? fmt::format(" ({}..{})", player.first_played, player.last_played) : "";
    auto frames = [](std::int64_t n) { return fmt::format("{} frame{}", n, n == 1 ? "" : "s"); };
    if (render)
      fmt::print(
          "play: {}{} rendered into {} ({:.1f} ms render per frame)\n", frames(stats.frames), range,
          o.out,
          stats.frames ? 1e3 * stats.render_seconds / static_cast<double>(stats.frames) : 0.0);
    if (vtk)
      fmt::print("play: {}{} exported to {}/frame_NNNNNN.vtp and {}/series.pvd\n",
                 frames(player.played), range, o.vtk, o.vtk);
    if (!render && !vtk)
      fmt::print("play: {}{} read{}\n", frames(player.played), range,
                 r.indexed() ? ", stream closed" : "");
    if (player.played == 0 && selects_frames(o) && player.code == kExitOk)  // else said why
      fmt::print(stderr, "warning: no frame in the selected range\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
  return player.interrupted && player.code == kExitOk ? kExitInterrupted : player.code;
}

}  // namespace

int cmd_play(const PlayOptions& o) {
  if (const std::string error = play_option_error(o); !error.empty()) {
    fmt::print(stderr, "error: {}\n", error);
    return kExitBadInput;
  }
  g_play_interrupted = false;
  auto previous = std::signal(SIGINT, on_play_sigint);
  struct Restore {
    void (*h)(int);
    ~Restore() { std::signal(SIGINT, h); }
  } restore{previous};

  // Open (with --follow, wait for the header of a stream that is being created).
  std::unique_ptr<stream::StateStreamReader> reader;
  try {
    reader = open_stream(o.stream, o.follow, o.timeout, g_play_interrupted);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return g_play_interrupted ? kExitInterrupted : kExitBadInput;
  }
  stream::StateStreamReader& r = *reader;
  for (const auto& w : r.warnings()) fmt::print(stderr, "warning: {}: {}\n", o.stream, w);

  const bool render = !o.out.empty(), vtk = !o.vtk.empty();
  if (o.info || (!render && !vtk && !o.follow)) {
    if (o.json)
      fmt::print("{}\n", info_json(r).dump(2));
    else
      print_info(r);
    if (!render && !vtk && !o.follow) return kExitOk;
  }
  Scenario sc;
  if (const int code = render_scenario(o, r.header(), sc); code != kExitOk) return code;
  Selection sel;
  if (const int code = select_frames(o, r, sel); code != kExitOk) return code;
  if (const int code = prepare_folders(o); code != kExitOk) return code;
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
  return play(o, r, sel, pipeline.get());
}

}  // namespace magchain
