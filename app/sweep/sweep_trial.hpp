// One trial of a critical-frequency sweep (engine/critical_frequency.hpp): N beads at
// omega = ratio * w_c(Eq. 27) for the sweep's rotations, stopped at the first breakup.
// Its outcome is what a sweep's record keeps (one JSON line, app/sweep_record.hpp) and
// what an MPI rank sends back to the coordinator (app/sweep_mpi.hpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "engine/params.hpp"

namespace magchain {

struct TrialOutcome {
  int N = 0;
  double ratio = 0;     // omega / w_c(Eq. 27); the key of the trial with N
  bool failed = false;  // the run stopped with an error (then `error`)
  bool broke = false;
  double wall_s = 0;  // wall time of the run
  int rank = 0;       // the MPI rank that ran it (0 without MPI)
  std::string error;
  double resumed_at = -1;  // the simulated time its checkpoint had reached (-1: ran from t = 0)
  nlohmann::json summary;  // steps, t, breakup time and bond, steady lag (null: none)
};

// Checkpoints of long trials: every `every_s` seconds of wall time the trial's exact state
// (engine/checkpoint.hpp, with the chain-run bookkeeping) is saved to a checkpoint file
// (app/checkpoint_file.hpp) in `dir`; a trial that finds its file continues from it, to
// the same bits as a run never cut, and removes it when it ends. Empty dir: none.
struct TrialCheckpoints {
  std::string dir;
  double every_s = 0;
};
// DIR/trial_N<N>_<ratio as a hexadecimal float>.ckpt
std::string trial_checkpoint_path(const std::string& dir, int N, double ratio);
// The text a trial's checkpoint file carries in place of a scenario: which trial it is.
std::string trial_checkpoint_identity(int N, double ratio);

// Runs the trial on the calling thread (the SPH model uses fluid.threads OpenMP threads).
// A failure is returned, not thrown, with the simulation's message.
TrialOutcome run_trial(const Params& base, int N, double ratio, double rotations,
                       const TrialCheckpoints& checkpoints = {});

// One line of the record; nlohmann/json writes doubles so that they read back to the bit.
nlohmann::json to_json(const TrialOutcome& t);
// Throws std::runtime_error naming the key that is missing or of the wrong type.
TrialOutcome trial_from_json(const nlohmann::json& j);

}  // namespace magchain
