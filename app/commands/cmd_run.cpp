// `magchain run SCENARIO [--out DIR] [--set k=v]...` and `magchain run --resume SAVED`:
// the plan (app/run/run_plan), the recorder (app/record/run_recorder) fed by the engine
// thread (app/pipeline/engine_session), and the report (app/report/run_report).
#include <fmt/core.h>

#include <algorithm>
#include <utility>

#include "app/commands/commands.hpp"
#include "app/pipeline/engine_session.hpp"
#include "app/record/run_output.hpp"
#include "app/record/run_recorder.hpp"
#include "app/report/run_report.hpp"
#include "app/run/interrupt.hpp"
#include "app/run/run_plan.hpp"
#include "app/scenario/view_overrides.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

// The plan, or the exit code of bad input (its messages printed).
int plan_or_exit(const RunOptions& o, RunPlan& plan) {
  try {
    plan_run(o, plan);
    return kExitOk;
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages())
      fmt::print(stderr, "error: {}\n", name_view_option(m, o, o.overrides));
  } catch (const ParamException& e) {
    fmt::print(stderr, "error: {}\n", param_error_message(plan.sc.source, o.overrides, e));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
  }
  return kExitBadInput;
}

// Runs the engine thread to the run's end (or a stop), the recorder taking every sample;
// then the summary and the last lines. Throws std::runtime_error when an output fails.
int record_run(RunPlan& plan, RunRecorder& recorder) {
  recorder.open_series();
  const std::int64_t total_steps = plan.sim->setup().steps;
  SessionReply reply;
  {
    // The engine thread owns the simulation until the run ends; this thread waits for it.
    end_openmp_workers_of_this_thread();
    EngineSession engine(
        std::move(plan.sim), std::move(plan.progress),
        [&recorder](const Simulation& sim, const ChainSample& sample, const ChainProgress& chain) {
          return recorder.on_sample(sim, sample, chain);
        });
    reply =
        engine.call(session::Step{std::max<std::int64_t>(0, total_steps - plan.resumed_at_step)});
    EngineSession::End end = engine.finish();
    plan.sim = std::move(end.sim);
    plan.progress = std::move(end.progress);
  }
  if (!reply.ok && reply.failure.empty())
    throw std::runtime_error(reply.error);  // e.g. a write failed
  const ChainRunResult r = chain_run_result(*plan.sim, ChainRunOptions{}, plan.progress,
                                            plan.sim->state().step >= total_steps, reply.failure);
  recorder.finish_series();
  const double wall = recorder.wall_seconds();
  const bool interrupted = RunInterrupt::requested() && !r.completed;
  auto summary = run_summary(*plan.sim, r, wall, interrupted);
  if (plan.saved)
    summary["resumed"] = {
        {"from", plan.saved->path}, {"at_step", plan.resumed_at_step}, {"in_place", plan.in_place}};
  const RecordEnd end = recorder.close(summary);
  // (Paths that are not UTF-8 are stored with U+FFFD rather than failing the run here.)
  write_file_atomically(
      plan.dir + "/summary.json",
      summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  const int code = run_exit_code(r, end, interrupted, plan.dir);
  print_run_outcome(plan, r, summary, end, wall);
  recorder.trim_frames(end, r.completed);
  return report_frames_and_movie(plan, end, recorder.ffmpeg(), code);
}

}  // namespace

int cmd_run(const RunOptions& o) {
  RunPlan plan;
  if (const int code = plan_or_exit(o, plan); code != kExitOk) return code;
  print_run_heading(plan, o.quiet);
  RunRecorder recorder(
      plan, RecorderOptions{o.quiet, o.drop_frames, o.checkpoint, &RunInterrupt::requested});
  if (const int code = recorder.open_frames(); code != kExitOk) return code;
  if (const int code = recorder.open_stream(); code != kExitOk) return code;
  RunInterrupt signals;
  int code = kExitOk;
  try {
    code = record_run(plan, recorder);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    code = kExitFailure;
  }
  return RunInterrupt::exit_code(code);
}

}  // namespace magchain
