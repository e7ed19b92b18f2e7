// The subcommands of `magchain`. Each returns the process exit code.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace magchain {

class Simulation;

// How frames look: options of `run` and `play` that become render.* overrides.
struct ViewOptions {
  bool no_overlay = false, whole_box = false;
  std::string view, size, colormap;  // size: WxH
  double slab = std::numeric_limits<double>::quiet_NaN(),
         color_max = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
};

struct RunOptions : ViewOptions {
  std::string scenario;
  std::string out;  // empty: out/<scenario name>
  std::vector<std::string> overrides;
  bool quiet = false;
  // Rendering options: each becomes an override of a render.* key (applied after --set).
  bool frames = false, no_frames = false, movie = false;
  int frame_every = std::numeric_limits<int>::min();  // min: not given
  // Drop stream frames and PNG frames that find their queue full instead of waiting
  // (counted and reported); by default the engine waits and nothing is lost.
  bool drop_frames = false;
  // Continue a run from a state stream (its last checkpoint frame) or a checkpoint file
  // (magchain step's save); empty: a new run of `scenario`.
  std::string resume;
  // Replaces the engine checkpoint (engine/checkpoint.hpp) stored every
  // output.checkpoint_every stream frames (tests); called on the engine thread between
  // steps. Unset: the exact checkpoint that run --resume reads.
  std::function<std::vector<std::uint8_t>(const Simulation&)> checkpoint;
};
int cmd_run(const RunOptions& options);

// `magchain play STREAM`: header and index, re-rendered frames, VTK export, follow.
struct PlayOptions : ViewOptions {
  std::string stream;
  bool info = false, json = false;
  std::string out;  // PNG frames into this folder
  std::string vtk;  // VTK XML PolyData (.vtp) per frame plus series.pvd into this folder
  std::vector<std::string> overrides;                      // render.* keys
  std::int64_t frame = -1;                                 // one frame
  double time = std::numeric_limits<double>::quiet_NaN();  // the frame at this time
  std::int64_t from = -1, to = -1;                         // a range of frames (inclusive)
  double from_time = std::numeric_limits<double>::quiet_NaN(),
         to_time = std::numeric_limits<double>::quiet_NaN();
  bool follow = false;  // keep reading a stream still being written
  double timeout = 60;  // follow: give up after this long without a new frame [s]
  bool quiet = false;
};
int cmd_play(const PlayOptions& options);

struct ServeOptions : ViewOptions {
  std::string stream;
  std::vector<std::string> overrides;  // render.* keys
  std::string host = "127.0.0.1";      // this machine only, unless asked
  int port = 8080;                     // 0: any free port (printed)
  double timeout = 60;                 // wait this long for the stream to appear [s]
};
int cmd_serve(const ServeOptions& options);

// `magchain live SCENARIO|CHECKPOINT`: the engine running, its frames and a Dear ImGui
// control panel in a web browser (app/live/).
struct LiveOptions : ViewOptions {
  std::string source;                  // scenario file or name, a checkpoint file or a stream
  std::string out;                     // empty: as `run` (out/<scenario name>)
  std::vector<std::string> overrides;  // scenario keys
  std::string host = "127.0.0.1";      // this machine only, unless asked
  int port = 8080;                     // 0: any free port (printed)
  int samples_per_frame = 1;           // samples the engine advances per frame while running
  std::int64_t frame_steps = 0;        // base steps per frame instead (0: samples_per_frame)
  bool paused = false;                 // start paused
  int jpeg_quality = 85;
  double max_fps = 30;           // frames of the engine's progress per second at most
  bool continue_run = false;     // STREAM: continue the run from its last checkpoint (no playback)
  double playback_fps = 0;       // STREAM playback: frames per second while playing (0: 10)
  std::int64_t start_frame = 0;  // STREAM playback: the frame shown first
  bool lossless = false;         // the page fetches PNG frames instead of JPEG
  bool no_panel = false;  // the frame without the panel (view only, as `play --out` draws it)
};
int cmd_live(const LiveOptions& options);
// `magchain live STREAM`: the stream's frames played back (app/live/playback_session).
int cmd_live_playback(const LiveOptions& options);
// Whether `live`'s source is a state stream: its first bytes, or a `.mcs` name (a damaged
// stream then gets the reader's message, as `play` gives it).
bool is_stream_source(const std::string& path);

struct TheoryOptions {
  std::string scenario;  // empty: defaults
  std::vector<std::string> overrides;
  bool csv = false;
  int n_min = 2, n_max = 20;
  std::string ode;  // write the straight-chain ODE (Eq. 24) of the scenario to this CSV
  std::string plot, plot_size = "1280x720";  // PNG chart of w_c(N) (empty: none)
};
int cmd_theory(const TheoryOptions& options);

// `magchain chart CSV --plot PNG`: the series of a CSV file (series,style,x,y,y_low,y_high)
// as one chart.
struct ChartOptions {
  std::string csv, plot, plot_size = "1280x720";
  std::string title, x_label = "N (beads)", y_label = "w_c";
  bool log_y = false, integer_x = false;
  double y_top = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
};
int cmd_chart(const ChartOptions& options);

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string n_range = "4..11";
  bool csv = false;
  double tolerance = 0.01;
  double rotations = 4;
  double lo = 0.5, hi = 2.0;
  int threads =
      0;  // trials at once per process (rank); 0: one per trial a round offers, at most the cores
  int points = 1;      // frequencies per round: 1 = bisection, K = (K + 1)-section
  std::string out;     // record the trials in this folder (app/sweep_record.hpp)
  std::string resume;  // continue the sweep recorded in this folder
  double checkpoint_every =
      600;  // with a record: trials save a checkpoint this often [s of wall time]; 0 = never
  std::vector<std::string> given;  // the options given on the command line ("n", "tol", ...)
  std::string plot, plot_size = "1280x720";  // PNG chart of w_c(N) against Eq. 27 (empty: none)
};
int cmd_sweep(const SweepOptions& options);

int cmd_keys();

struct StepOptions {
  std::string source;  // scenario file or name, a checkpoint file or a state stream
  std::vector<std::string> overrides;
  bool quiet = false;
};
int cmd_step(const StepOptions& options);

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // the run failed (blow-up)
constexpr int kExitBadInput = 2;  // bad scenario, option or output folder
constexpr int kExitInterrupted = 130;

}  // namespace magchain
