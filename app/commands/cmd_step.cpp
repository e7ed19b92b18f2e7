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

#include "app/resume/checkpoint_file.hpp"
#include "app/commands/commands.hpp"
#include "app/pipeline/engine_session.hpp"
#include "app/pipeline/render_worker.hpp"
#include "app/record/run_output.hpp"
#include "app/resume/simulation_source.hpp"
#include "app/scenario/view_overrides.hpp"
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

// Splits a line into words; "double quotes" keep spaces, \" and \\ escape.
std::vector<std::string> words_of(const std::string& line, std::string& error) {
  std::vector<std::string> out;
  std::string cur;
  bool in_word = false, quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '\\' && i + 1 < line.size()) cur += line[++i];
      else if (c == '"') quoted = false;
      else cur += c;
    } else if (c == '"') {
      quoted = in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      if (in_word) out.push_back(cur);
      cur.clear();
      in_word = false;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (quoted) error = "unterminated quote";
  if (in_word) out.push_back(cur);
  return out;
}

bool parse_int(const std::string& s, std::int64_t& v) {
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    return used == s.size();
  } catch (...) {
    return false;
  }
}
bool parse_real(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (...) {
    return false;
  }
}

json vec3(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

class StepSession {
 public:
  explicit StepSession(SimulationStart start) : scenario_(std::move(start.scenario)) {
    breakup_gap_ = breakup_threshold(*start.sim);
    particles_ = start.sim->fluid_summary() ? start.sim->fluid_summary()->particles : 0;
    origin_ = start.origin;
    engine_ = std::make_unique<EngineSession>(std::move(start.sim), std::move(start.progress));
  }

  EngineSession& engine() { return *engine_; }

  // Handles one line; false after quit.
  bool handle(const std::string& line, json& reply) {
    std::string err;
    const auto w = words_of(line, err);
    reply = json::object();
    if (!w.empty()) reply["cmd"] = w[0];
    if (!err.empty()) return fail(reply, err);
    const std::string& c = w[0];
    if (c == "step") return step(w, reply);
    if (c == "run-to") return run_to(w, reply);
    if (c == "frame") return frame(w, reply);
    if (c == "render") return render(w, reply);
    if (c == "set") return set(w, reply);
    if (c == "status") return status(w, reply);
    if (c == "save") return save(w, reply);
    if (c == "help") {
      reply["ok"] = true;
      reply["commands"] = json::array();
      for (const char* h : kHelp) reply["commands"].push_back(h);
      return true;
    }
    if (c == "quit" || c == "exit") {
      if (w.size() > 1) return fail(reply, c + ": takes no argument");
      engine_->call(session::Quit{});
      reply["ok"] = true;
      return false;
    }
    return fail(reply, "unknown command \"" + c + "\" (help lists the commands)");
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

  bool step(const std::vector<std::string>& w, json& r) {
    std::int64_t n = 1;
    if (w.size() > 2) return fail(r, "step: expected at most one argument, the number of steps");
    if (w.size() == 2 && (!parse_int(w[1], n) || n < 0))
      return fail(r, "step: \"" + w[1] + "\" is not a number of steps (an integer >= 0)");
    return stepped(r, engine_->call(session::Step{n}));
  }

  bool run_to(const std::vector<std::string>& w, json& r) {
    double t = 0;
    if (w.size() != 2) return fail(r, "run-to: expected one argument, the time T");
    if (!parse_real(w[1], t)) return fail(r, "run-to: \"" + w[1] + "\" is not a time");
    return stepped(r, engine_->call(session::RunTo{t}));
  }

  bool frame(const std::vector<std::string>& w, json& r) {
    if (w.size() > 1) return fail(r, "frame: takes no argument");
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

  // Render options of one `render` command, as render.* overrides.
  bool render_overrides(const std::vector<std::string>& w, std::size_t from, std::vector<std::string>& out,
                        std::string& error) {
    for (std::size_t i = from; i < w.size(); ++i) {
      const std::string& o = w[i];
      auto value = [&](std::string& v) {
        if (i + 1 >= w.size()) {
          error = "render: " + o + " needs a value";
          return false;
        }
        v = w[++i];
        return true;
      };
      std::string v;
      if (o == "--whole-box") out.push_back("render.whole_box=true");
      else if (o == "--no-overlay") out.push_back("render.overlay.enabled=false");
      else if (o == "--view" || o == "--colormap") {
        if (!value(v)) return false;
        out.push_back("render." + o.substr(2) + "=" + toml_string(v));
      } else if (o == "--slab" || o == "--extent") {
        if (!value(v)) return false;
        out.push_back("render." + o.substr(2) + "=" + v);
      } else if (o == "--color-max") {
        if (!value(v)) return false;
        out.push_back("render.color_max=" + v);
      } else if (o == "--size") {
        if (!value(v)) return false;
        const auto x = v.find_first_of("xX");
        std::int64_t a = 0, b = 0;
        if (x == std::string::npos || !parse_int(v.substr(0, x), a) || !parse_int(v.substr(x + 1), b)) {
          error = "render: --size " + v + ": expected WxH, e.g. 640x360";
          return false;
        }
        out.push_back("render.width=" + std::to_string(a));
        out.push_back("render.height=" + std::to_string(b));
      } else {
        error = "render: unknown option \"" + o + "\" (--view, --size, --slab, --colormap, --color-max, --extent, "
                "--whole-box, --no-overlay)";
        return false;
      }
    }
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

  bool render(const std::vector<std::string>& w, json& r) {
    if (w.size() < 2) return fail(r, "render: expected a PNG path");
    std::vector<std::string> opts;
    std::string error, key;
    if (!render_overrides(w, 2, opts, error)) return fail(r, error);
    RenderSettings settings;
    if (!settings_for(opts, settings, key, error)) return fail(r, "render: " + error);
    const std::string path = w[1];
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

  bool set(const std::vector<std::string>& w, json& r) {
    if (w.size() != 3) return fail(r, "set: expected KEY VALUE");
    std::string key = w[1];
    r["key"] = key;
    if (key.rfind("field.", 0) == 0) key = key.substr(6);
    if (key == "omega" || key == "omega_ratio") {
      double v = 0;
      if (!parse_real(w[2], v)) return fail(r, "set " + w[1] + ": \"" + w[2] + "\" is not a number");
      const SessionReply s = engine_->call(session::SetOmega{v, key == "omega_ratio"});
      if (!s.ok) return fail(r, "set " + w[1] + ": " + s.error);
      r["ok"] = true;
      r["value"] = v;
      put_status(r, s.status);
      r["omega_ratio"] = s.status.omega / s.status.omega_c_eq27;
      return true;
    }
    if (w[1].rfind("render.", 0) == 0) {
      if (!find_render_key(w[1])) return fail(r, "set: unknown key \"" + w[1] + "\" (magchain keys lists them)");
      RenderSettings settings;
      std::string error, skey;
      const std::string kv = w[1] + "=" + w[2];
      if (!settings_for({kv}, settings, skey, error)) return fail(r, "set " + w[1] + ": " + error);
      render_sets_.push_back(kv);
      r["ok"] = true;
      r["value"] = w[2];
      return true;
    }
    if (find_param(w[1]))
      return fail(r, "set: " + w[1] + " cannot be changed during a session (settable: omega, omega_ratio, render.*)");
    return fail(r, "set: unknown key \"" + w[1] + "\" (settable: omega, omega_ratio, render.*)");
  }

  bool status(const std::vector<std::string>& w, json& r) {
    if (w.size() > 1) return fail(r, "status: takes no argument");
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

  bool save(const std::vector<std::string>& w, json& r) {
    if (w.size() != 2) return fail(r, "save: expected a path");
    const SessionReply s = engine_->call(session::Checkpoint{});
    if (!s.ok) return fail(r, "save: " + s.error);
    try {
      write_checkpoint_file(w[1], {scenario_.effective, s.checkpoint});
    } catch (const std::exception& e) {
      return fail(r, std::string("save: ") + e.what());
    }
    r["ok"] = true;
    r["path"] = w[1];
    std::error_code ec;
    r["bytes"] = std::filesystem::file_size(w[1], ec);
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
