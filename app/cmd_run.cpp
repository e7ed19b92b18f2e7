// `magchain run SCENARIO [--out DIR] [--set k=v]...`
#include <atomic>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <utility>

#include <chrono>
#include <spawn.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/commands.hpp"
#include "app/engine_session.hpp"
#include "app/frame_pipeline.hpp"
#include "app/progress.hpp"
#include "app/run_output.hpp"
#include "app/resume_frames.hpp"
#include "app/run_resume.hpp"
#include "app/simulation_source.hpp"
#include "app/stream_pipeline.hpp"
#include "app/view_overrides.hpp"
#include "app/scenario_loader.hpp"
#include "engine/chain_run.hpp"
#include "engine/checkpoint.hpp"
#include "engine/io/run_stream_header.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

// Ctrl-C (SIGINT) and SIGTERM (kill, a batch system's time limit) end the run the same
// way: the outputs are closed and summarised; the exit is 128 + the signal's number.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_sigint(int sig) {
  g_signal = sig;
  g_interrupted = true;
}

// An exclusive advisory lock on an output folder (flock on the folder itself): held
// while the run goes on, released when this closes its descriptor or the process ends,
// however it ends.
class FolderLock {
 public:
  FolderLock() = default;
  explicit FolderLock(int fd) : fd_(fd) {}
  FolderLock(FolderLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  FolderLock& operator=(FolderLock&& o) noexcept {
    std::swap(fd_, o.fd_);
    return *this;
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

// Creates the folder and checks it can be written, before anything runs; then locks it,
// so that a second run or resume into the same folder is refused instead of
// interleaving its files with this one's.
// label: how messages name the folder ("--out DIR", or the default folder when no
// --out was given).
FolderLock prepare_output(const std::string& dir, const std::string& label) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The folders this makes, innermost first: a folder that cannot be made leaves none of
  // its parents behind either.
  std::vector<fs::path> made;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) made.push_back(p);
  fs::create_directories(dir, ec);
  if (ec) {
    const std::string why = ec.message();
    for (const auto& p : made) fs::remove(p, ec);  // (only empty folders go)
    throw std::runtime_error(label + ": cannot create the folder: " + why);
  }
  const std::string probe = dir + "/.magchain-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw std::runtime_error(label + ": the folder is not writable");
  }
  fs::remove(probe, ec);
  // An output file's name taken by a folder would fail the run at its end (the summary).
  for (const char* name : {"summary.json", "scenario.toml", "series.csv", "bonds.csv", "run.mcs", "movie.mp4"})
    if (fs::is_directory(dir + "/" + name))
      throw std::runtime_error(label + ": " + name + " is a folder, where the run writes a file");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  FolderLock held(fd);
  if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK)
    throw std::runtime_error(label + ": another magchain run is writing into this folder; "
                             "wait for it to end or give another --out");
  // (A file system without flock leaves the folder unlocked.)
  return held;
}

// A new run into a folder that holds an earlier run's outputs: the ones this run would
// not rewrite at once go first, so that a run stopped early never leaves them beside its
// own (summary.json and the movie are written last; bonds.csv and run.mcs only by
// runs with beads and with a stream).
void remove_previous_outputs(const std::string& dir, bool fluid_only, bool stream) {
  std::error_code ec;
  std::vector<std::string> stale = {"summary.json", "movie.mp4"};
  if (fluid_only) stale.push_back("bonds.csv");
  if (!stream) stale.push_back("run.mcs");
  for (const auto& f : stale) std::filesystem::remove(dir + "/" + f, ec);
}

double fmt_deg(double rad) { return rad * 180.0 / M_PI; }

extern "C" char** environ;

// The rendering options of `run`, as overrides of render.* keys (after the user's
// --set, so an option wins), so that they are checked like the scenario's keys.
std::vector<std::string> render_overrides(const RunOptions& o) {
  std::vector<std::string> v = view_overrides(o);
  if (o.frame_every != std::numeric_limits<int>::min()) v.push_back("render.frame_every=" + std::to_string(o.frame_every));
  if (o.frames) v.push_back("render.frames=true");
  if (o.movie) v.push_back("render.movie=true");
  if (o.no_frames) {
    v.push_back("render.frames=false");
    v.push_back("render.movie=false");
  }
  return v;
}

// Creates DIR/frames and checks it can be written, before anything runs.
void prepare_frames(const std::string& frames) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(frames, ec);
  if (ec || !fs::is_directory(frames))
    throw std::runtime_error("render.frames: " + frames + ": cannot create the folder" +
                             (ec ? ": " + ec.message() : std::string(": a file is in the way")));
  const std::string probe = frames + "/.magchain-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw std::runtime_error("render.frames: " + frames + ": the folder is not writable");
  }
  fs::remove(probe, ec);
}

// An executable of that name on PATH, or "".
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string all = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = all.find(':', start);
    const std::string dir = all.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

// DIR/movie.mp4 from the frames (H.264, yuv420p so every player takes it). Throws.
// The movie of frames/frame_000000.png on; ffmpeg stops at the first number missing, so a
// gap in the numbers is refused rather than cut the movie short without a word. Returns the
// number of frames in it.
std::int64_t encode_movie(const std::string& ffmpeg, const std::string& dir, double fps, std::int64_t frames) {
  for (std::int64_t k = 0; k < frames; ++k)
    if (!std::filesystem::exists(dir + "/frames/" + frame_file_name(k)))
      throw std::runtime_error("render.movie: " + dir + "/frames/" + frame_file_name(k) + " is missing (of " +
                               std::to_string(frames) + " frames); no movie");
  const std::string tmp = dir + "/movie.tmp.mp4", out = dir + "/movie.mp4";
  std::vector<std::string> args = {ffmpeg, "-y", "-loglevel", "error", "-framerate", fmt::format("{}", fps),
                                   "-i", dir + "/frames/frame_%06d.png", "-frames:v", std::to_string(frames),
                                   "-c:v", "libx264", "-preset", "veryfast",
                                   "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("render.movie: cannot start " + ffmpeg);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("render.movie: ffmpeg failed (status " + std::to_string(status) + "); the frames are in " + dir + "/frames");
  }
  std::filesystem::rename(tmp, out);
  return frames;
}

}  // namespace

int cmd_run(const RunOptions& o) {
  Scenario sc;
  std::unique_ptr<Simulation> sim;
  std::string dir;
  std::string ffmpeg;
  stream::StreamHeader stream_header;
  // run --resume: the restored chain bookkeeping, and where the outputs continue.
  ChainProgress chain_progress;
  std::unique_ptr<SavedState> saved;
  bool in_place = false;  // continue the stream and series of the interrupted run in its folder
  std::string history_csv;  // resumed from a stream: the series beside it (the theta(t) plot)
  FolderLock folder_lock;   // held until the run's outputs are complete
  try {
    std::vector<std::string> overrides = o.overrides;
    for (auto& r : render_overrides(o)) overrides.push_back(std::move(r));
    if (!o.resume.empty()) {
      if (!o.scenario.empty())
        throw std::runtime_error("--resume " + o.resume + ": give the saved state or a scenario, not both");
      if (!std::filesystem::is_regular_file(o.resume))
        throw std::runtime_error("--resume " + o.resume + ": no such file (or not a regular file)");
      if (!is_saved_state(o.resume))
        throw std::runtime_error("--resume " + o.resume + ": not a state stream nor a checkpoint file");
      SimulationStart start = start_simulation(o.resume, overrides);
      sc = std::move(start.scenario);
      sim = std::move(start.sim);
      chain_progress = std::move(start.progress);
      saved = std::move(start.saved);
    } else {
      sc = load_scenario(resolve_scenario_path(o.scenario), overrides);
      sim = make_simulation(sc.params);
    }
    if (sc.render.movie) sc.render.frames = true;
    namespace fs = std::filesystem;
    const bool from_stream = saved && saved->kind == SavedState::Stream;
    const std::string stream_dir = from_stream ? fs::path(saved->path).parent_path().string() : "";
    if (from_stream) history_csv = (stream_dir.empty() ? std::string(".") : stream_dir) + "/series.csv";
    if (!o.out.empty()) dir = o.out;
    else if (from_stream) dir = stream_dir.empty() ? "." : stream_dir;
    else dir = "out/" + sc.params.name;
    folder_lock = prepare_output(dir, !o.out.empty() ? "--out " + dir
                                      : from_stream  ? "the stream's folder " + dir + " (--out gives another)"
                                                     : "the output folder " + dir + " (out/ and the scenario's name; --out gives another)");
    if (from_stream) {
      std::error_code ec;
      in_place = fs::equivalent(dir, stream_dir.empty() ? "." : stream_dir, ec) &&
                 fs::path(saved->path).filename() == "run.mcs";
    }
    // In place the PNG frames go on numbered by sample: they must keep the cadence and the
    // size the run made them with (--out elsewhere starts a new set).
    if (in_place && sc.render.frames) {
      const RenderSettings was = parse_scenario(saved->scenario, saved->path + " (its scenario)").render;
      if (was.frames && (was.frame_every != sc.render.frame_every || was.width != sc.render.width ||
                         was.height != sc.render.height))
        throw std::runtime_error(fmt::format(
            "--resume {}: its PNG frames go on in place, so they keep the run's render.frame_every = {} and size "
            "{} x {} (asked: {}, {} x {}); give --out DIR to render the rest otherwise",
            saved->path, was.frame_every, was.width, was.height, sc.render.frame_every, sc.render.width,
            sc.render.height));
    }
    if (saved && sim->state().step > sim->setup().steps) {
      // A run made longer by an earlier resume keeps its first length in the stream's
      // header; scenario.toml beside the stream holds the length it was last run with.
      std::string hint;
      const fs::path last_toml = fs::path(stream_dir.empty() ? "." : stream_dir) / "scenario.toml";
      if (from_stream && fs::is_regular_file(last_toml)) {
        try {
          const TimeParams& t = load_scenario(last_toml.string()).params.time;
          if (t.rotations > 0 && t.rotations != sc.params.time.rotations)
            hint = fmt::format(" (it was last run with --set time.rotations={}, {})", t.rotations, last_toml.string());
          else if (t.duration > 0 && t.duration != sc.params.time.duration)
            hint = fmt::format(" (it was last run with --set time.duration={}, {})", t.duration, last_toml.string());
        } catch (const std::exception&) {
        }
      }
      throw std::runtime_error("--resume " + saved->path + ": the checkpoint is at step " +
                               std::to_string(sim->state().step) + ", past the run's end (" +
                               std::to_string(sim->setup().steps) +
                               " steps): give a longer time.duration or time.rotations" + hint);
    }
    if (in_place) {  // the kept frames and the series must be whole; checked before anything is cut
      check_kept_frames(saved->path, saved->frames.size());
      const std::int64_t need = samples_through(sim->setup(), sim->state().step);
      csv_rows_end(dir + "/series.csv", need);
      if (sc.params.beads.count > 0) csv_rows_end(dir + "/bonds.csv", need);
    }
    if (sc.render.frames) prepare_frames(dir + "/frames");
    if (sc.params.output.stream)
      stream_header = in_place ? saved->header : stream::run_stream_header(*sim, sc.effective);
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", name_view_option(m, o, o.overrides));
    return kExitBadInput;
  } catch (const ParamException& e) {
    fmt::print(stderr, "error: {}\n", param_error_message(sc.source, o.overrides, e));
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  }

  const RunSetup& s = sim->setup();
  if (!o.quiet && sc.params.beads.count == 0)
    fmt::print(stderr, "{}: {} model, fluid only, {} steps of dt = {:.4g}{}\n", sc.params.name,
               sim->model_name(), s.steps, s.dt, s.dt_auto ? " (auto)" : "");
  else if (!o.quiet)
    fmt::print(stderr, "{}: {} model{}, N = {}, omega = {:.6g} ({:.3g} w_c of Eq. 27), {} steps of dt = {:.4g}{}\n",
               sc.params.name, sim->model_name(),
               sc.params.fluid.model == "stokes" ? " (" + sc.params.fluid.dynamics + ")" : "",
               sc.params.beads.count,
               s.omega, s.omega / s.omega_c_eq27, s.steps, s.dt, s.dt_auto ? " (auto)" : "");
  if (!o.quiet && !sim->describe().empty()) fmt::print(stderr, "  {}\n", sim->describe());

  // What every frame shows besides its snapshot.
  FrameInfo base_info;
  base_info.omega_c = s.omega_c_eq27;
  base_info.breakup_gap = breakup_threshold(*sim);
  if (sc.params.fluid.model == "sph") {
    base_info.particle_spacing = sc.params.fluid.dx;
    base_info.box = Vec3(sc.params.box.lx, sc.params.box.ly, sc.params.box.lz);
  }
  // A resumed run has taken this many samples (the checkpoint's own included).
  const std::int64_t resumed_at_step = sim->state().step;
  const std::int64_t samples_done = saved ? samples_through(s, resumed_at_step) : 0;
  auto taken = [&](std::int64_t every) { return samples_done > 0 ? (samples_done - 1) / every + 1 : 0; };

  // Frames: the renderer starts (GL context, shaders) before the run does.
  const RenderSettings& rset = sc.render;
  std::int64_t kept_frames = 0;      // resumed in place: the interrupted run's PNG frames kept
  std::size_t history_plotted = 0;   // samples the renderer's theta(t) plot has before the run's frames
  std::unique_ptr<FramePipeline> pipeline;
  if (rset.frames) {
    if (rset.movie) {
      ffmpeg = find_on_path("ffmpeg");
      if (ffmpeg.empty())
        fmt::print(stderr, "warning: render.movie: ffmpeg is not installed (Debian package ffmpeg; "
                           "scripts/setup.sh installs it): writing the frames only, no movie\n");
    }
    try {
      pipeline = std::make_unique<FramePipeline>(rset, dir + "/frames");
      pipeline->wait_ready();
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: the renderer does not start: {}\n", e.what());
      return kExitFailure;
    }
    // Frames of an earlier run in the folder would end up in the movie: they go (resumed
    // in place, the frames go on, and those missing up to the checkpoint are made again).
    if (!in_place) remove_numbered_frames(dir + "/frames", ".png");
    if (in_place) {
      kept_frames = taken(rset.frame_every);
      const std::vector<std::int64_t> missing = missing_frames(dir + "/frames", kept_frames);
      if (!missing.empty()) {
        KeptFrames kf;
        kf.stream = saved->path;
        kf.frame_every = rset.frame_every;
        kf.sample_every = s.sample_every;
        kf.steps = s.steps;
        kf.kept_stream_frames = static_cast<std::int64_t>(saved->frames.size());
        kf.base = base_info;
        // A fig2 view of an SPH run needs the fluid, which output.stream_fluid = "none" left
        // out; --drop-frames numbers frames by what was rendered, not by sample.
        kf.renderable = !o.drop_frames && !(sc.params.fluid.model == "sph" && rset.view == "fig2" &&
                                            saved->header.fluid == stream::FluidStorage::None);
        if (sc.params.beads.count > 0 && !history_csv.empty()) kf.history = read_theta_history(history_csv, samples_done);
        try {
          const RerenderResult rr = rerender_frames(*pipeline, kf, missing);
          history_plotted = rr.history_fed;
          if (!o.quiet)
            fmt::print(stderr, "  frames: {} of the {} before the checkpoint were missing or cut short; {} rendered "
                       "again from the stream (steps/s not known for them)\n", missing.size(), kept_frames, rr.rendered);
          kept_frames -= static_cast<std::int64_t>(missing.size());
          if (!rr.lost.empty())
            fmt::print(stderr, "warning: frames: {} missing frames (the first {}) cannot be rendered from the stream "
                       "({}); the frame numbers have a gap, so no movie is made\n", rr.lost.size(),
                       frame_file_name(rr.lost.front()),
                       !kf.renderable && o.drop_frames ? "--drop-frames numbers frames as they were rendered"
                       : !kf.renderable ? "it stores no fluid, output.stream_fluid = \"none\""
                                        : "it holds no frame of their sample: output.stream_every");
          else if (saved->header.fluid != stream::FluidStorage::None && sc.params.fluid.model == "sph" &&
                   (saved->header.lossy() || (saved->header.fluid == stream::FluidStorage::Slice &&
                                              rset.slab > saved->header.slice_thickness + 1e-12)))
            fmt::print(stderr, "warning: frames: the stream stores the fluid {}; the frames rendered again show "
                       "that, not the run's own particles\n", saved->header.lossy() ? "rounded (lossy)" : "in a slice only");
        } catch (const std::exception& e) {
          fmt::print(stderr, "error: frames: rendering the missing frames again: {}\n", e.what());
          return kExitFailure;
        }
      }
    }
    if (!o.quiet)
      fmt::print(stderr, "  frames: {} view, {} x {} px, every {} samples, into {}/frames ({})\n", rset.view,
                 rset.width, rset.height, rset.frame_every, dir, pipeline->context_description());
  }

  // The state stream: its header now, its frames from the writer thread.
  std::unique_ptr<StreamPipeline> stream_out;
  const OutputParams& oset = sc.params.output;
  const stream::FluidStorage stored_fluid = stream_header.fluid;
  if (oset.stream) {
    try {
      if (in_place)  // cut after the checkpoint frame, and go on from there
        stream_out = std::make_unique<StreamPipeline>(dir + "/run.mcs", saved->frames.size(),
                                                      stream::StreamOptions{oset.stream_level});
      else
        stream_out = std::make_unique<StreamPipeline>(dir + "/run.mcs", std::move(stream_header),
                                                      stream::StreamOptions{oset.stream_level});
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: output.stream: {}\n", e.what());
      return kExitBadInput;
    }
    if (!o.quiet)
      fmt::print(stderr, "  stream: {}/run.mcs, a frame every {} samples, fluid: {}, a checkpoint every {} frames\n", dir,
                 oset.stream_every, stream::fluid_storage_name(stored_fluid), oset.checkpoint_every);
  }

  g_interrupted = false;
  g_signal = 0;
  auto previous = std::signal(SIGINT, on_sigint);
  auto previous_term = std::signal(SIGTERM, on_sigint);
  int code = kExitOk;
  try {
    const bool fluid_only = sc.params.beads.count == 0;
    if (!in_place) remove_previous_outputs(dir, fluid_only, oset.stream);
    write_file_atomically(dir + "/scenario.toml", sc.effective + "\n");
    std::unique_ptr<SeriesWriter> series;
    std::unique_ptr<BondWriter> bonds;
    std::unique_ptr<FluidSeriesWriter> fluid;
    if (in_place) {
      keep_csv_rows(dir + "/series.csv", samples_done);
      if (!fluid_only) keep_csv_rows(dir + "/bonds.csv", samples_done);
    }
    if (fluid_only) {
      fluid = std::make_unique<FluidSeriesWriter>(dir + "/series.csv", in_place);
    } else {
      series = std::make_unique<SeriesWriter>(dir + "/series.csv", in_place);
      bonds = std::make_unique<BondWriter>(dir + "/bonds.csv", sc.params.beads.count, in_place);
    }
    auto flush = [&] {
      if (series) series->flush();
      if (bonds) bonds->flush();
      if (fluid) fluid->flush();
    };
    Progress progress(sc.params.name, !o.quiet);
    std::int64_t rows = samples_done;
    // Frames: every render.frame_every-th sample; the theta(t) history goes with them.
    // A resumed run goes on with the numbering of the samples it had taken.
    // (PNG frames: numbered on in place; a new folder starts at frame_000000 for ffmpeg.)
    std::int64_t sample_index = samples_done, frame_index = in_place ? taken(rset.frame_every) : 0,
                 last_frame_step = sim->state().step;
    auto last_frame_time = std::chrono::steady_clock::now();
    std::vector<std::pair<double, double>> pending;
    // A resumed run's first frame plots the samples before the checkpoint too, read back
    // from the interrupted run's series (cut to them above when in place).
    if (pipeline && !fluid_only && samples_done > 0) {
      if (!history_csv.empty()) pending = read_theta_history(history_csv, samples_done);
      // (Frames rendered again above have put the first of them in the plot already.)
      const bool had_history = !pending.empty();
      pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(std::min(history_plotted, pending.size())));
      if (!had_history && !o.quiet)
        fmt::print(stderr, "  note: no series.csv with the {} samples before the checkpoint{}{}: the "
                   "theta(t) plot starts at the resume point\n",
                   samples_done, history_csv.empty() ? "" : " at ", history_csv);
    }
    bool render_failed = false, stream_failed = false;
    std::int64_t stream_sample = samples_done, stream_frames = taken(oset.stream_every);
    // At every sample, on the engine thread: series rows, stream frames (with the exact
    // checkpoint every output.checkpoint_every frames), PNG frames, progress.
    auto on_sample = [&](const Simulation& sm, const ChainSample& cs, const ChainProgress& chain_now) {
      // The series rows first: a checkpoint frame in the stream implies that the rows up
      // to it are on disk (flushed before the frame is queued), so a resume can cut
      // the series back to them.
      if (fluid) {
        fluid->write(cs.t, cs.step, *sm.fluid_summary());
      } else {
        series->write(cs, sm.stats().substeps);
        bonds->write(cs);
      }
      if (++rows % 64 == 0) flush();
      if (stream_out && stream_sample++ % oset.stream_every == 0) {
        std::vector<std::uint8_t> checkpoint;
        if (oset.checkpoint_every > 0 && stream_frames % oset.checkpoint_every == 0) {
          checkpoint = o.checkpoint ? o.checkpoint(sm) : save_checkpoint(sm, chain_now);
          flush();
        }
        ++stream_frames;
        // A frame with a checkpoint is never dropped.
        const bool may_drop = o.drop_frames && checkpoint.empty();
        if (stream_out->submit(sm.snapshot(), std::move(checkpoint), may_drop) == StreamPipeline::Result::Failed) {
          stream_failed = true;
          return false;
        }
      }
      if (pipeline) {
        pending.emplace_back(cs.t, cs.geometry.central_angle);
        if (sample_index++ % rset.frame_every == 0) {
          const auto now = std::chrono::steady_clock::now();
          const double dt = std::chrono::duration<double>(now - last_frame_time).count();
          FrameJob job;
          job.index = frame_index++;
          job.snapshot = sm.snapshot();
          job.info = base_info;
          job.info.central_angle = cs.geometry.central_angle;
          job.info.fragments = cs.geometry.fragments;
          job.info.steps_per_second = cs.step > last_frame_step && dt > 0
                                          ? static_cast<double>(cs.step - last_frame_step) / dt
                                          : std::numeric_limits<double>::quiet_NaN();
          job.history.swap(pending);
          if (o.drop_frames) {
            const auto offer = pipeline->try_submit(job);
            if (offer == FramePipeline::Offer::Failed) {
              render_failed = true;
              return false;
            }
            if (offer == FramePipeline::Offer::Full) {
              pending.swap(job.history);  // the next frame plots these samples
              --frame_index;
            } else {
              last_frame_time = now;
              last_frame_step = cs.step;
            }
          } else {
            last_frame_time = now;
            last_frame_step = cs.step;
            if (!pipeline->submit(std::move(job))) {
              render_failed = true;
              return false;
            }
          }
        }
      }
      progress.update(static_cast<double>(cs.step) / static_cast<double>(s.steps), cs.step);
      return !g_interrupted.load();
    };
    // The engine thread (app/engine_session) owns the simulation until the run ends;
    // this thread waits for it.
    const std::int64_t total_steps = s.steps;
    SessionReply reply;
    {
      EngineSession engine(std::move(sim), std::move(chain_progress), on_sample);
      reply = engine.call(session::Step{std::max<std::int64_t>(0, total_steps - resumed_at_step)});
      EngineSession::End end = engine.finish();
      sim = std::move(end.sim);
      chain_progress = std::move(end.progress);
    }
    if (!reply.ok && reply.failure.empty()) throw std::runtime_error(reply.error);  // e.g. a write failed
    const ChainRunResult r = chain_run_result(*sim, ChainRunOptions{}, chain_progress,
                                              sim->state().step >= total_steps, reply.failure);
    flush();
    progress.finish();
    const double wall = progress.elapsed();
    const bool interrupted = g_interrupted.load() && !r.completed;
    auto summary = run_summary(*sim, r, wall, interrupted);
    if (saved)
      summary["resumed"] = {{"from", saved->path}, {"at_step", resumed_at_step}, {"in_place", in_place}};
    FramePipelineStats fstats;
    std::string render_error;
    if (pipeline) {
      try {
        fstats = pipeline->finish();
      } catch (const std::exception& e) {
        render_error = e.what();
      }
      // Resumed in place: the frames kept from before the interruption count too.
      summary["render"] = {{"frames", kept_frames + fstats.frames}, {"view", rset.view}, {"width", rset.width},
                           {"height", rset.height}, {"frame_every", rset.frame_every},
                           {"engine_wait_seconds", fstats.wait_seconds}};
    }
    StreamPipelineStats sstats;
    std::string stream_error;
    if (stream_out) {
      try {
        sstats = stream_out->finish();
      } catch (const std::exception& e) {
        stream_error = e.what();
      }
      if (in_place) {  // the frames kept from before the interruption count too
        sstats.frames += static_cast<std::int64_t>(saved->frames.size());
        for (const auto& e : saved->frames) sstats.checkpoints += (e.flags & stream::kHasCheckpoint) ? 1 : 0;
      }
      summary["stream"] = {{"path", dir + "/run.mcs"}, {"frames", sstats.frames}, {"dropped", sstats.dropped},
                           {"checkpoints", sstats.checkpoints}, {"bytes", sstats.file_bytes},
                           {"stream_every", oset.stream_every}, {"engine_wait_seconds", sstats.wait_seconds}};
    }
    if (pipeline) summary["render"]["dropped"] = fstats.dropped;
    // (Paths that are not UTF-8 are stored with U+FFFD rather than failing the run here.)
    write_file_atomically(dir + "/summary.json",
                          summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");

    if (!r.error.empty()) {
      fmt::print(stderr, "error: the run failed: {}\n", r.error);
      code = kExitFailure;
    } else if (stream_failed || !stream_error.empty()) {
      fmt::print(stderr, "error: output.stream: {}\n", stream_error.empty() ? "the stream writer stopped" : stream_error);
      code = kExitFailure;
    } else if (render_failed || !render_error.empty()) {
      fmt::print(stderr, "error: frames: {}\n", render_error.empty() ? "the renderer stopped" : render_error);
      code = kExitFailure;
    } else if (interrupted) {
      fmt::print(stderr, "interrupted at step {}; outputs so far are in {}\n", r.steps, dir);
      code = kExitInterrupted;
    }
    const std::int64_t steps_now = r.steps - resumed_at_step;  // a resumed run did the first ones before
    fmt::print("{}: {} steps{} in {:.2f} s ({:.0f} steps/s)\n", sc.params.name, r.steps,
               resumed_at_step > 0 ? fmt::format(" ({} after the resume at step {})", steps_now, resumed_at_step) : "",
               wall, wall > 0 ? static_cast<double>(steps_now) / wall : 0.0);
    if (fluid_only) {
      const auto f = sim->fluid_summary();
      fmt::print("  fluid: {} particles, max speed {:.4g}, kinetic energy {:.6g}, density error {:.3g}\n",
                 f->particles, f->max_speed, f->kinetic_energy, f->density_error_max);
    } else if (r.broke)
      fmt::print("  broke at t = {:.6g} ({}), {} breakups, {} re-attachments\n", r.first_breakup_time,
                 r.first_breakup_bond > 0
                     ? fmt::format("bond {} of {}{}", r.first_breakup_bond, sc.params.beads.count - 1,
                                   BreakupTracker::is_central_bond(r.first_breakup_bond, sc.params.beads.count)
                                       ? ", central"
                                       : "")
                     : std::string("the beads were not one chain then"),
                 r.breakups, r.reattachments);
    else if (std::isfinite(r.steady_phase_lag))
      fmt::print("  followed the field: steady phase lag {:.2f} deg (Eq. 20: {:.2f} deg), central angle {:.2f} deg\n",
                 fmt_deg(r.steady_phase_lag), fmt_deg(summary["eq20_phase_lag"].is_null() ? NAN : summary["eq20_phase_lag"].get<double>()),
                 fmt_deg(r.steady_central_angle));
    else if (!r.window_covered)
      fmt::print("  did not break; the run is shorter than one rotation, too short to measure a steady phase lag\n");
    else
      fmt::print("  did not break; no steady phase lag within the last rotation\n");
    fmt::print("{}", warnings_line(sim->stats()));
    fmt::print("  outputs: {0}/series.csv{1}, {0}/summary.json\n", dir, fluid_only ? "" : ", " + dir + "/bonds.csv");
    if (stream_out) {
      fmt::print("  stream: {}/run.mcs ({} frames{}, {:.3g} MB, compression ratio {:.2f}{}; the engine waited {:.2f} s for it)\n",
                 dir, sstats.frames, sstats.dropped ? fmt::format(", {} dropped", sstats.dropped) : "",
                 static_cast<double>(sstats.file_bytes) / 1e6,
                 sstats.compressed_bytes ? static_cast<double>(sstats.payload_bytes) / static_cast<double>(sstats.compressed_bytes) : 1.0,
                 in_place ? " of the frames after the resume" : "", sstats.wait_seconds);
    }
    if (pipeline) {
      const double n = std::max<double>(1.0, static_cast<double>(fstats.frames));
      const std::int64_t frames_in_folder = kept_frames + fstats.frames;
      // Resumed in place into a shorter run: frames of the interrupted run past its new end go.
      if (in_place && r.completed && render_error.empty() && !render_failed)
        remove_numbered_frames(dir + "/frames", ".png", frame_index);
      fmt::print("  frames: {} in {}/frames{}{} ({:.1f} ms render, {:.1f} ms PNG per frame; the engine waited {:.2f} s for them)\n",
                 frames_in_folder, dir, kept_frames ? fmt::format(", {} kept from before the resume", kept_frames) : "",
                 fstats.dropped ? fmt::format(", {} dropped", fstats.dropped) : "", 1e3 * fstats.render_seconds / n, 1e3 * fstats.write_seconds / n,
                 fstats.wait_seconds);
      if (rset.movie && !ffmpeg.empty() && frames_in_folder > 0 && code != kExitFailure) {
        try {
          const std::int64_t in_movie = encode_movie(ffmpeg, dir, rset.fps, frames_in_folder);
          fmt::print("  movie: {}/movie.mp4 ({} frames at {} fps)\n", dir, in_movie, rset.fps);
        } catch (const std::exception& e) {
          fmt::print(stderr, "error: {}\n", e.what());
          code = kExitFailure;
        }
      } else if (rset.movie && ffmpeg.empty()) {
        fmt::print("  movie: not made, ffmpeg is not installed (Debian package ffmpeg)\n");
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    code = kExitFailure;
  }
  std::signal(SIGINT, previous);
  std::signal(SIGTERM, previous_term);
  if (code == kExitInterrupted && g_signal.load() == SIGTERM) code = 128 + SIGTERM;
  return code;
}

}  // namespace magchain
