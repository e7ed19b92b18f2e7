#include "app/run/run_plan.hpp"

#include <filesystem>
#include <limits>
#include <stdexcept>

#include "app/resume/in_place_resume.hpp"
#include "app/resume/run_resume.hpp"
#include "app/scenario/view_overrides.hpp"
#include "engine/io/run_stream_header.hpp"

namespace magchain {

namespace {

// The scenario and the simulation: a new run of the scenario, or a resumed one.
void start(const RunOptions& o, RunPlan& plan) {
  std::vector<std::string> overrides = o.overrides;
  for (auto& r : render_overrides(o)) overrides.push_back(std::move(r));
  if (o.resume.empty()) {
    plan.sc = load_scenario(resolve_scenario_path(o.scenario), overrides);
    plan.sim = make_simulation(plan.sc.params);
    return;
  }
  if (!o.scenario.empty())
    throw std::runtime_error("--resume " + o.resume +
                             ": give the saved state or a scenario, not both");
  if (!std::filesystem::is_regular_file(o.resume))
    throw std::runtime_error("--resume " + o.resume + ": no such file (or not a regular file)");
  if (!is_saved_state(o.resume))
    throw std::runtime_error("--resume " + o.resume + ": not a state stream nor a checkpoint file");
  SimulationStart s = start_simulation(o.resume, overrides);
  plan.sc = std::move(s.scenario);
  plan.sim = std::move(s.sim);
  plan.progress = std::move(s.progress);
  plan.saved = std::move(s.saved);
}

}  // namespace

std::vector<std::string> render_overrides(const RunOptions& o) {
  std::vector<std::string> v = view_overrides(o);
  if (o.frame_every != std::numeric_limits<int>::min())
    v.push_back("render.frame_every=" + std::to_string(o.frame_every));
  if (o.frames) v.push_back("render.frames=true");
  if (o.movie) v.push_back("render.movie=true");
  if (o.no_frames) {
    v.push_back("render.frames=false");
    v.push_back("render.movie=false");
  }
  return v;
}

void plan_run(const RunOptions& o, RunPlan& plan) {
  start(o, plan);
  Scenario& sc = plan.sc;
  if (sc.render.movie) sc.render.frames = true;
  const std::string stream_dir = plan.saved ? resumed_stream_folder(*plan.saved) : "";
  const bool from_stream = !stream_dir.empty();
  if (from_stream) plan.history_csv = stream_dir + "/series.csv";
  if (!o.out.empty())
    plan.dir = o.out;
  else if (from_stream)
    plan.dir = stream_dir;
  else
    plan.dir = "out/" + sc.params.name;
  const std::string& dir = plan.dir;
  plan.lock = prepare_output(dir, !o.out.empty() ? "--out " + dir
                                  : from_stream
                                      ? "the stream's folder " + dir + " (--out gives another)"
                                      : "the output folder " + dir +
                                            " (out/ and the scenario's name; --out gives another)");
  if (plan.saved) {
    plan.in_place = from_stream && resumes_in_place(*plan.saved, dir);
    check_resume(plan);
  }
  if (sc.render.frames)
    prepare_folder("render.frames: " + dir + "/frames", dir + "/frames", ": a file is in the way");
  if (sc.params.output.stream)
    plan.stream_header =
        plan.in_place ? plan.saved->header : stream::run_stream_header(*plan.sim, sc.effective);
  plan.resumed_at_step = plan.sim->state().step;
  plan.samples_done = plan.saved ? samples_through(plan.sim->setup(), plan.resumed_at_step) : 0;
}

}  // namespace magchain
