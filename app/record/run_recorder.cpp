#include "app/record/run_recorder.hpp"

#include <fmt/core.h>

#include <limits>

#include "app/commands/commands.hpp"
#include "app/report/movie.hpp"
#include "app/resume/in_place_resume.hpp"
#include "app/resume/run_resume.hpp"
#include "app/run/output_folder.hpp"
#include "app/run/run_plan.hpp"
#include "engine/checkpoint.hpp"
#include "engine/model_traits.hpp"

namespace magchain {

FrameInfo run_frame_info(const RunPlan& plan) {
  FrameInfo info;
  info.omega_c = plan.sim->setup().omega_c_eq27;
  info.breakup_gap = breakup_threshold(*plan.sim);
  const FluidLattice lattice = fluid_lattice(plan.sc.params);
  info.particle_spacing = lattice.spacing;
  info.smoothing_length = lattice.smoothing_length;
  info.box = lattice.box;
  info.implied_flow = implied_flow_of(plan.sc.params.fluid.model);
  return info;
}

RunRecorder::RunRecorder(const RunPlan& plan, RecorderOptions options)
    : plan_(plan), opt_(std::move(options)), steps_(plan.sim->setup().steps),
      base_info_(run_frame_info(plan)) {}

RunRecorder::~RunRecorder() = default;

int RunRecorder::open_frames() {
  const RenderSettings& rset = plan_.sc.render;
  if (!rset.frames) return kExitOk;
  const std::string frames_dir = plan_.dir + "/frames";
  if (rset.movie) {
    ffmpeg_ = find_on_path("ffmpeg");
    if (ffmpeg_.empty())
      fmt::print(stderr,
                 "warning: render.movie: ffmpeg is not installed (Debian package ffmpeg; "
                 "scripts/setup.sh installs it): writing the frames only, no movie\n");
  }
  try {
    pipeline_ = std::make_unique<FramePipeline>(rset, frames_dir);
    pipeline_->wait_ready();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: the renderer does not start: {}\n", e.what());
    return kExitFailure;
  }
  // Frames of an earlier run in the folder would end up in the movie: they go (resumed
  // in place, the frames go on, and those missing up to the checkpoint are made again).
  if (!plan_.in_place) {
    remove_numbered_frames(frames_dir, ".png");
  } else {
    try {
      const KeptFrameCount kept =
          keep_frames_in_place(plan_, *pipeline_, base_info_, opt_.drop_frames, opt_.quiet);
      kept_frames_ = kept.kept;
      history_plotted_ = kept.history_plotted;
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: frames: rendering the missing frames again: {}\n", e.what());
      return kExitFailure;
    }
  }
  if (!opt_.quiet)
    fmt::print(stderr, "  frames: {} view, {} x {} px, every {} samples, into {}/frames ({})\n",
               rset.view, rset.width, rset.height, rset.frame_every, plan_.dir,
               pipeline_->context_description());
  return kExitOk;
}

int RunRecorder::open_stream() {
  const OutputParams& oset = plan_.sc.params.output;
  if (!oset.stream) return kExitOk;
  const std::string path = plan_.dir + "/run.mcs";
  try {
    if (plan_.in_place)  // cut after the checkpoint frame, and go on from there
      stream_ = std::make_unique<StreamPipeline>(path, plan_.saved->frames.size(),
                                                 stream::StreamOptions{oset.stream_level});
    else
      stream_ = std::make_unique<StreamPipeline>(path, plan_.stream_header,
                                                 stream::StreamOptions{oset.stream_level});
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: output.stream: {}\n", e.what());
    return kExitBadInput;
  }
  if (!opt_.quiet)
    fmt::print(
        stderr,
        "  stream: {}/run.mcs, a frame every {} samples, fluid: {}, a checkpoint every {} frames\n",
        plan_.dir, oset.stream_every, stream::fluid_storage_name(plan_.stream_header.fluid),
        oset.checkpoint_every);
  return kExitOk;
}

void RunRecorder::open_series() {
  const bool fluid_only = plan_.fluid_only();
  const std::string& dir = plan_.dir;
  if (!plan_.in_place) remove_previous_outputs(dir, fluid_only, plan_.sc.params.output.stream);
  write_file_atomically(dir + "/scenario.toml", plan_.sc.effective + "\n");
  if (plan_.in_place) {
    keep_csv_rows(dir + "/series.csv", plan_.samples_done);
    if (!fluid_only) keep_csv_rows(dir + "/bonds.csv", plan_.samples_done);
  }
  if (fluid_only) {
    fluid_ = std::make_unique<FluidSeriesWriter>(dir + "/series.csv", plan_.in_place);
  } else {
    series_ = std::make_unique<SeriesWriter>(dir + "/series.csv", plan_.in_place);
    bonds_ = std::make_unique<BondWriter>(dir + "/bonds.csv", plan_.sc.params.beads.count,
                                          plan_.in_place);
  }
  progress_ = std::make_unique<Progress>(plan_.sc.params.name, !opt_.quiet);
  rows_ = plan_.samples_done;
  // Frames: every render.frame_every-th sample; the theta(t) history goes with them.
  // A resumed run goes on with the numbering of the samples it had taken.
  // (PNG frames: numbered on in place; a new folder starts at frame_000000 for ffmpeg.)
  sample_index_ = plan_.samples_done;
  frame_index_ = plan_.in_place ? plan_.taken(plan_.sc.render.frame_every) : 0;
  last_frame_step_ = plan_.resumed_at_step;
  last_frame_time_ = std::chrono::steady_clock::now();
  // A resumed run's first frame plots the samples before the checkpoint too, read back
  // from the interrupted run's series (cut to them above when in place).
  if (pipeline_ && !fluid_only && plan_.samples_done > 0)
    pending_ = resumed_theta_history(plan_, history_plotted_, opt_.quiet);
  stream_sample_ = plan_.samples_done;
  stream_frames_ = plan_.taken(plan_.sc.params.output.stream_every);
}

// At every sample, on the engine thread.
bool RunRecorder::on_sample(const Simulation& sim, const ChainSample& sample,
                            const ChainProgress& chain) {
  // The series rows first: a checkpoint frame in the stream implies that the rows up
  // to it are on disk (flushed before the frame is queued), so a resume can cut
  // the series back to them.
  write_series(sim, sample);
  if (stream_ && !submit_stream_frame(sim, chain)) return false;
  if (pipeline_ && !submit_png_frame(sim, sample)) return false;
  progress_->update(static_cast<double>(sample.step) / static_cast<double>(steps_), sample.step);
  return !(opt_.stop_requested && opt_.stop_requested());
}

void RunRecorder::write_series(const Simulation& sim, const ChainSample& sample) {
  if (fluid_) {
    fluid_->write(sample.t, sample.step, *sim.fluid_summary());
  } else {
    series_->write(sample, sim.stats().substeps);
    bonds_->write(sample);
  }
  if (++rows_ % 64 == 0) flush();
}

// A stream frame every output.stream_every samples, with the exact checkpoint every
// output.checkpoint_every frames.
bool RunRecorder::submit_stream_frame(const Simulation& sim, const ChainProgress& chain) {
  const OutputParams& oset = plan_.sc.params.output;
  if (stream_sample_++ % oset.stream_every != 0) return true;
  std::vector<std::uint8_t> checkpoint;
  if (oset.checkpoint_every > 0 && stream_frames_ % oset.checkpoint_every == 0) {
    checkpoint = opt_.checkpoint ? opt_.checkpoint(sim) : save_checkpoint(sim, chain);
    flush();
  }
  ++stream_frames_;
  // A frame with a checkpoint is never dropped.
  const bool may_drop = opt_.drop_frames && checkpoint.empty();
  if (stream_->submit(sim.snapshot(), std::move(checkpoint), may_drop) ==
      StreamPipeline::Result::Failed) {
    stream_failed_ = true;
    return false;
  }
  return true;
}

// A PNG frame every render.frame_every samples, with the theta(t) samples since the last.
bool RunRecorder::submit_png_frame(const Simulation& sim, const ChainSample& sample) {
  pending_.emplace_back(sample.t, sample.geometry.central_angle);
  if (sample_index_++ % plan_.sc.render.frame_every != 0) return true;
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_frame_time_).count();
  FrameJob job;
  job.index = frame_index_++;
  job.snapshot = sim.snapshot();
  job.info = base_info_;
  job.info.central_angle = sample.geometry.central_angle;
  job.info.fragments = sample.geometry.fragments;
  job.info.steps_per_second = sample.step > last_frame_step_ && dt > 0
                                  ? static_cast<double>(sample.step - last_frame_step_) / dt
                                  : std::numeric_limits<double>::quiet_NaN();
  job.history.swap(pending_);
  if (opt_.drop_frames) {
    const auto offer = pipeline_->try_submit(job);
    if (offer == FramePipeline::Offer::Failed) {
      render_failed_ = true;
      return false;
    }
    if (offer == FramePipeline::Offer::Full) {
      pending_.swap(job.history);  // the next frame plots these samples
      --frame_index_;
      return true;
    }
  }
  last_frame_time_ = now;
  last_frame_step_ = sample.step;
  if (!opt_.drop_frames && !pipeline_->submit(std::move(job))) {
    render_failed_ = true;
    return false;
  }
  return true;
}

void RunRecorder::flush() {
  if (series_) series_->flush();
  if (bonds_) bonds_->flush();
  if (fluid_) fluid_->flush();
}

void RunRecorder::finish_series() {
  flush();
  if (progress_) progress_->finish();
}

RecordEnd RunRecorder::close(nlohmann::json& summary) {
  RecordEnd end;
  end.rendered = pipeline_ != nullptr;
  end.streamed = stream_ != nullptr;
  end.kept_frames = kept_frames_;
  end.render_failed = render_failed_;
  end.stream_failed = stream_failed_;
  if (pipeline_) {
    try {
      end.frames = pipeline_->finish();
    } catch (const std::exception& e) {
      end.render_error = e.what();
    }
    const RenderSettings& rset = plan_.sc.render;
    // Resumed in place: the frames kept from before the interruption count too.
    summary["render"] = {{"frames", end.frames_in_folder()},
                         {"view", rset.view},
                         {"width", rset.width},
                         {"height", rset.height},
                         {"frame_every", rset.frame_every},
                         {"engine_wait_seconds", end.frames.wait_seconds},
                         {"dropped", end.frames.dropped}};
  }
  if (stream_) {
    try {
      end.stream = stream_->finish();
    } catch (const std::exception& e) {
      end.stream_error = e.what();
    }
    if (plan_.in_place) add_kept_stream_frames(*plan_.saved, end.stream);
    const StreamPipelineStats& s = end.stream;
    summary["stream"] = {{"path", plan_.dir + "/run.mcs"},
                         {"frames", s.frames},
                         {"dropped", s.dropped},
                         {"checkpoints", s.checkpoints},
                         {"bytes", s.file_bytes},
                         {"stream_every", plan_.sc.params.output.stream_every},
                         {"engine_wait_seconds", s.wait_seconds}};
  }
  return end;
}

void RunRecorder::trim_frames(const RecordEnd& end, bool completed) const {
  if (pipeline_ && plan_.in_place && completed && end.render_ok())
    remove_numbered_frames(plan_.dir + "/frames", ".png", frame_index_);
}

}  // namespace magchain
