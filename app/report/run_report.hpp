// What `magchain run` prints: the lines on stderr before it starts (the model, the
// chain, the time step), and its last lines on stdout (steps and speed, the outcome
// against Eq. 20 and Eq. 27, the outputs, the stream's and the frames' figures), the
// errors that decide its exit code, and the movie made at its end.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "app/record/run_recorder.hpp"
#include "engine/chain_run.hpp"

namespace magchain {

struct RunPlan;

// The first lines (nothing when quiet).
void print_run_heading(const RunPlan& plan, bool quiet);

// The failure that ends the run, printed on stderr, as its exit code: the run's own, the
// stream writer's, the renderer's, or the interruption (kExitOk when none).
int run_exit_code(const ChainRunResult& result, const RecordEnd& end, bool interrupted,
                  const std::string& dir);

// The last lines: steps and speed, the outcome, the outputs, the stream's figures.
void print_run_outcome(const RunPlan& plan, const ChainRunResult& result,
                       const nlohmann::json& summary, const RecordEnd& end, double wall_seconds);

// The frames' figures and, with render.movie, the movie (not after a failed run); returns
// the exit code, kExitFailure when the movie fails.
int report_frames_and_movie(const RunPlan& plan, const RecordEnd& end, const std::string& ffmpeg,
                            int code);

}  // namespace magchain
