// The PNG frames an in-place resume keeps. The renderer of a run can lag behind its
// stream, so when the run is killed the frames up to its last checkpoint may be missing
// (or, before frames were written beside and renamed, cut short). A resume in place finds
// them and renders them again from the stream's frames, so that the folder holds every
// frame an uninterrupted run writes.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"

namespace magchain {

// Frames 0 .. kept-1 of frames_dir that are missing or do not end in a PNG's IEND chunk
// (half-written leftovers *.png.part are removed).
std::vector<std::int64_t> missing_frames(const std::string& frames_dir, std::int64_t kept);

struct KeptFrames {
  std::string stream;       // the run's run.mcs, not yet cut
  std::int64_t frame_every = 1;         // samples per PNG frame
  std::int64_t sample_every = 1, steps = 0;  // base steps per sample, and of the run
  std::int64_t kept_stream_frames = 0;  // the stream's frames up to the checkpoint
  bool renderable = true;   // false: the stream lacks what the view needs (no fluid stored)
  FrameInfo base;           // omega_c, breakup gap, lattice, box
  // (t, theta) of every sample up to the checkpoint (from series.csv; empty when unknown)
  std::vector<std::pair<double, double>> history;
};

struct RerenderResult {
  std::int64_t rendered = 0;        // frames submitted to the pipeline
  std::vector<std::int64_t> lost;   // frames whose sample the stream does not hold
  std::size_t history_fed = 0;      // samples of `history` the renderer's plot now has
};

// Submits the frames `missing` (ascending) to `pipeline`, each from the stream frame of its
// sample (found by its step), with the theta(t) history up to that sample; steps/s are not
// known (shown as --). Frame k shows sample k * frame_every, as a run without
// --drop-frames numbers them.
// Throws std::runtime_error when the pipeline stops or a stream frame does not read.
RerenderResult rerender_frames(FramePipeline& pipeline, const KeptFrames& kept,
                               const std::vector<std::int64_t>& missing);

}  // namespace magchain
