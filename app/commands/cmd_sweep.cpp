// `magchain sweep SCENARIO --n 4..11 [--points K] [--out DIR | --resume DIR] [--csv]`: the
// simulated critical frequency w_c(N) by a k-section on omega (engine/critical_frequency.hpp;
// bisection with the default --points 1). All bead counts are searched at once; their
// trials run on worker threads (--threads per process) and, under mpirun, on every rank
// (app/sweep_mpi.hpp). The table depends on neither the threads nor the ranks.
// --out DIR records every trial as it ends (app/sweep_record.hpp); --resume DIR continues
// such a sweep, with any number of ranks, skipping the trials recorded.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/report/frequency_charts.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "app/sweep/sweep_mpi.hpp"
#include "app/sweep/sweep_record.hpp"
#include "app/sweep/sweep_runner.hpp"
#include "engine/critical_frequency.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/model_traits.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

namespace magchain {

namespace {
namespace fs = std::filesystem;

bool parse_range(const std::string& text, int& lo, int& hi) {
  try {
    const auto dots = text.find("..");
    std::size_t used = 0;
    if (dots == std::string::npos) {
      lo = hi = std::stoi(text, &used);
      return used == text.size();
    }
    lo = std::stoi(text.substr(0, dots), &used);
    if (used != dots) return false;
    const std::string rest = text.substr(dots + 2);
    hi = std::stoi(rest, &used);
    return used == rest.size();
  } catch (const std::exception&) {
    return false;
  }
}

nlohmann::json param_json(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> nlohmann::json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3s>) {
          nlohmann::json a = nlohmann::json::array();
          for (const auto& p : x) a.push_back({p.x(), p.y(), p.z()});
          return a;
        } else {
          return x;
        }
      },
      v);
}

// Every scenario key at the value the sweep uses.
nlohmann::json params_json(const Params& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& spec : param_schema()) j[spec.key] = param_json(spec.get(p));
  return j;
}

bool given(const SweepOptions& o, const std::string& name) {
  return std::find(o.given.begin(), o.given.end(), name) != o.given.end();
}

// What one invocation sweeps, as recorded in DIR/sweep.json.
struct Plan {
  std::string scenario;  // as resolved (a path)
  std::vector<std::string> overrides;
  std::string n_range;
  CriticalSweepOptions search;  // the bracket, tolerance, rotations and points per round
};

nlohmann::json sweep_json(const Plan& p) {
  return {{"n", p.n_range},
          {"points", p.search.points},
          {"lo", p.search.lo},
          {"hi", p.search.hi},
          {"tol", p.search.tolerance},
          {"rotations", p.search.rotations},
          {"max-expansions", p.search.max_expansions}};
}

// The plan's sweep parameters from a sweep_json() object, but those `keep` names (the
// command line's, on a resume). Throws nlohmann::json::exception when one is missing.
void read_sweep_json(const nlohmann::json& s, Plan& p,
                     const std::function<bool(const std::string&)>& keep = {}) {
  auto take = [&](const char* key, auto& field) {
    if (!keep || !keep(key)) field = s.at(key).get<std::decay_t<decltype(field)>>();
  };
  take("n", p.n_range);
  take("points", p.search.points);
  take("lo", p.search.lo);
  take("hi", p.search.hi);
  take("tol", p.search.tolerance);
  take("rotations", p.search.rotations);
}

struct Refusal {
  int code = kExitBadInput;
  std::vector<std::string> messages;
};

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string full_table(const std::vector<CriticalSweepResult>& results) {
  std::string csv = "N,wc_sim,wc_eq27,ratio_lo,ratio_hi,trials,rounds,error\n";
  for (const auto& r : results)
    csv += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{}\n", r.N, r.omega_c_sim,
                       r.omega_c_eq27, r.lo, r.hi, r.trials, r.rounds,
                       r.error.empty() ? "" : "\"" + r.error + "\"");
  return csv;
}
// --resume: the record's parameters where the command line is silent. Returns why the
// sweep cannot start, or "".
std::string plan_from_record(const SweepOptions& o, Plan& plan,
                             std::unique_ptr<SweepRecord>& record, nlohmann::json& recorded_header,
                             std::vector<std::string>& notes) {
  std::string refusal;
  try {
    record = std::make_unique<SweepRecord>(SweepRecord::open(o.resume));
    recorded_header = record->header();
    notes = record->notes();
    const auto& s = recorded_header["sweep"];
    try {
      if (o.scenario.empty()) {
        plan.scenario = recorded_header.at("scenario").get<std::string>();
        // --set given now applies on top (and is refused below when it changes a key).
        plan.overrides = recorded_header.at("overrides").get<std::vector<std::string>>();
        plan.overrides.insert(plan.overrides.end(), o.overrides.begin(), o.overrides.end());
      }
      read_sweep_json(s, plan, [&](const std::string& key) { return given(o, key); });
    } catch (const nlohmann::json::exception& e) {
      throw SweepRecordError(fmt::format("{}: not a magchain sweep record ({})",
                                         record->header_path().string(), e.what()));
    }
  } catch (const SweepRecordError& e) {
    refusal = e.what();
  }
  return refusal;
}

// Rank 0's plan (and refusal, and record folder) to every rank.
void share_plan(MpiSweep& mpi, Plan& plan, std::string& refusal, std::string& record_dir) {
  const nlohmann::json shared = {{"refusal", refusal},
                                 {"scenario", plan.scenario},
                                 {"record", record_dir},
                                 {"overrides", plan.overrides},
                                 {"sweep", sweep_json(plan)}};
  const auto j = nlohmann::json::parse(mpi.broadcast(shared.dump()));
  refusal = j["refusal"].get<std::string>();
  record_dir = j["record"].get<std::string>();
  plan.scenario = j["scenario"].get<std::string>();
  plan.overrides = j["overrides"].get<std::vector<std::string>>();
  read_sweep_json(j["sweep"], plan);
}

// The bead counts, the bracket, the chart request and the scenario, checked on every rank.
std::vector<std::string> load_and_check(const SweepOptions& o, const Plan& plan, Scenario& sc,
                                        int& n_lo, int& n_hi) {
  std::vector<std::string> problems;
  if (!parse_range(plan.n_range, n_lo, n_hi) || n_lo < 2 || n_hi < n_lo || n_hi > 1000)
    problems.push_back(fmt::format("--n {}: expected A..B with 2 <= A <= B <= 1000", plan.n_range));
  else if (!(plan.search.lo < plan.search.hi))
    problems.push_back(
        fmt::format("--lo {} must be below --hi {}", plan.search.lo, plan.search.hi));
  else if (!o.plot.empty() && !chart_request_problem(o.plot, o.plot_size).empty())
    problems.push_back(chart_request_problem(o.plot, o.plot_size));
  else
    try {
      sc = load_scenario(resolve_scenario_path(plan.scenario), plan.overrides);
      Params probe = sc.params;
      probe.beads.count = n_lo;
      probe.field.omega_is_ratio = true;
      probe.field.omega_ratio = 1;
      resolve_run(probe);
      probe.beads.count = n_hi;  // the largest trial: refused now if it cannot fit in memory
      check_memory(probe);
    } catch (const ScenarioError& e) {
      problems = e.messages();
    } catch (const std::exception& e) {
      problems.push_back(
          fmt::format("{}: {}", sc.source.empty() ? plan.scenario : sc.source, e.what()));
    }
  return problems;
}

// A trial's report on stderr as it ends (stdout keeps only the table or the CSV); the
// record gets it before the report.
SweepProgress trial_reporter(SweepRecord* record, int ranks, long kill_after,
                             std::chrono::steady_clock::time_point start) {
  SweepProgress progress;
  progress.on_trial = [record, ranks, kill_after, start, appended = std::make_shared<long>(0)](
                          const TrialOutcome& t, int trial, bool was_recorded) {
    if (!was_recorded && record != nullptr) {
      record->append(t);
      if (kill_after > 0 && ++*appended >= kill_after) std::raise(SIGKILL);
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string from =
        t.resumed_at >= 0
            ? fmt::format(", continued from its checkpoint at t = {:.6g}", t.resumed_at)
            : "";
    const std::string where = was_recorded ? "recorded"
                              : ranks > 1  ? fmt::format("{:.1f} s, rank {}{}", s, t.rank, from)
                                           : fmt::format("{:.1f} s{}", s, from);
    const std::string which = fmt::format("trial {}", trial);
    if (t.failed)
      fmt::print(stderr, "sweep: N = {}, {}: omega/w_c(Eq. 27) = {:.6f} failed ({}): {}\n", t.N,
                 which, t.ratio, where, t.error);
    else
      fmt::print(stderr, "sweep: N = {}, {}: omega/w_c(Eq. 27) = {:.6f} {} ({})\n", t.N, which,
                 t.ratio, t.broke ? "breaks" : "follows", where);
    std::fflush(stderr);
  };
  return progress;
}

// The table (or CSV) on stdout, the failures, the record's table and the chart.
int report_results(const SweepOptions& o, const Params& params,
                   const std::vector<CriticalSweepResult>& results, SweepRecord* record) {
  int failures = 0;
  if (o.csv)
    fmt::print("N,wc_sim,wc_eq27,ratio,ratio_lo,ratio_hi,trials\n");
  else
    fmt::print("{:>4} {:>12} {:>12} {:>8} {:>17} {:>6}\n", "N", "wc_sim", "wc_eq27", "ratio",
               "bracket", "trials");
  for (const auto& r : results) {
    if (!r.error.empty()) {
      ++failures;
      fmt::print(stderr, "error: N = {}: {}\n", r.N, r.error);
    }
    const double ratio = r.omega_c_sim / r.omega_c_eq27;
    if (o.csv)
      fmt::print("{},{:.8g},{:.8g},{:.6f},{:.6f},{:.6f},{}\n", r.N, r.omega_c_sim, r.omega_c_eq27,
                 ratio, r.lo, r.hi, r.trials);
    else
      fmt::print("{:>4} {:>12.5e} {:>12.5e} {:>8.4f}  [{:.4f}, {:.4f}] {:>6}\n", r.N, r.omega_c_sim,
                 r.omega_c_eq27, ratio, r.lo, r.hi, r.trials);
  }
  if (failures)
    fmt::print(
        stderr,
        "error: {} of {} bead counts have no critical frequency (above); the other searches "
        "went on{}\n",
        failures, results.size(),
        record
            ? fmt::format("; every finished trial is in {}",
                          (fs::path(o.resume.empty() ? o.out : o.resume) / "trials.jsonl").string())
            : "");
  if (record) {
    try {
      record->write_table(full_table(results));
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kExitFailure;
    }
  }
  if (!o.plot.empty()) {
    const std::string subtitle = fmt::format("{}, {} model", params.name, params.fluid.model);
    std::fflush(stdout);  // the table first
    try {
      write_chart(sweep_chart(results, subtitle), o.plot_size, o.plot);
      fmt::print(stderr, "plot: {} ({})\n", o.plot, o.plot_size);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --plot {}: {}\n", o.plot, e.what());
      return kExitFailure;
    }
  }
  return failures ? kExitFailure : kExitOk;
}

Plan plan_from_options(const SweepOptions& o) {
  Plan plan;
  plan.scenario = o.scenario;
  plan.overrides = o.overrides;
  plan.n_range = o.n_range;
  plan.search.points = o.points;
  plan.search.lo = o.lo;
  plan.search.hi = o.hi;
  plan.search.tolerance = o.tolerance;
  plan.search.rotations = o.rotations;
  return plan;
}

// A rank other than 0: says how many trial slots it has (or that it cannot run), waits for
// the coordinator's go, then serves trials until it is stopped.
int serve_as_worker(MpiSweep& mpi, const std::vector<std::string>& problems, int threads,
                    const Params& params, double rotations, const TrialCheckpoints& checkpoints) {
  mpi.gather(problems.empty() ? threads : -1);
  const std::string go = mpi.broadcast("");
  if (!problems.empty()) {
    for (const auto& m : problems) fmt::print(stderr, "error: rank {}: {}\n", mpi.rank(), m);
    return kExitBadInput;
  }
  if (go != "go") return kExitBadInput;
  LocalTrialPool local(params, rotations, threads, mpi.rank(), checkpoints);
  mpi.serve(local);
  return kExitOk;
}

// Rank 0: a resumed sweep's record must hold the same parameters; --out creates one.
void check_or_create_record(const SweepOptions& o, const Plan& plan, const Params& params,
                            const nlohmann::json& recorded_header,
                            std::unique_ptr<SweepRecord>& record,
                            std::vector<std::string>& problems) {
  const nlohmann::json header = {
      {"format", kSweepFormat},
      {"version", kSweepFormatVersion},
      {"scenario", fs::absolute(resolve_scenario_path(plan.scenario)).string()},
      {"overrides", plan.overrides},
      {"sweep", sweep_json(plan)},
      {"params", params_json(params)}};
  if (record) {
    const std::string d =
        header_difference(header, recorded_header, record->header_path().string());
    if (!d.empty())
      problems.push_back("--resume " + o.resume + ": " + d +
                         "; a resumed sweep keeps its parameters");
  } else if (!o.out.empty()) {
    try {
      record = std::make_unique<SweepRecord>(SweepRecord::create(o.out, header));
    } catch (const SweepRecordError& e) {
      problems.push_back(e.what());
    }
  }
}

// per_trial: the OpenMP threads of a trial (0: the model has none).
void warn_if_oversubscribed(int threads, int on_node, int per_trial) {
  const int total = threads * on_node * std::max(1, per_trial);
  if (total <= cores()) return;
  fmt::print(
      stderr,
      "warning: --threads {} x {} rank{} on this node{} = {} threads, above the {} cores: trials "
      "will run slower than they could (the results are the same)\n",
      threads, on_node, on_node == 1 ? "" : "s",
      per_trial > 0 ? fmt::format(" x {} OpenMP threads per trial (fluid.threads)", per_trial) : "",
      total, cores());
}

void print_heading(const Plan& plan, const Scenario& sc, const std::vector<int>& slots, int ranks,
                   int threads) {
  int total_slots = 0;
  for (int s : slots) total_slots += s;
  fmt::print(
      "Sweep of {}: {} on omega/w_c(Eq. 27) from [{}, {}] to a relative width of {}; a trial "
      "breaks when a bond gap reaches {} x the equilibrium gap within {} field rotations from "
      "the straight chain; {} trial slot{} ({} rank{} x {} threads)\n",
      sc.source,
      plan.search.points == 1 ? "bisection" : fmt::format("{}-section", plan.search.points + 1),
      plan.search.lo, plan.search.hi, plan.search.tolerance, sc.params.diagnostics.breakup_factor,
      plan.search.rotations, total_slots, total_slots == 1 ? "" : "s", ranks, ranks == 1 ? "" : "s",
      threads);
  std::fflush(stdout);
}

// The folder (none: nothing to make); false, with the message printed, when it cannot be made.
bool make_folder(const std::string& dir) {
  if (dir.empty()) return true;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!ec) return true;
  fmt::print(stderr, "error: {}: cannot create the folder: {}\n", dir, ec.message());
  return false;
}

// Rank 0: the trial slots of every rank (a rank that cannot run sends -1).
std::vector<int> gather_slots(MpiSweep* mpi, int threads, std::vector<std::string>& problems) {
  std::vector<int> slots =
      mpi ? mpi->gather(problems.empty() ? threads : -1) : std::vector<int>{threads};
  if (problems.empty())
    for (std::size_t r = 1; r < slots.size(); ++r)
      if (slots[r] < 0)
        problems.push_back(fmt::format("rank {} cannot run this sweep (its message above)", r));
  return slots;
}

// Threads of this rank: one trial each. Alone, as many as the trials a round offers (one
// per bead count and frequency tried); under mpirun, the node's cores shared.
int rank_threads(const SweepOptions& o, const Plan& plan, std::size_t counts, bool under_mpi,
                 int ranks_on_node) {
  const int useful = std::max(1, static_cast<int>(counts) * std::max(2, plan.search.points));
  return o.threads > 0 ? o.threads
         : under_mpi   ? std::max(1, cores() / ranks_on_node)
                       : std::min(cores(), useful);
}

// Rank 0 (or the only process): the sweep's trials on the local pool, or on every rank's
// slots under mpirun, each reported on stderr as it ends (stdout keeps only the table or
// the CSV) and recorded before it is reported. False (after its message, and an MPI
// abort) when the sweep fails.
bool run_trials(const Params& params, const std::vector<int>& ns,
                const CriticalSweepOptions& search, MpiSweep* mpi, LocalTrialPool& local,
                const std::vector<int>& slots, int ranks, SweepRecord* record,
                std::vector<CriticalSweepResult>& results) {
  const auto start = std::chrono::steady_clock::now();
  long kill_after = 0;  // tests: MAGCHAIN_SWEEP_KILL_AFTER=n sends SIGKILL after n records
  if (const char* k = std::getenv("MAGCHAIN_SWEEP_KILL_AFTER")) kill_after = std::atol(k);
  SweepProgress progress = trial_reporter(record, ranks, kill_after, start);
  try {
    std::unique_ptr<TrialPool> remote = mpi ? mpi->pool(local, slots) : nullptr;
    TrialPool& pool = remote ? *remote : static_cast<TrialPool&>(local);
    results = run_sweep(params, ns, search, pool,
                        record ? record->trials() : std::vector<TrialOutcome>{}, progress);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: sweep: {}\n", e.what());
    if (mpi) mpi->abort(kExitFailure);
    return false;
  }
  if (mpi) mpi->stop_workers();
  return true;
}

}  // namespace

int cmd_sweep(const SweepOptions& o) {
  const bool launched = launched_by_mpi();
  const bool speaks = launcher_rank() == 0;  // only rank 0 prints refusals
  auto refuse = [&](const std::vector<std::string>& messages, int code = kExitBadInput) {
    if (speaks)
      for (const auto& m : messages) fmt::print(stderr, "error: {}\n", m);
    return code;
  };

  // The plan: from the command line, and for --resume from the record where the command
  // line is silent. Rank 0 reads the record; the others get the plan from it.
  Plan plan = plan_from_options(o);

  std::unique_ptr<MpiSweep> mpi;
  if (launched) {
    try {
      mpi = std::make_unique<MpiSweep>(nullptr, nullptr);
    } catch (const std::exception& e) {
      return refuse({e.what()});
    }
  }
  const int rank = mpi ? mpi->rank() : 0;
  const int ranks = mpi ? mpi->size() : 1;
  const int on_node = mpi ? mpi->ranks_on_node() : 1;

  std::unique_ptr<SweepRecord> record;
  std::vector<std::string> notes;
  std::string refusal;  // rank 0: why the sweep cannot start
  nlohmann::json recorded_header;
  if (rank == 0 && !o.resume.empty())
    refusal = plan_from_record(o, plan, record, recorded_header, notes);
  else if (o.scenario.empty())
    refusal = "sweep: give a SCENARIO, or --resume DIR";
  // Trials save checkpoints beside the record (a folder every rank sees).
  std::string record_dir = o.resume.empty() ? o.out : o.resume;
  if (mpi) share_plan(*mpi, plan, refusal, record_dir);
  if (!refusal.empty()) return refuse({refusal});

  // Every rank loads the scenario (a shared file system, as mpirun's working folder is)
  // and says whether it could: none waits for a rank that gave up.
  int n_lo = 0, n_hi = 0;
  Scenario sc;
  std::vector<std::string> problems = load_and_check(o, plan, sc, n_lo, n_hi);

  std::vector<int> ns;
  for (int n = n_lo; n <= n_hi; ++n) ns.push_back(n);
  const int threads = rank_threads(o, plan, ns.size(), mpi != nullptr, on_node);
  // A model with fluid particles runs each trial on fluid.threads OpenMP threads.
  const ModelTraits* model = find_model(sc.params.fluid.model);
  const bool threaded = model != nullptr && model->fluid_particles;
  const int per_trial = sc.params.fluid.threads > 0 ? sc.params.fluid.threads : cores();

  TrialCheckpoints checkpoints;
  if (!record_dir.empty() && o.checkpoint_every > 0) {  // beside the record
    checkpoints.dir = (fs::path(record_dir) / "checkpoints").string();
    checkpoints.every_s = o.checkpoint_every;
  }

  if (rank > 0)  // a worker: serve trials until the coordinator stops
    return serve_as_worker(*mpi, problems, threads, sc.params, plan.search.rotations, checkpoints);
  const std::vector<int> slots = gather_slots(mpi.get(), threads, problems);
  if (!problems.empty()) {
    if (mpi) mpi->broadcast("stop");
    return refuse(problems);
  }

  // Rank 0 (or the only process): check the record, then coordinate.
  check_or_create_record(o, plan, sc.params, recorded_header, record, problems);
  if (mpi) mpi->broadcast(problems.empty() ? "go" : "stop");
  if (!problems.empty()) return refuse(problems);
  LocalTrialPool local(sc.params, plan.search.rotations, threads, 0, checkpoints);
  for (const auto& n : notes) fmt::print(stderr, "note: {}\n", n);
  if (!make_folder(checkpoints.dir)) {
    if (mpi) mpi->abort(kExitFailure);
    return kExitFailure;
  }
  warn_if_oversubscribed(threads, on_node, threaded ? per_trial : 0);

  if (!o.csv) print_heading(plan, sc, slots, ranks, threads);
  std::vector<CriticalSweepResult> results;
  if (!run_trials(sc.params, ns, plan.search, mpi.get(), local, slots, ranks, record.get(),
                  results))
    return kExitFailure;
  return report_results(o, sc.params, results, record.get());
}

}  // namespace magchain
