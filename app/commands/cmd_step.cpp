// `magchain step SCENARIO|CHECKPOINT|STREAM [--set k=v]...`: an interactive, scriptable session.
// Commands come one per line on standard input; each gets exactly one JSON line on
// standard output ({"ok":true,...} or {"ok":false,"error":"..."}; the session goes on
// after an error). Blank lines and lines starting with # get no reply. EOF = quit.
// The engine thread (app/pipeline/engine_session) owns the simulation; a render thread
// (app/pipeline/render_worker) owns the GL context; this thread parses and answers.
#include <fmt/core.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands/commands.hpp"
#include "app/commands/step_command.hpp"
#include "app/pipeline/engine_session.hpp"
#include "app/pipeline/render_worker.hpp"
#include "app/record/run_output.hpp"
#include "app/resume/checkpoint_file.hpp"
#include "app/resume/simulation_source.hpp"
#include "app/scenario/view_overrides.hpp"
#include "engine/io/output_file.hpp"
#include "engine/model_traits.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

using json = nlohmann::json;

std::atomic<EngineSession*> g_session{nullptr};
std::atomic<bool> g_sigint{false};
extern "C" void on_step_sigint(int) {
  g_sigint.store(true);
  if (EngineSession* s = g_session.load()) s->stop();
}

const char* const kHelp[] = {
    "step [N]            advance N base steps (default 1)",
    "run-to T            advance to the step nearest time T",
    "frame               the current state: t, step, field phase, omega, beads, chain geometry",
    "render PATH [--view fig2|fig4] [--size WxH] [--slab W] [--colormap C] [--color-max V] "
    "[--extent E] [--whole-box] [--no-overlay]   write the current state as a PNG",
    "set KEY VALUE       omega, omega_ratio (field frequency from the next step on), render.* "
    "(the default look of later renders)",
    "status              time, step, run length, omega, breakups",
    "save PATH           write a checkpoint file (magchain step PATH / run --resume PATH continue it)",
    "help                this list",
    "quit                end the session (so does end of input)",
};

json vec3(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

class StepSession {
 public:
  explicit StepSession(SimulationStart start) : scenario_(std::move(start.scenario)) {
    breakup_gap_ = breakup_threshold(*start.sim);
    particles_ = start.sim->fluid_summary() ? start.sim->fluid_summary()->particles : 0;
    origin_ = start.origin;
    end_openmp_workers_of_this_thread();
    engine_ = std::make_unique<EngineSession>(std::move(start.sim), std::move(start.progress));
  }

  EngineSession& engine() { return *engine_; }

  // Handles one line; false after quit.
  bool handle(const std::string& line, json& reply) {
    using K = StepCommand::Kind;
    const StepCommand c = parse_step_command(line);
    reply = json::object();
    if (!c.name.empty()) reply["cmd"] = c.name;
    if (c.name == "set" && !c.key.empty()) reply["key"] = c.key;
    switch (c.kind) {
      case K::Invalid:
        return fail(reply, c.error);
      case K::Step:
        return stepped(reply, engine_->call(session::Step{c.steps}));
      case K::RunTo:
        return stepped(reply, engine_->call(session::RunTo{c.number}));
      case K::Frame:
        return frame(reply);
      case K::Render:
        return render(c, reply);
      case K::SetOmega:
        return set_omega(c, reply);
      case K::SetRender:
        return set_render(c, reply);
      case K::Status:
        return status(reply);
      case K::Save:
        return save(c.path, reply);
      case K::Help:
        reply["ok"] = true;
        reply["commands"] = json::array();
        for (const char* h : kHelp) reply["commands"].push_back(h);
        return true;
      case K::Quit:
        engine_->call(session::Quit{});
        reply["ok"] = true;
        return false;
    }
    return fail(reply, "unknown command");
  }

 private:
  static bool fail(json& reply, const std::string& message) {
    reply["ok"] = false;
    reply["error"] = message;
    return true;
  }

  void put_status(json& r, const SessionStatus& s) const {
    r["t"] = s.t;
    r["step"] = s.step;
    r["field_phase"] = s.field_phase;
    r["omega"] = s.omega;
  }

  // The reply of a command that stepped.
  bool stepped(json& r, const SessionReply& s) {
    r["ok"] = s.ok;
    if (!s.ok) r["error"] = s.error;
    r["steps"] = s.steps_taken;
    if (s.interrupted) r["interrupted"] = true;
    put_status(r, s.status);
    return true;
  }

  bool frame(json& r) {
    const SessionReply s = engine_->call(session::Snapshot{});
    pending_history_.insert(pending_history_.end(), s.history.begin(), s.history.end());
    r["ok"] = true;
    put_status(r, s.status);
    r["omega_ratio"] = s.status.omega / s.status.omega_c_eq27;
    json xs = json::array(), vs = json::array();
    for (std::size_t i = 0; i < s.snapshot.beads.size(); ++i) {
      xs.push_back(vec3(s.snapshot.beads.x[i]));
      vs.push_back(vec3(s.snapshot.beads.v[i]));
    }
    r["beads"] = {{"x", xs}, {"v", vs}};
    const ChainGeometry& g = s.geometry;
    r["central_angle"] = g.central_angle;
    r["chain_lag"] = g.chain_lag;
    r["end_lag"] = g.end_lag;
    r["fragments"] = g.fragments;
    r["max_gap"] = g.max_gap;
    r["min_gap"] = g.min_gap;
    r["path"] = g.path;
    r["breakups"] = s.status.breakups;
    r["reattachments"] = s.status.reattachments;
    if (s.snapshot.fluid) r["fluid_particles"] = s.snapshot.fluid->x.size();
    return true;
  }

  // The render settings of the scenario + the session's render.* sets + these options.
  bool settings_for(const std::vector<std::string>& extra, RenderSettings& out, std::string& key,
                    std::string& error) {
    std::vector<std::string> all = render_sets_;
    all.insert(all.end(), extra.begin(), extra.end());
    try {
      out = parse_scenario(scenario_.effective, scenario_.source, all).render;
    } catch (const ScenarioError& e) {
      error.clear();
      for (auto m : e.messages()) {  // the loader names overrides "--set key": here they are options
        if (m.rfind("--set ", 0) == 0) m = m.substr(6);
        error += (error.empty() ? "" : "; ") + m;
      }
      return false;
    }
    key.clear();
    for (const auto& a : all) key += a + "\n";
    return true;
  }

  bool render(const StepCommand& c, json& r) {
    std::string error, key;
    RenderSettings settings;
    if (!settings_for(c.overrides, settings, key, error)) return fail(r, "render: " + error);
    const std::string& path = c.path;
    try {  // before rendering: a FIFO, socket, device or folder there is named, never opened
      require_regular_or_absent(path);
    } catch (const std::exception& e) {
      return fail(r, std::string("render: ") + e.what());
    }
    const SessionReply s = engine_->call(session::Snapshot{});
    pending_history_.insert(pending_history_.end(), s.history.begin(), s.history.end());
    RenderRequest q;
    q.settings = settings;
    q.settings_key = key;
    q.snapshot = s.snapshot;
    q.info.omega_c = s.status.omega_c_eq27;
    q.info.breakup_gap = breakup_gap_;
    q.info.central_angle = s.geometry.central_angle;
    q.info.fragments = s.geometry.fragments;
    const Params& p = engine_->params();
    const FluidLattice lattice = fluid_lattice(p);
    q.info.particle_spacing = lattice.spacing;
    q.info.smoothing_length = lattice.smoothing_length;
    q.info.box = lattice.box;
    q.info.implied_flow = implied_flow_of(p.fluid.model);
    q.history.swap(pending_history_);
    q.path = path;
    if (!renderer_) renderer_ = std::make_unique<RenderWorker>();
    try {
      const RenderResult res = renderer_->render(std::move(q)).get();
      r["ok"] = true;
      r["path"] = path;
      r["width"] = res.width;
      r["height"] = res.height;
      r["view"] = settings.view;
      r["render_ms"] = 1e3 * res.render_seconds;
      r["png_ms"] = 1e3 * res.write_seconds;
      put_status(r, s.status);
    } catch (const std::exception& e) {
      return fail(r, std::string("render: ") + e.what());
    }
    return true;
  }

  bool set_omega(const StepCommand& c, json& r) {
    const SessionReply s = engine_->call(session::SetOmega{c.number, c.ratio});
    if (!s.ok) return fail(r, "set " + c.key + ": " + s.error);
    r["ok"] = true;
    r["value"] = c.number;
    put_status(r, s.status);
    r["omega_ratio"] = s.status.omega / s.status.omega_c_eq27;
    return true;
  }

  bool set_render(const StepCommand& c, json& r) {
    RenderSettings settings;
    std::string error, skey;
    if (!settings_for(c.overrides, settings, skey, error))
      return fail(r, "set " + c.key + ": " + error);
    render_sets_.push_back(c.overrides.front());
    r["ok"] = true;
    r["value"] = c.value;
    return true;
  }

  bool status(json& r) {
    const SessionReply s = engine_->call(session::Status{});
    r["ok"] = true;
    r["name"] = engine_->params().name;
    r["model"] = engine_->model_name();
    r["started_from"] = origin_;
    put_status(r, s.status);
    r["omega_c_eq27"] = s.status.omega_c_eq27;
    r["omega_ratio"] = s.status.omega / s.status.omega_c_eq27;
    r["dt"] = s.status.dt;
    r["t_end"] = s.status.t_end;
    r["run_steps"] = s.status.run_steps;
    r["beads"] = engine_->params().beads.count;
    r["particles"] = particles_;
    r["breakups"] = s.status.breakups;
    r["reattachments"] = s.status.reattachments;
    r["failed"] = s.status.failed;
    r["warnings"] = warnings_json(s.status.stats);
    return true;
  }

  bool save(const std::string& path, json& r) {
    try {  // (a FIFO, socket, device or folder there is refused before the engine is asked)
      require_regular_or_absent(path);
    } catch (const std::exception& e) {
      return fail(r, std::string("save: ") + e.what());
    }
    const SessionReply s = engine_->call(session::Checkpoint{});
    if (!s.ok) return fail(r, "save: " + s.error);
    try {
      write_checkpoint_file(path, {scenario_.effective, s.checkpoint});
    } catch (const std::exception& e) {
      return fail(r, std::string("save: ") + e.what());
    }
    r["ok"] = true;
    r["path"] = path;
    std::error_code ec;
    r["bytes"] = std::filesystem::file_size(path, ec);
    r["state_bytes"] = s.checkpoint.size();
    put_status(r, s.status);
    return true;
  }

  Scenario scenario_;
  double breakup_gap_ = 0;
  std::int64_t particles_ = 0;
  std::string origin_;
  std::vector<std::string> render_sets_;
  std::vector<std::pair<double, double>> pending_history_;  // theta(t) samples not yet rendered
  std::unique_ptr<RenderWorker> renderer_;
  std::unique_ptr<EngineSession> engine_;  // last: joined first
};

}  // namespace

int cmd_step(const StepOptions& o) {
  SimulationStart start;
  try {
    start = start_simulation(o.source, o.overrides);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", m);
    return kExitBadInput;
  } catch (const ParamException& e) {
    fmt::print(stderr, "error: {}\n", param_error_message(o.source, o.overrides, e));
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }
  const Simulation& sim = *start.sim;
  if (!o.quiet)
    fmt::print(stderr, "{}: {} model, {} beads, t = {:.6g}, step {} (from the {}); one command a line, "
                       "help lists them\n",
               sim.params().name, sim.model_name(), sim.params().beads.count, sim.state().t,
               sim.state().step, start.origin);
  StepSession session(std::move(start));
  g_sigint = false;
  g_session = &session.engine();
  struct sigaction sa {}, previous {};
  sa.sa_handler = on_step_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: Ctrl-C while waiting for input ends the session
  sigaction(SIGINT, &sa, &previous);
  std::string line;
  int code = kExitOk;
  for (;;) {
    if (!std::getline(std::cin, line)) {
      if (g_sigint.load()) code = kExitInterrupted;
      break;
    }
    g_sigint = false;
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    json reply;
    const bool go = session.handle(line, reply);
    // Invalid UTF-8 in the command (echoed in the reply) becomes U+FFFD instead of an
    // exception: the session goes on.
    std::cout << reply.dump(-1, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
    if (!go) break;
  }
  sigaction(SIGINT, &previous, nullptr);
  g_session = nullptr;
  return code;
}

}  // namespace magchain
