// The subcommands of `magchain`. Each returns the process exit code.
#pragma once
#include <limits>
#include <string>
#include <vector>

namespace magchain {

struct RunOptions {
  std::string scenario;
  std::string out;  // empty: out/<scenario name>
  std::vector<std::string> overrides;
  bool quiet = false;
  // Rendering options: each becomes an override of a render.* key (applied after --set).
  bool frames = false, no_frames = false, movie = false, no_overlay = false, whole_box = false;
  std::string view, size, colormap;  // size: WxH
  int frame_every = std::numeric_limits<int>::min();   // min: not given
  double slab = std::numeric_limits<double>::quiet_NaN(), color_max = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
};
int cmd_run(const RunOptions& options);

struct TheoryOptions {
  std::string scenario;  // empty: defaults
  std::vector<std::string> overrides;
  bool csv = false;
  int n_min = 2, n_max = 20;
  std::string ode;  // write the straight-chain ODE (Eq. 24) of the scenario to this CSV
};
int cmd_theory(const TheoryOptions& options);

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string n_range = "4..11";
  bool csv = false;
  double tolerance = 0.01;
  double rotations = 4;
  double lo = 0.5, hi = 2.0;
  int threads = 0;  // 0: all cores
};
int cmd_sweep(const SweepOptions& options);

int cmd_keys();

struct StepOptions {
  std::string source;  // scenario file or name, or a checkpoint file
  std::vector<std::string> overrides;
  bool quiet = false;
};
int cmd_step(const StepOptions& options);

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;     // the run failed (blow-up)
constexpr int kExitBadInput = 2;    // bad scenario, option or output folder
constexpr int kExitInterrupted = 130;

}  // namespace magchain
