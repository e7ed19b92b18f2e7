// State stream benchmark (issue 6): write speed and compression ratio of SPH snapshots
// and playback (decode) speed. The case is the SPH chain benchmark's (N = 7 at 1.6 w_c,
// 32 x 16 x 32 box at dx = a/2, 131 k particles), stepped --warmup steps from rest so
// the fluid moves, then --frames snapshots --every steps apart. Each storage mode
// (all particles, the default 4 a slice, all particles lossy) and zstd level is written
// to a file in --dir through StateStreamWriter (encode + compress + write + flush, one
// thread, as run's writer thread does) and read back frame by frame through
// StateStreamReader (read + checksum + decode).
//   ./build/bench/bench_stream [--warmup 20] [--frames 8] [--every 5] [--reps 3]
//                              [--levels 1,3] [--box 32,16,32] [--dir /tmp]
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "engine/io/run_stream_header.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "engine/io/state_stream_writer.hpp"
#include "engine/models/sph_model.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
using namespace magchain::stream;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int warmup = 20, frames = 8, every = 5, reps = 3;
  std::vector<int> levels = {1, 3};
  std::vector<double> box = {32, 16, 32};
  std::string dir = std::filesystem::temp_directory_path().string();
  CLI::App app{"State-stream benchmark: frame size, compression ratio, write and decode rates"};
  app.add_option("--warmup", warmup, "steps before the first snapshot")
      ->check(bench::kNonNegative);
  app.add_option("--frames", frames, "snapshots")->check(bench::kCount);
  app.add_option("--every", every, "steps between snapshots")->check(bench::kCount);
  app.add_option("--reps", reps, "repetitions of each timing")->check(bench::kCount);
  bench::add_list(app, "--levels", levels, "zstd levels", CLI::Range(1, 19));
  bench::add_list(app, "--box", box, "box Lx,Ly,Lz in bead radii", bench::kLength)->expected(3);
  app.add_option("--dir", dir, "folder for the temporary stream files")
      ->check(CLI::ExistingDirectory);
  if (const int code = bench::parse_or_exit(app, argc, argv); code >= 0) return code;
  Params p = scenes::sph_chain(box[0], box[1], box[2], 0.5, 0);
  auto sim = make_simulation(p);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < warmup; ++k) sim->step();
  std::vector<Snapshot> snaps;
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < every; ++k) sim->step();
    snaps.push_back(sim->snapshot());
  }
  const std::size_t n = snaps[0].fluid->x.size();
  double vmax = 0;
  for (const auto& v : snaps.back().fluid->v) vmax = std::max(vmax, static_cast<double>(v.norm()));
  fmt::print("bench_stream: {} fluid particles + {} beads, {} snapshots from step {} every {} steps "
             "({:.1f} s of simulation), max fluid speed {:.3g}\n",
             n, snaps[0].beads.size(), frames, warmup + every, every, seconds_since(t0), vmax);
  fmt::print("raw state: {:.2f} MB per snapshot (x, v float32 of every fluid particle)\n\n", 24.0 * static_cast<double>(n) / 1e6);

  struct Mode {
    const char* name;
    const char* fluid;
    double qx, qv;
  };
  const Mode modes[] = {{"all", "all", 0, 0}, {"slice 4 a", "slice", 0, 0}, {"all, lossy 1e-4/1e-6", "all", 1e-4, 1e-6}};
  fmt::print("{:<22} {:>5} {:>9} {:>11} {:>8} {:>11} {:>10} {:>12}\n", "fluid", "level", "particles", "MB/frame",
             "ratio", "write MB/s", "frames/s", "decode fr/s");
  const std::string path = dir + "/bench_stream_" + std::to_string(::getpid()) + ".mcs";
  for (const Mode& m : modes) {
    for (int level : levels) {
      // The header of this storage choice (the model's static data are the same).
      StreamHeader h = run_stream_header(*sim, "(bench)");
      h.fluid = std::string(m.fluid) == "all" ? FluidStorage::All : FluidStorage::Slice;
      h.slice_thickness = 4.0;
      h.slice_y0 = 0.5 * p.box.ly;
      h.quantum_x = m.qx;
      h.quantum_v = m.qv;
      double write_s = 0, payload = 0, compressed = 0;
      std::uint64_t stored = 0;
      for (int r = 0; r < reps; ++r) {
        StateStreamWriter w(path, h, StreamOptions{level});
        const auto c0 = std::chrono::steady_clock::now();
        for (const auto& s : snaps) w.append(s);
        w.close();
        write_s += seconds_since(c0);
        payload = static_cast<double>(w.payload_bytes());
        compressed = static_cast<double>(w.compressed_bytes());
      }
      double read_s = 0;
      for (int r = 0; r < reps; ++r) {
        const auto c0 = std::chrono::steady_clock::now();
        StateStreamReader rd(path);
        for (std::size_t k = 0; k < rd.frames(); ++k) {
          const StreamFrame f = rd.read(k);
          stored = f.snapshot.fluid ? f.snapshot.fluid->x.size() : 0;
        }
        read_s += seconds_since(c0);
      }
      const double nf = static_cast<double>(frames) * reps;
      fmt::print("{:<22} {:>5} {:>9} {:>11.3f} {:>8.3f} {:>11.0f} {:>10.1f} {:>12.1f}\n", m.name, level, stored,
                 compressed / frames / 1e6, payload / compressed, payload * reps / write_s / 1e6, nf / write_s,
                 nf / read_s);
    }
  }
  std::filesystem::remove(path);
  fmt::print("\nMB/frame: compressed; ratio: record bytes / compressed bytes; write MB/s: record bytes per second "
             "through encode + zstd + write; decode: read + checksum + decode of each frame.\n");
  return 0;
}
