#include "app/report/run_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "app/commands/commands.hpp"
#include "app/record/run_output.hpp"
#include "app/report/movie.hpp"
#include "app/run/run_plan.hpp"
#include "engine/model_traits.hpp"

namespace magchain {

namespace {

double fmt_deg(double rad) { return rad * 180.0 / M_PI; }

// How the chain did: broke, followed the field, or neither (fluid-only runs: the fluid).
void print_chain_outcome(const RunPlan& plan, const ChainRunResult& r,
                         const nlohmann::json& summary) {
  const int beads = plan.sc.params.beads.count;
  if (plan.fluid_only()) {
    const auto f = plan.sim->fluid_summary();
    fmt::print(
        "  fluid: {} particles, max speed {:.4g}, kinetic energy {:.6g}, density error {:.3g}\n",
        f->particles, f->max_speed, f->kinetic_energy, f->density_error_max);
  } else if (r.broke)
    fmt::print(
        "  broke at t = {:.6g} ({}), {} breakups, {} re-attachments\n", r.first_breakup_time,
        r.first_breakup_bond > 0
            ? fmt::format(
                  "bond {} of {}{}", r.first_breakup_bond, beads - 1,
                  BreakupTracker::is_central_bond(r.first_breakup_bond, beads) ? ", central" : "")
            : std::string("the beads were not one chain then"),
        r.breakups, r.reattachments);
  else if (std::isfinite(r.steady_phase_lag))
    fmt::print(
        "  followed the field: steady phase lag {:.2f} deg (Eq. 20: {:.2f} deg), central angle "
        "{:.2f} deg\n",
        fmt_deg(r.steady_phase_lag),
        fmt_deg(summary["eq20_phase_lag"].is_null() ? NAN
                                                    : summary["eq20_phase_lag"].get<double>()),
        fmt_deg(r.steady_central_angle));
  else if (!r.window_covered)
    fmt::print(
        "  did not break; the run is shorter than one rotation, too short to measure a steady "
        "phase lag\n");
  else
    fmt::print("  did not break; no steady phase lag within the last rotation\n");
}

}  // namespace

void print_run_heading(const RunPlan& plan, bool quiet) {
  if (quiet) return;
  const Simulation& sim = *plan.sim;
  const RunSetup& s = sim.setup();
  const Params& p = plan.sc.params;
  if (p.beads.count == 0)
    fmt::print(stderr, "{}: {} model, fluid only, {} steps of dt = {:.4g}{}\n", p.name,
               sim.model_name(), s.steps, s.dt, s.dt_auto ? " (auto)" : "");
  else
    fmt::print(stderr,
               "{}: {}, N = {}, omega = {:.6g} ({:.3g} w_c of Eq. 27), {} steps of dt = {:.4g}{}\n",
               p.name, model_heading(p), p.beads.count, s.omega, s.omega / s.omega_c_eq27, s.steps,
               s.dt, s.dt_auto ? " (auto)" : "");
  if (!sim.describe().empty()) fmt::print(stderr, "  {}\n", sim.describe());
}

int run_exit_code(const ChainRunResult& r, const RecordEnd& end, bool interrupted,
                  const std::string& dir) {
  if (!r.error.empty()) {
    fmt::print(stderr, "error: the run failed: {}\n", r.error);
    return kExitFailure;
  }
  if (end.stream_failed || !end.stream_error.empty()) {
    fmt::print(stderr, "error: output.stream: {}\n",
               end.stream_error.empty() ? "the stream writer stopped" : end.stream_error);
    return kExitFailure;
  }
  if (!end.render_ok()) {
    fmt::print(stderr, "error: frames: {}\n",
               end.render_error.empty() ? "the renderer stopped" : end.render_error);
    return kExitFailure;
  }
  if (interrupted) {
    fmt::print(stderr, "interrupted at step {}; outputs so far are in {}\n", r.steps, dir);
    return kExitInterrupted;
  }
  return kExitOk;
}

void print_run_outcome(const RunPlan& plan, const ChainRunResult& r, const nlohmann::json& summary,
                       const RecordEnd& end, double wall) {
  const std::string& dir = plan.dir;
  const std::int64_t resumed_at = plan.resumed_at_step;
  const std::int64_t steps_now = r.steps - resumed_at;  // a resumed run did the first ones before
  fmt::print(
      "{}: {} steps{} in {:.2f} s ({:.0f} steps/s)\n", plan.sc.params.name, r.steps,
      resumed_at > 0 ? fmt::format(" ({} after the resume at step {})", steps_now, resumed_at) : "",
      wall, wall > 0 ? static_cast<double>(steps_now) / wall : 0.0);
  print_chain_outcome(plan, r, summary);
  fmt::print("{}", warnings_line(plan.sim->stats()));
  fmt::print("  outputs: {0}/series.csv{1}, {0}/summary.json\n", dir,
             plan.fluid_only() ? "" : ", " + dir + "/bonds.csv");
  if (!end.streamed) return;
  const StreamPipelineStats& s = end.stream;
  fmt::print(
      "  stream: {}/run.mcs ({} frames{}, {:.3g} MB, compression ratio {:.2f}{}; the engine waited "
      "{:.2f} s for it)\n",
      dir, s.frames, s.dropped ? fmt::format(", {} dropped", s.dropped) : "",
      static_cast<double>(s.file_bytes) / 1e6,
      s.compressed_bytes
          ? static_cast<double>(s.payload_bytes) / static_cast<double>(s.compressed_bytes)
          : 1.0,
      plan.in_place ? " of the frames after the resume" : "", s.wait_seconds);
}

int report_frames_and_movie(const RunPlan& plan, const RecordEnd& end, const std::string& ffmpeg,
                            int code) {
  if (!end.rendered) return code;
  const FramePipelineStats& f = end.frames;
  const RenderSettings& rset = plan.sc.render;
  const std::string& dir = plan.dir;
  const double n = std::max<double>(1.0, static_cast<double>(f.frames));
  const std::int64_t in_folder = end.frames_in_folder();
  fmt::print(
      "  frames: {} in {}/frames{}{} ({:.1f} ms render, {:.1f} ms PNG per frame; the engine waited "
      "{:.2f} s for them)\n",
      in_folder, dir,
      end.kept_frames ? fmt::format(", {} kept from before the resume", end.kept_frames) : "",
      f.dropped ? fmt::format(", {} dropped", f.dropped) : "", 1e3 * f.render_seconds / n,
      1e3 * f.write_seconds / n, f.wait_seconds);
  if (rset.movie && !ffmpeg.empty() && in_folder > 0 && code != kExitFailure) {
    try {
      const std::int64_t in_movie = encode_movie(ffmpeg, dir, rset.fps, in_folder);
      fmt::print("  movie: {}/movie.mp4 ({} frames at {} fps)\n", dir, in_movie, rset.fps);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitFailure;
    }
  } else if (rset.movie && ffmpeg.empty()) {
    fmt::print("  movie: not made, ffmpeg is not installed (Debian package ffmpeg)\n");
  }
  return code;
}

}  // namespace magchain
