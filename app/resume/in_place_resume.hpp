// `run --resume`: where a resumed run writes and what it keeps. A resume from a state
// stream writes into the stream's folder unless --out gives another; there (the stream is
// the folder's run.mcs) it continues the interrupted run's outputs in place: its series
// and bonds are cut back to the checkpoint, its stream after the checkpoint frame, and
// its PNG frames go on numbered by sample, those missing up to the checkpoint rendered
// again from the stream. The other pieces: app/resume/simulation_source (the restored
// simulation), app/resume/run_resume (cutting the CSV files, the kept stream frames),
// app/resume/resume_frames (rendering frames again). docs/resume.md describes it all.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"
#include "app/pipeline/stream_pipeline.hpp"
#include "app/resume/simulation_source.hpp"

namespace magchain {

struct RunPlan;

// The folder of the stream a run resumes from ("." for a stream in the working folder);
// "" when it resumes from a checkpoint file.
std::string resumed_stream_folder(const SavedState& saved);

// Whether a resume from a stream writes into the stream's own folder (dir), where the
// stream is run.mcs: then it continues the outputs in place.
bool resumes_in_place(const SavedState& saved, const std::string& dir);

// The checks of a resume, before anything is cut or written (std::runtime_error naming
// the option or file): in place, the PNG frames keep the run's cadence and size; the
// checkpoint is not past the run's end; the kept stream frames read back and the series
// (and bonds) hold the rows up to the checkpoint.
void check_resume(const RunPlan& plan);

struct KeptFrameCount {
  std::int64_t kept = 0;  // the interrupted run's PNG frames kept in the folder
  std::size_t history_plotted =
      0;  // samples the renderer's theta(t) plot has before the run's frames
};

// In place: the PNG frames before the checkpoint; those missing or cut short are
// rendered again from the stream (a note on stderr, a warning for those that cannot
// be). Throws std::runtime_error when rendering them fails.
KeptFrameCount keep_frames_in_place(const RunPlan& plan, FramePipeline& pipeline,
                                    const FrameInfo& base, bool drop_frames, bool quiet);

// The theta(t) samples before the checkpoint, read back from the interrupted run's series,
// that the resumed run's first frame plots (less the first `plotted`, which frames
// rendered again have put in the plot already); a note when they are not to be had.
std::vector<std::pair<double, double>> resumed_theta_history(const RunPlan& plan,
                                                             std::size_t plotted, bool quiet);

// In place: the stream frames (and their checkpoints) kept from before the interruption
// count in the stream's totals too.
void add_kept_stream_frames(const SavedState& saved, StreamPipelineStats& stats);

}  // namespace magchain
