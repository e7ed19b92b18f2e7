// magchain: wiring of the command line to the subcommands (CLI11).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <vector>

#include "app/commands/commands.hpp"
#include "engine/sph/simd_target.hpp"

namespace {

std::string compiled_simd_list() {
  std::string s;
  for (const auto t : magchain::sph::compiled_simd_targets())
    s += (s.empty() ? "" : ", ") + magchain::sph::simd_target_name(t);
  return s;
}
// NaN stands for "not given" in the options' defaults, so a NaN given is refused here.
const CLI::Validator kNotNaN(
    [](std::string& s) -> std::string {
      return std::isnan(std::strtod(s.c_str(), nullptr)) ? "not a number: " + s : std::string();
    },
    "", "not NaN");

// Numbers at or above zero (or above it): CLI11's own NonNegativeNumber and
// PositiveNumber print their upper end, the largest double, in 309 digits.
CLI::Validator at_least_zero(bool strictly) {
  return CLI::Validator(
      [strictly](std::string& s) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || std::isnan(x)) return "not a number: " + s;
        if (strictly ? !(x > 0) : !(x >= 0))
          return std::string("must be ") + (strictly ? "> 0" : ">= 0") + ", got " + s;
        return std::string();
      },
      strictly ? "> 0" : ">= 0", strictly ? "positive" : "non-negative");
}
const CLI::Validator kNonNegative = at_least_zero(false);
const CLI::Validator kPositive = at_least_zero(true);

// An option's value that must not be empty (an empty --out would be taken as not given).
const CLI::Validator kNotEmpty(
    [](std::string& s) -> std::string { return s.empty() ? "an empty path" : std::string(); }, "",
    "not empty");

// The subcommand named on the command line, when it is none of the app's: its own
// message (CLI11 says only "A subcommand is required").
bool refuse_unknown_subcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->check_name(argv[1])) return false;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  std::cerr << "error: unknown subcommand \"" << argv[1] << "\" (one of " << names << ")\n"
            << "Run with --help for more information.\n";
  return true;
}

// --set key=value, repeatable: an override of a scenario key, or of a render.* key only.
void add_set_option(CLI::App* cmd, std::vector<std::string>& overrides, bool render_only = false) {
  cmd->add_option("--set", overrides,
                  render_only ? "override a render.* key: --set render.key=value"
                              : "override a scenario key: --set key=value")
      ->take_all()
      ->allow_extra_args(false);
}

// --plot PNG (drawing `what`) and --plot-size WxH, which needs it.
void add_plot_options(CLI::App* cmd, std::string& plot, std::string& plot_size,
                      const std::string& what) {
  auto* plot_option =
      cmd->add_option("--plot", plot, "draw " + what + " to this PNG")->check(kNotEmpty);
  cmd->add_option("--plot-size", plot_size, "--plot: image size WxH")
      ->capture_default_str()
      ->needs(plot_option);
}

// --host and --port of a command that serves HTTP.
void add_listen_options(CLI::App* cmd, std::string& host, int& port) {
  cmd->add_option("--host", host, "address to listen on (0.0.0.0: every network)")
      ->capture_default_str()
      ->check(kNotEmpty);
  cmd->add_option("--port", port, "TCP port (0: any free one)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
}

// --view --size --colormap --slab --color-max --whole-box --no-overlay (run and play).
void add_view_options(CLI::App* cmd, magchain::ViewOptions& v) {
  cmd->add_option("--view", v.view,
                  "fig2 (fluid slice by speed) or fig4 (bonds, field line, sectors) (render.view)");
  cmd->add_option("--size", v.size, "image size WxH, e.g. 1280x720 (render.width, render.height)");
  cmd->add_option("--slab", v.slab, "fig2: thickness of the fluid slice [a] (render.slab)")
      ->check(kNotNaN);
  cmd->add_option("--colormap", v.colormap, "jet, viridis or gray (render.colormap)");
  cmd->add_option("--color-max", v.color_max,
                  "speed at the top of the colour scale, 0 = per frame (render.color_max)")
      ->check(kNotNaN);
  cmd->add_flag("--whole-box", v.whole_box, "fig2: show the whole periodic box (render.whole_box)");
  cmd->add_flag("--no-overlay", v.no_overlay,
                "no Dear ImGui overlay (render.overlay.enabled = false)");
}
// The subcommand `run` and its options, parsed into run.
CLI::App* add_run_command(CLI::App& app, magchain::RunOptions& run) {
  auto* run_cmd =
      app.add_subcommand("run", "simulate a scenario; writes DIR/series.csv and DIR/summary.json");
  run_cmd->add_option("scenario", run.scenario,
                      "scenario file or name in the scenario library (assets/scenarios, "
                      "installed in share/magchain/scenarios)");
  run_cmd->add_option(
      "--resume", run.resume,
      "continue from a state stream (DIR/run.mcs: its last checkpoint frame, in place) or a "
      "checkpoint file (magchain step's save)");
  run_cmd->add_option("--out", run.out, "output folder (default out/<scenario name>)")
      ->check(kNotEmpty);
  add_set_option(run_cmd, run.overrides);
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress on stderr");
  auto* frames_flag = run_cmd->add_flag(
      "--frames", run.frames, "write DIR/frames/frame_NNNNNN.png while simulating (render.frames)");
  auto* movie_flag = run_cmd->add_flag(
      "--movie", run.movie, "also DIR/movie.mp4 through ffmpeg (render.movie; implies --frames)");
  auto* frame_every = run_cmd
                          ->add_option("--frame-every", run.frame_every,
                                       "samples of the series between frames (render.frame_every)")
                          ->check(CLI::Range(1, 1000000000));
  run_cmd
      ->add_flag("--no-frames", run.no_frames, "no frames, whatever the scenario's [render] says")
      ->excludes(frames_flag)
      ->excludes(movie_flag)
      ->excludes(frame_every);
  add_view_options(run_cmd, run);
  run_cmd->add_flag("--drop-frames", run.drop_frames,
                    "drop stream and PNG frames that find their queue full instead of waiting "
                    "(counted, reported)");
  return run_cmd;
}

// The subcommand `theory` and its options, parsed into theory.
CLI::App* add_theory_command(CLI::App& app, magchain::TheoryOptions& theory) {
  auto* theory_cmd = app.add_subcommand(
      "theory", "critical frequencies w_c(N) of every model (Eqs. 21, 27, 33-37)");
  theory_cmd->add_option("scenario", theory.scenario,
                         "scenario file or name (default: built-in defaults)");
  add_set_option(theory_cmd, theory.overrides);
  theory_cmd->add_flag("--csv", theory.csv, "CSV: N,eq21,eq27,eq33,eq34,eq35,eq36 (dimensionless)");
  theory_cmd->add_option("--n-min", theory.n_min, "smallest N")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000));
  theory_cmd->add_option("--n-max", theory.n_max, "largest N")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000));
  theory_cmd
      ->add_option("--ode", theory.ode,
                   "integrate the straight-chain ODE (Eq. 24) at the scenario's N, omega and "
                   "run length; write t,psi,chi,lag to this CSV")
      ->check(kNotEmpty);
  add_plot_options(theory_cmd, theory.plot, theory.plot_size,
                   "w_c(N) of every model (Fig. 5 style)");
  return theory_cmd;
}

// The subcommand `chart` and its options, parsed into chart.
CLI::App* add_chart_command(CLI::App& app, magchain::ChartOptions& chart) {
  auto* cmd = app.add_subcommand(
      "chart", "draw the series of a CSV (series,style,x,y,y_low,y_high) as a PNG chart");
  cmd->add_option("csv", chart.csv, "the CSV file")->required()->check(kNotEmpty);
  cmd->add_option("--plot", chart.plot, "the PNG to write")->required()->check(kNotEmpty);
  cmd->add_option("--plot-size", chart.plot_size, "image size WxH")->capture_default_str();
  cmd->add_option("--title", chart.title, "title above the chart");
  cmd->add_option("--x-label", chart.x_label, "x axis label")->capture_default_str();
  cmd->add_option("--y-label", chart.y_label, "y axis label")->capture_default_str();
  cmd->add_flag("--log-y", chart.log_y, "logarithmic y axis");
  cmd->add_flag("--integer-x", chart.integer_x, "x ticks at whole numbers only");
  cmd->add_option("--y-top", chart.y_top,
                  "the y axis reaches at least this high (room for the legend)")
      ->check(kNotNaN);
  return cmd;
}

// The subcommand `sweep` and its options, parsed into sweep.
CLI::App* add_sweep_command(CLI::App& app, magchain::SweepOptions& sweep) {
  auto* sweep_cmd =
      app.add_subcommand("sweep", "simulated critical frequency w_c(N) by bisection on omega");
  sweep_cmd->add_option("scenario", sweep.scenario,
                        "scenario file or name (--resume: the recorded one by default)");
  add_set_option(sweep_cmd, sweep.overrides);
  sweep_cmd->add_option("--n", sweep.n_range, "bead counts, A..B or A")->capture_default_str();
  sweep_cmd->add_flag("--csv", sweep.csv, "CSV: N,wc_sim,wc_eq27,...");
  sweep_cmd->add_option("--tol", sweep.tolerance, "relative bracket width to stop at")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  sweep_cmd->add_option("--rotations", sweep.rotations, "field rotations per trial")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 1e4));
  sweep_cmd->add_option("--lo", sweep.lo, "initial bracket low end, multiple of Eq. 27's w_c")
      ->capture_default_str()
      ->check(kPositive);
  sweep_cmd->add_option("--hi", sweep.hi, "initial bracket high end, multiple of Eq. 27's w_c")
      ->capture_default_str()
      ->check(kPositive);
  sweep_cmd
      ->add_option("--threads", sweep.threads,
                   "trials at once per process (MPI rank); 0: one per trial ready, at most the "
                   "cores (the node's share of them under mpirun)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  sweep_cmd
      ->add_option("--points", sweep.points,
                   "frequencies tried per round: 1 = bisection, K = (K+1)-section (the table "
                   "depends on it, not on threads or ranks)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  auto* sweep_out = sweep_cmd
                        ->add_option("--out", sweep.out,
                                     "record every trial in DIR as it ends (DIR/sweep.json, "
                                     "DIR/trials.jsonl, DIR/table.csv)")
                        ->check(kNotEmpty);
  sweep_cmd
      ->add_option("--resume", sweep.resume,
                   "continue the sweep recorded in DIR (any number of ranks); options not given "
                   "are the recorded ones")
      ->check(kNotEmpty)
      ->excludes(sweep_out);
  sweep_cmd
      ->add_option("--checkpoint-every", sweep.checkpoint_every,
                   "with --out/--resume: each trial saves its exact state to DIR/checkpoints this "
                   "often (seconds of wall time; 0: never), and a trial cut off continues from it")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e7));
  add_plot_options(sweep_cmd, sweep.plot, sweep.plot_size,
                   "the simulated w_c(N) and Eq. 27 (Fig. 5)");
  return sweep_cmd;
}

// The subcommand `serve` and its options, parsed into serve.
CLI::App* add_serve_command(CLI::App& app, magchain::ServeOptions& serve) {
  auto* serve_cmd = app.add_subcommand(
      "serve", "a live view: the newest frame of a state stream, over HTTP for a web browser");
  serve_cmd
      ->add_option("stream", serve.stream,
                   "the stream file, e.g. out/quick/run.mcs (it may still be written)")
      ->required();
  add_listen_options(serve_cmd, serve.host, serve.port);
  serve_cmd
      ->add_option("--timeout", serve.timeout, "wait this many seconds for the stream to appear")
      ->capture_default_str()
      ->check(kPositive);
  add_set_option(serve_cmd, serve.overrides, true);
  add_view_options(serve_cmd, serve);
  return serve_cmd;
}

// The subcommand `live` and its options, parsed into live.
CLI::App* add_live_command(CLI::App& app, magchain::LiveOptions& live) {
  auto* cmd = app.add_subcommand(
      "live",
      "an interactive session in a web browser: the engine runs, a Dear ImGui panel controls it; "
      "or a state stream played back");
  cmd->add_option("source", live.source,
                  "scenario file or name, a checkpoint file (save PATH), or a state stream (played "
                  "back; with --continue its run continues from its last checkpoint)")
      ->required();
  cmd->add_flag("--continue", live.continue_run,
                "STREAM: continue its run from its last checkpoint instead of playing it back");
  cmd->add_option("--fps", live.playback_fps,
                  "STREAM playback: frames per second while playing (default 10)")
      ->check(CLI::Range(0.5, 60.0));
  cmd->add_option("--frame", live.start_frame, "STREAM playback: the frame shown first (from 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--lossless", live.lossless,
                "the page takes PNG frames (the pixels as rendered) instead of JPEG");
  cmd->add_flag("--no-panel", live.no_panel,
                "frames without the control panel (view only: what play --out draws)");
  cmd->add_option(
         "--out", live.out,
         "output folder: series, stream, commands.txt, checkpoints (default out/<scenario name>)")
      ->check(kNotEmpty);
  add_set_option(cmd, live.overrides);
  add_listen_options(cmd, live.host, live.port);
  cmd->add_option("--samples-per-frame", live.samples_per_frame,
                  "samples the engine advances per frame while running (the panel changes it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  cmd->add_option("--frame-steps", live.frame_steps,
                  "base steps per frame instead of whole samples (a slow engine, e.g. SPH, still "
                  "moves on screen); the samples/frame slider takes over when moved")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  cmd->add_option("--max-fps", live.max_fps,
                  "frames of the engine's progress per second at most (fewer leave the engine more "
                  "of the machine; input is answered at once)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 240.0));
  cmd->add_flag("--paused", live.paused, "start paused");
  cmd->add_option("--jpeg-quality", live.jpeg_quality, "JPEG quality of the frames sent (1-100)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  add_view_options(cmd, live);
  return cmd;
}

// The subcommand `step` and its options, parsed into step.
CLI::App* add_step_command(CLI::App& app, magchain::StepOptions& step) {
  auto* step_cmd = app.add_subcommand(
      "step", "interactive, scriptable session: commands on stdin, one JSON reply line each");
  step_cmd
      ->add_option("source", step.source,
                   "scenario file or name, a checkpoint file (save PATH) or a state stream (its "
                   "last checkpoint)")
      ->required();
  add_set_option(step_cmd, step.overrides);
  step_cmd->add_flag("--quiet,-q", step.quiet, "no greeting on stderr");
  return step_cmd;
}

// The subcommand `play` and its options, parsed into play.
CLI::App* add_play_command(CLI::App& app, magchain::PlayOptions& play) {
  auto* play_cmd = app.add_subcommand(
      "play", "a state stream (DIR/run.mcs): header and index, re-rendered frames, VTK export");
  play_cmd->add_option("stream", play.stream, "the stream file, e.g. out/quick/run.mcs")
      ->required();
  play_cmd->add_flag("--info", play.info, "print the header and the seek index");
  play_cmd->add_flag("--json", play.json, "--info as JSON");
  play_cmd
      ->add_option("--out", play.out,
                   "render the selected frames into DIR/frame_NNNNNN.png (N: stream frame)")
      ->check(kNotEmpty);
  play_cmd
      ->add_option(
          "--vtk", play.vtk,
          "export the selected frames as DIR/frame_NNNNNN.vtp and DIR/series.pvd (VTK XML)")
      ->check(kNotEmpty);
  add_set_option(play_cmd, play.overrides, true);
  add_view_options(play_cmd, play);
  play_cmd->add_option("--frame", play.frame, "only stream frame K (from 0)")->check(kNonNegative);
  play_cmd->add_option("--time", play.time, "only the last frame at or before time T")
      ->check(kNotNaN);
  play_cmd->add_option("--from", play.from, "first frame of a range")->check(kNonNegative);
  play_cmd->add_option("--to", play.to, "last frame of a range (inclusive)")->check(kNonNegative);
  play_cmd->add_option("--from-time", play.from_time, "range: frames with t >= T")->check(kNotNaN);
  play_cmd->add_option("--to-time", play.to_time, "range: frames with t <= T")->check(kNotNaN);
  play_cmd->add_flag("--follow", play.follow,
                     "keep reading a stream still being written, until its index appears");
  play_cmd
      ->add_option("--timeout", play.timeout,
                   "--follow: stop after this many seconds without a new frame (at once when the "
                   "writer is gone)")
      ->capture_default_str()
      ->check(kPositive);
  play_cmd->add_flag("--quiet,-q", play.quiet, "--follow: no line per frame");
  return play_cmd;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace magchain;
  CLI::App app{"magchain: chains of superparamagnetic beads in a rotating magnetic field"};
  app.require_subcommand(1);
  // The version and the SIMD targets of the SPH pair passes (fluid.simd = "auto" takes
  // the first this CPU runs).
  app.set_version_flag("--version", "magchain 0.1.0\nSPH pair passes (fluid.simd): auto = " +
                                        sph::simd_target_name(sph::best_simd_target()) +
                                        "; this CPU runs " + sph::available_simd_names() +
                                        "; compiled: " + compiled_simd_list());

  // Each subcommand with its options, and what runs it once they are parsed.
  struct Subcommand {
    CLI::App* cli;
    std::function<int()> run;
  };
  RunOptions run;
  TheoryOptions theory;
  SweepOptions sweep;
  ServeOptions serve;
  LiveOptions live;
  StepOptions step;
  PlayOptions play;
  ChartOptions chart;
  const std::vector<Subcommand> subcommands = {
      {add_run_command(app, run), [&] { return cmd_run(run); }},
      {add_theory_command(app, theory), [&] { return cmd_theory(theory); }},
      {add_sweep_command(app, sweep), [&] { return cmd_sweep(sweep); }},
      {add_serve_command(app, serve), [&] { return cmd_serve(serve); }},
      {add_live_command(app, live), [&] { return cmd_live(live); }},
      {add_step_command(app, step), [&] { return cmd_step(step); }},
      {add_play_command(app, play), [&] { return cmd_play(play); }},
      {add_chart_command(app, chart), [&] { return cmd_chart(chart); }},
      {app.add_subcommand("keys", "list every scenario key with its default, unit and range"),
       [] { return cmd_keys(); }},
  };
  CLI::App* const run_cmd = subcommands[0].cli;
  CLI::App* const sweep_cmd = subcommands[2].cli;

  if (refuse_unknown_subcommand(app, argc, argv)) return kExitBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*sweep_cmd)
    for (const char* name : {"n", "tol", "rotations", "lo", "hi", "points"})
      if (sweep_cmd->get_option(std::string("--") + name)->count() > 0)
        sweep.given.emplace_back(name);
  if (*run_cmd && run.scenario.empty() == run.resume.empty()) {
    std::cerr << (run.scenario.empty()
                      ? "error: run: give a SCENARIO, or --resume STREAM|CHECKPOINT\n"
                      : "error: run: give a SCENARIO or --resume STREAM|CHECKPOINT, not both\n");
    return kExitBadInput;
  }
  // What the subcommands leave uncaught (fmt::print throws std::system_error when stdout
  // cannot be written, e.g. a full disk) ends with a message, not std::terminate.
  int code = kExitBadInput;
  try {
    for (const Subcommand& c : subcommands)
      if (*c.cli) code = c.run();
  } catch (const std::exception& e) {
    // fmt's own words for a stream it cannot write, which here is the standard output.
    const std::string what = e.what();
    if (what.rfind("cannot write to file", 0) == 0)
      std::fprintf(stderr, "error: cannot write the standard output%s\n", what.substr(20).c_str());
    else
      std::fprintf(stderr, "error: %s\n", what.c_str());
    return kExitFailure;
  }
  // Buffered output that cannot be written (stdout on a full disk) is an error too.
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    std::fprintf(stderr, "error: cannot write the standard output: %s\n", std::strerror(errno));
    return kExitFailure;
  }
  return code;
}
