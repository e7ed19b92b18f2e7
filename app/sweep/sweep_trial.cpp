#include "app/sweep/sweep_trial.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "app/resume/checkpoint_file.hpp"
#include "engine/chain_run.hpp"
#include "engine/checkpoint.hpp"
#include "engine/critical_frequency.hpp"
#include "engine/simulation.hpp"

namespace magchain {

namespace {
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
}  // namespace

std::string trial_checkpoint_path(const std::string& dir, int N, double ratio) {
  return (std::filesystem::path(dir) / fmt::format("trial_N{}_{:a}.ckpt", N, ratio)).string();
}

std::string trial_checkpoint_identity(int N, double ratio) {
  return fmt::format("# magchain sweep trial: N = {}, omega/w_c(Eq. 27) = {:a}\n", N, ratio);
}

TrialOutcome run_trial(const Params& base, int N, double ratio, double rotations,
                       const TrialCheckpoints& ck) {
  TrialOutcome t;
  t.N = N;
  t.ratio = ratio;
  const auto start = std::chrono::steady_clock::now();
  const std::string path = ck.dir.empty() ? std::string() : trial_checkpoint_path(ck.dir, N, ratio);
  const std::string identity = trial_checkpoint_identity(N, ratio);
  try {
    const Params p = trial_params(base, N, ratio, rotations);
    auto sim = make_simulation(p);
    ChainProgress progress;
    if (!path.empty() && std::filesystem::exists(path)) {
      try {
        const CheckpointFile f = read_checkpoint_file(path);
        if (f.scenario != identity) throw std::runtime_error("the checkpoint is of another trial");
        restore_checkpoint(*sim, f.blob.data(), f.blob.size(), &progress);
        t.resumed_at = sim->state().t;
      } catch (const std::exception&) {
        // Unreadable (cut before its rename could not happen; another build): start over.
        sim = make_simulation(p);
        progress = ChainProgress{};
      }
    }
    ChainRunOptions opt;
    opt.stop_at_breakup = true;
    auto last = std::chrono::steady_clock::now();
    SampleCallback save;
    if (!path.empty() && ck.every_s > 0)
      save = [&](const Simulation& s, const ChainSample&) {
        const auto now = std::chrono::steady_clock::now();
        // Not at a breakup: run_chain ends there, and a resumed run would step past it.
        if (std::chrono::duration<double>(now - last).count() >= ck.every_s &&
            !progress.tracker.broke()) {
          write_checkpoint_file(path, {identity, save_checkpoint(s, progress)});
          last = now;
        }
        return true;
      };
    const ChainRunResult r = run_chain(*sim, opt, save, &progress);
    if (!r.error.empty()) {
      t.failed = true;
      t.error = r.error;
    }
    t.broke = r.broke;
    t.summary = {
        {"steps", r.steps},
        {"t", r.t},
        {"breakup_time", finite_or_null(r.first_breakup_time)},
        {"breakup_bond", r.broke ? nlohmann::json(r.first_breakup_bond) : nlohmann::json()},
        {"steady_phase_lag", finite_or_null(r.steady_phase_lag)},
        {"threshold", r.threshold}};
    if (t.resumed_at >= 0) t.summary["resumed_at_t"] = t.resumed_at;
    if (!path.empty()) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } catch (const std::exception& e) {
    t.failed = true;
    t.error = e.what();
  }
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

nlohmann::json to_json(const TrialOutcome& t) {
  nlohmann::json j = {{"N", t.N},           {"ratio", t.ratio}, {"broke", t.broke},
                      {"wall_s", t.wall_s}, {"rank", t.rank},   {"summary", t.summary}};
  if (t.failed) j["error"] = t.error;
  return j;
}

TrialOutcome trial_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("not a JSON object");
  auto need = [&](const char* key, bool ok) {
    if (!j.contains(key)) throw std::runtime_error(std::string("no \"") + key + "\"");
    if (!ok) throw std::runtime_error(std::string("\"") + key + "\" has the wrong type");
  };
  need("N", j.contains("N") && j["N"].is_number_integer());
  need("ratio", j.contains("ratio") && j["ratio"].is_number());
  need("broke", j.contains("broke") && j["broke"].is_boolean());
  TrialOutcome t;
  t.N = j["N"].get<int>();
  t.ratio = j["ratio"].get<double>();
  t.broke = j["broke"].get<bool>();
  if (j.contains("wall_s") && j["wall_s"].is_number()) t.wall_s = j["wall_s"].get<double>();
  if (j.contains("rank") && j["rank"].is_number_integer()) t.rank = j["rank"].get<int>();
  if (j.contains("summary")) t.summary = j["summary"];
  if (j.contains("error")) {
    if (!j["error"].is_string()) throw std::runtime_error("\"error\" has the wrong type");
    t.failed = true;
    t.error = j["error"].get<std::string>();
  }
  if (!(t.ratio > 0) || !std::isfinite(t.ratio))
    throw std::runtime_error("\"ratio\" is not a positive number");
  return t;
}

}  // namespace magchain
