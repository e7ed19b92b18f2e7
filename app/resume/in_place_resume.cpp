#include "app/resume/in_place_resume.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "app/resume/resume_frames.hpp"
#include "app/resume/run_resume.hpp"
#include "app/run/run_plan.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "engine/model_traits.hpp"

namespace magchain {

namespace {

// In place the PNG frames go on numbered by sample: they must keep the cadence and the
// size the run made them with (--out elsewhere starts a new set).
void check_frame_settings(const SavedState& saved, const RenderSettings& now) {
  const RenderSettings was = parse_scenario(saved.scenario, saved.path + " (its scenario)").render;
  if (was.frames &&
      (was.frame_every != now.frame_every || was.width != now.width || was.height != now.height))
    throw std::runtime_error(
        fmt::format("--resume {}: its PNG frames go on in place, so they keep the run's "
                    "render.frame_every = {} and size "
                    "{} x {} (asked: {}, {} x {}); give --out DIR to render the rest otherwise",
                    saved.path, was.frame_every, was.width, was.height, now.frame_every, now.width,
                    now.height));
}

// A run made longer by an earlier resume keeps its first length in the stream's header;
// scenario.toml beside the stream holds the length it was last run with.
std::string last_length_hint(const SavedState& saved, const Scenario& sc) {
  namespace fs = std::filesystem;
  const std::string stream_dir = resumed_stream_folder(saved);
  if (stream_dir.empty()) return "";
  const fs::path last_toml = fs::path(stream_dir) / "scenario.toml";
  if (!fs::is_regular_file(last_toml)) return "";
  try {
    const TimeParams& t = load_scenario(last_toml.string()).params.time;
    if (t.rotations > 0 && t.rotations != sc.params.time.rotations)
      return fmt::format(" (it was last run with --set time.rotations={}, {})", t.rotations,
                         last_toml.string());
    if (t.duration > 0 && t.duration != sc.params.time.duration)
      return fmt::format(" (it was last run with --set time.duration={}, {})", t.duration,
                         last_toml.string());
  } catch (const std::exception&) {
  }
  return "";
}

}  // namespace

std::string resumed_stream_folder(const SavedState& saved) {
  if (saved.kind != SavedState::Stream) return "";
  const std::string parent = std::filesystem::path(saved.path).parent_path().string();
  return parent.empty() ? "." : parent;
}

bool resumes_in_place(const SavedState& saved, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string stream_dir = resumed_stream_folder(saved);
  if (stream_dir.empty()) return false;
  std::error_code ec;
  return fs::equivalent(dir, stream_dir, ec) && fs::path(saved.path).filename() == "run.mcs";
}

void check_resume(const RunPlan& plan) {
  const SavedState& saved = *plan.saved;
  const Simulation& sim = *plan.sim;
  if (plan.in_place && plan.sc.render.frames) check_frame_settings(saved, plan.sc.render);
  if (sim.state().step > sim.setup().steps)
    throw std::runtime_error("--resume " + saved.path + ": the checkpoint is at step " +
                             std::to_string(sim.state().step) + ", past the run's end (" +
                             std::to_string(sim.setup().steps) +
                             " steps): give a longer time.duration or time.rotations" +
                             last_length_hint(saved, plan.sc));
  if (plan.in_place) {  // the kept frames and the series must be whole; checked before anything is
                        // cut
    check_kept_frames(saved.path, saved.frames.size());
    const std::int64_t need = samples_through(sim.setup(), sim.state().step);
    csv_rows_end(plan.dir + "/series.csv", need);
    if (plan.sc.params.beads.count > 0) csv_rows_end(plan.dir + "/bonds.csv", need);
  }
}

KeptFrameCount keep_frames_in_place(const RunPlan& plan, FramePipeline& pipeline,
                                    const FrameInfo& base, bool drop_frames, bool quiet) {
  const SavedState& saved = *plan.saved;
  const RenderSettings& rset = plan.sc.render;
  const RunSetup& s = plan.sim->setup();
  KeptFrameCount count;
  count.kept = plan.taken(rset.frame_every);
  const std::vector<std::int64_t> missing = missing_frames(plan.dir + "/frames", count.kept);
  if (missing.empty()) return count;
  KeptFrames kf;
  kf.stream = saved.path;
  kf.frame_every = rset.frame_every;
  kf.sample_every = s.sample_every;
  kf.steps = s.steps;
  kf.kept_stream_frames = static_cast<std::int64_t>(saved.frames.size());
  kf.base = base;
  // A fig2 view of a particle model's run needs the fluid, which output.stream_fluid =
  // "none" left out; --drop-frames numbers frames by what was rendered, not by sample.
  const bool particles = model_of(plan.sc.params).fluid_particles;
  kf.renderable = !drop_frames && !(particles && rset.view == "fig2" &&
                                    saved.header.fluid == stream::FluidStorage::None);
  if (plan.sc.params.beads.count > 0 && !plan.history_csv.empty())
    kf.history = read_theta_history(plan.history_csv, plan.samples_done);
  const RerenderResult rr = rerender_frames(pipeline, kf, missing);
  count.history_plotted = rr.history_fed;
  if (!quiet)
    fmt::print(
        stderr,
        "  frames: {} of the {} before the checkpoint were missing or cut short; {} rendered "
        "again from the stream (steps/s not known for them)\n",
        missing.size(), count.kept, rr.rendered);
  count.kept -= static_cast<std::int64_t>(missing.size());
  if (!rr.lost.empty())
    fmt::print(
        stderr,
        "warning: frames: {} missing frames (the first {}) cannot be rendered from the stream "
        "({}); the frame numbers have a gap, so no movie is made\n",
        rr.lost.size(), frame_file_name(rr.lost.front()),
        !kf.renderable && drop_frames ? "--drop-frames numbers frames as they were rendered"
        : !kf.renderable              ? "it stores no fluid, output.stream_fluid = \"none\""
                                      : "it holds no frame of their sample: output.stream_every");
  else if (saved.header.fluid != stream::FluidStorage::None && particles &&
           (saved.header.lossy() || (saved.header.fluid == stream::FluidStorage::Slice &&
                                     rset.slab > saved.header.slice_thickness + 1e-12)))
    fmt::print(stderr,
               "warning: frames: the stream stores the fluid {}; the frames rendered again show "
               "that, not the run's own particles\n",
               saved.header.lossy() ? "rounded (lossy)" : "in a slice only");
  return count;
}

std::vector<std::pair<double, double>> resumed_theta_history(const RunPlan& plan,
                                                             std::size_t plotted, bool quiet) {
  std::vector<std::pair<double, double>> pending;
  if (!plan.history_csv.empty()) pending = read_theta_history(plan.history_csv, plan.samples_done);
  const bool had_history = !pending.empty();
  pending.erase(pending.begin(),
                pending.begin() + static_cast<std::ptrdiff_t>(std::min(plotted, pending.size())));
  if (!had_history && !quiet)
    fmt::print(stderr,
               "  note: no series.csv with the {} samples before the checkpoint{}{}: the "
               "theta(t) plot starts at the resume point\n",
               plan.samples_done, plan.history_csv.empty() ? "" : " at ", plan.history_csv);
  return pending;
}

void add_kept_stream_frames(const SavedState& saved, StreamPipelineStats& stats) {
  stats.frames += static_cast<std::int64_t>(saved.frames.size());
  for (const auto& e : saved.frames)
    stats.checkpoints += (e.flags & stream::kHasCheckpoint) ? 1 : 0;
}

}  // namespace magchain
