// `magchain run` writes the stream and `magchain play` reads it, end to end through the
// real program (MAGCHAIN_BIN): the frames play renders are bit-identical to those the
// run wrote, seeking by time picks the last frame at or before it, a stream still being
// written by another process is followed to its end, SIGINT closes the stream with its
// index, bad streams get exit 2 or a warning naming the byte offset, and the VTK export
// holds the frame's points and values.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/play/vtk_export.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "engine/io/state_stream_writer.hpp"
#include "tests/support/files.hpp"
#include "tests/support/program.hpp"

namespace fs = std::filesystem;
using namespace magchain;
using namespace magchain::stream;

extern "C" char** environ;

namespace {

using Result = magchain::test::ProgramResult;

using magchain::test::slurp;

class Play : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("magchain_play_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Result magchain(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    return magchain::test::run_shell_to_files(
        "cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " </dev/null", out, err);
  }
  // Starts magchain with these arguments in the background (stdout/stderr to files).
  pid_t spawn(const std::vector<std::string>& args) {
    std::vector<std::string> all = {MAGCHAIN_BIN};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string out = (dir_ / "bg_stdout.txt").string(),
                      err = (dir_ / "bg_stderr.txt").string();
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, MAGCHAIN_BIN, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    EXPECT_EQ(rc, 0);
    return pid;
  }
  // A run held back by its renderer (a PNG per sample) that writes live/run.mcs for a few
  // seconds; returns once the stream holds its header and a frame or more.
  pid_t spawn_live_run() {
    const pid_t pid = spawn({"run", "quick", "--out", (dir_ / "live").string(), "-q", "--frames",
                             "--frame-every", "1", "--size", "320x240", "--set",
                             "time.rotations=0.4", "--set", "render.movie=false"});
    const fs::path stream = dir_ / "live/run.mcs";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!(fs::exists(stream) && fs::file_size(stream) > 2000) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return pid;
  }
  fs::path dir_;
};

int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A short quick run (7 beads at 1.6 w_c) with a PNG per sample, without the measured
// steps/s in the overlay (it is the one thing that differs between runs).
const char* kRunArgs =
    "run quick --out run -q --frames --frame-every 1 --size 160x120 --set time.rotations=0.12 "
    "--set render.overlay.speed=false --set render.movie=false";

}  // namespace

TEST_F(Play, PlaybackRendersTheSamePngsAsTheRun) {
  ASSERT_EQ(magchain(kRunArgs).code, 0);
  StateStreamReader r((dir_ / "run/run.mcs").string());
  EXPECT_TRUE(r.indexed());
  // One frame per row of the series (output.stream_every = 1).
  const std::string series = slurp(dir_ / "run/series.csv");
  const auto rows = static_cast<std::size_t>(std::count(series.begin(), series.end(), '\n')) - 1;
  ASSERT_EQ(r.frames(), rows);
  ASSERT_GT(rows, 10u);
  const auto summary = nlohmann::json::parse(slurp(dir_ / "run/summary.json"));
  EXPECT_EQ(summary["stream"]["frames"].get<std::size_t>(), rows);
  EXPECT_EQ(summary["stream"]["dropped"].get<int>(), 0);

  const Result p = magchain("play run/run.mcs --out replay");
  ASSERT_EQ(p.code, 0) << p.err;
  for (std::size_t k = 0; k < rows; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    const std::string a = slurp(dir_ / "run/frames" / name), b = slurp(dir_ / "replay" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between the run and its playback";
  }
  // Another view of one frame: a different image of the same size.
  ASSERT_EQ(magchain("play run/run.mcs --frame 7 --view fig4 --out fig4").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "fig4/frame_000007.png"));
  EXPECT_FALSE(fs::exists(dir_ / "fig4/frame_000006.png"));
  EXPECT_NE(slurp(dir_ / "fig4/frame_000007.png"), slurp(dir_ / "run/frames/frame_000007.png"));
}

TEST_F(Play, SphPlaybackFromTheStoredSliceRendersTheSamePngs) {
  // Two beads in an SPH box; the stream keeps the default 4 a slice of the fluid, the
  // view draws its 2 a slab: the frames are the same bits.
  std::ofstream(dir_ / "sph.toml")
      << "name = \"sph\"\n[beads]\ncount = 2\n[fluid]\nmodel = \"sph\"\ndx = 0.5\n"
         "[box]\nlx = 10\nly = 6\nlz = 10\n[field]\nomega_ratio = 0.8\n[time]\nduration = 1.5\n"
         "samples_per_rotation = 20000\n";
  const Result run = magchain(
      "run sph.toml --out run -q --frames --frame-every 1 --size 200x150 "
      "--set render.overlay.speed=false --set render.movie=false");
  ASSERT_EQ(run.code, 0) << run.err;
  StateStreamReader r((dir_ / "run/run.mcs").string());
  EXPECT_EQ(r.header().fluid, FluidStorage::Slice);
  ASSERT_GT(r.frames(), 10u);
  ASSERT_EQ(magchain("play run/run.mcs --out replay").code, 0);
  for (std::size_t k = 0; k < r.frames(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    const std::string a = slurp(dir_ / "run/frames" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == slurp(dir_ / "replay" / name))
        << name << " differs between the run and its playback";
  }
}

TEST_F(Play, SeekByTimeAndRangesPickTheRightFrames) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1").code, 0);
  std::vector<FrameEntry> e;
  {
    StateStreamReader r((dir_ / "run/run.mcs").string());
    e = r.entries();
  }
  ASSERT_GT(e.size(), 8u);
  // Between frames 5 and 6: frame 5; at frame 6's time exactly: frame 6.
  const double mid = 0.5 * (e[5].t + e[6].t);
  ASSERT_EQ(magchain("play run/run.mcs --vtk mid --time " + std::to_string(mid)).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "mid/frame_000005.vtp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "mid"), fs::directory_iterator{}),
            2);  // + series.pvd
  char t6[64];
  std::snprintf(t6, sizeof t6, "%.17g", e[6].t);
  ASSERT_EQ(magchain(std::string("play run/run.mcs --vtk at --time ") + t6).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "at/frame_000006.vtp"));
  // Ranges by frame and by time.
  ASSERT_EQ(magchain("play run/run.mcs --vtk range --from 2 --to 4").code, 0);
  for (int k = 2; k <= 4; ++k)
    EXPECT_TRUE(fs::exists(dir_ / ("range/frame_00000" + std::to_string(k) + ".vtp")));
  EXPECT_FALSE(fs::exists(dir_ / "range/frame_000005.vtp"));
  EXPECT_FALSE(fs::exists(dir_ / "range/frame_000001.vtp"));
  const Result past = magchain("play run/run.mcs --vtk past --from 2 --to 100000");
  EXPECT_EQ(past.code, 0) << past.err;
  EXPECT_NE(past.err.find("note: --to 100000 is past the stream's last frame, " +
                          std::to_string(e.size() - 1)),
            std::string::npos)
      << past.err;
  char last[32];
  std::snprintf(last, sizeof last, "past/frame_%06zu.vtp", e.size() - 1);
  EXPECT_TRUE(fs::exists(dir_ / last));
  ASSERT_EQ(magchain("play run/run.mcs --vtk trange --from-time " + std::to_string(mid) +
                     " --to-time " + t6)
                .code,
            0);
  EXPECT_TRUE(fs::exists(dir_ / "trange/frame_000006.vtp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "trange"), fs::directory_iterator{}), 2);
  // Out of range, and conflicting selections: exit 2, named.
  const Result far = magchain("play run/run.mcs --frame 100000 --vtk x");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.err.find("--frame 100000: the stream has " + std::to_string(e.size()) + " frames"),
            std::string::npos)
      << far.err;
  EXPECT_EQ(magchain("play run/run.mcs --frame 1 --time 3 --vtk x").code, 2);
  EXPECT_EQ(magchain("play run/run.mcs --time -5 --vtk x").code, 2);
  EXPECT_EQ(magchain("play run/run.mcs --from 5 --to 2 --vtk x").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x")) << "a refused play made its output folder";
  // A second export into a folder: its series.pvd and its .vtp files agree (the
  // earlier export's frames go).
  ASSERT_EQ(magchain("play run/run.mcs --vtk range --frame 7").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "range/frame_000007.vtp"));
  EXPECT_FALSE(fs::exists(dir_ / "range/frame_000002.vtp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "range"), fs::directory_iterator{}), 2);
  // --info --json: header and index.
  const Result info = magchain("play run/run.mcs --info --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["model"], "stokes");
  EXPECT_EQ(j["beads"], 7);
  EXPECT_EQ(j["indexed"], true);
  EXPECT_EQ(j["frames"].size(), e.size());
  EXPECT_EQ(j["frames"][6]["t"].get<double>(), e[6].t);
  EXPECT_EQ(j["frames"][6]["offset"].get<std::uint64_t>(), e[6].offset);
  EXPECT_NE(j["scenario"].get<std::string>().find("omega_ratio"), std::string::npos);
  // A selection with nothing to render or export, or a look with no frames to render, would
  // be ignored (--frame 3 --json printed the whole index): refused, saying what it needs.
  const Result sel = magchain("play run/run.mcs --frame 3 --json");
  EXPECT_EQ(sel.code, 2) << sel.err;
  EXPECT_EQ(sel.out, "");
  EXPECT_NE(sel.err.find("(--out DIR) or export (--vtk DIR)"), std::string::npos) << sel.err;
  const Result look = magchain("play run/run.mcs --size 100x100 --vtk v");
  EXPECT_EQ(look.code, 2) << look.err;
  EXPECT_NE(look.err.find("give --out DIR"), std::string::npos) << look.err;
  EXPECT_FALSE(fs::exists(dir_ / "v"));
  const Result one = magchain("play run/run.mcs --frame 3 --vtk one");
  EXPECT_NE(one.out.find("play: 1 frame (3..3)"), std::string::npos) << one.out;
}

TEST_F(Play, FollowReadsAStreamThatAnotherProcessIsWriting) {
  const pid_t run = spawn_live_run();
  const fs::path stream = dir_ / "live/run.mcs";
  int status = 0;
  EXPECT_EQ(waitpid(run, &status, WNOHANG), 0) << "the run ended before play could follow it";
  const Result p = magchain("play live/run.mcs --follow --timeout 60");
  EXPECT_EQ(wait_exit(run), 0);
  ASSERT_EQ(p.code, 0) << p.err;
  StateStreamReader r(stream.string());
  ASSERT_TRUE(r.indexed());
  EXPECT_NE(p.out.find("play: " + std::to_string(r.frames()) + " frames (0.." +
                       std::to_string(r.frames() - 1) + ") read, stream closed"),
            std::string::npos)
      << p.out;
  EXPECT_NE(p.out.find("frame " + std::to_string(r.frames() - 1) + " t = "), std::string::npos);
}

TEST_F(Play, FollowStopsAtOnceWhenTheWriterIsKilled) {
  // The same live run, killed with SIGKILL a few frames in; play --follow then reads
  // every whole frame it left and stops because the writer is gone (its lock on the
  // stream went with it), not after the --timeout of 600 s without a new frame.
  const pid_t run = spawn_live_run();
  const fs::path stream = dir_ / "live/run.mcs";
  int status = 0;
  ASSERT_EQ(waitpid(run, &status, WNOHANG), 0) << "the run ended before it was killed";
  ASSERT_EQ(::kill(run, SIGKILL), 0);
  ASSERT_EQ(waitpid(run, &status, 0), run);
  ASSERT_TRUE(WIFSIGNALED(status));
  const Result p = magchain("play live/run.mcs --follow --timeout 600");
  ASSERT_EQ(p.code, 0) << p.err;
  StateStreamReader r(stream.string());
  EXPECT_FALSE(r.indexed());
  ASSERT_GT(r.frames(), 0u);
  EXPECT_NE(p.err.find("its writer is gone and left no index"), std::string::npos) << p.err;
  EXPECT_EQ(p.err.find("--timeout"), std::string::npos) << p.err;
  EXPECT_NE(p.out.find("frame " + std::to_string(r.frames() - 1) + " t = "), std::string::npos)
      << p.out;
  // While a writer has it open, the stream says so.
  {
    magchain::stream::StreamHeader h = r.header();
    magchain::stream::StateStreamWriter w((dir_ / "mine.mcs").string(), h,
                                          magchain::stream::StreamOptions{1});
    StateStreamReader mine((dir_ / "mine.mcs").string());
    EXPECT_TRUE(mine.writer_alive());
    w.close();
    EXPECT_FALSE(mine.writer_alive());
  }
  EXPECT_FALSE(r.writer_alive());
}

TEST_F(Play, SigintClosesTheStreamWithItsIndex) {
  const pid_t run =
      spawn({"run", "quick", "--out", (dir_ / "int").string(), "-q", "--frames", "--frame-every",
             "1", "--size", "320x240", "--set", "time.rotations=1", "--set", "render.movie=false"});
  const fs::path stream = dir_ / "int/run.mcs";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(fs::exists(stream) && fs::file_size(stream) > 4000) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(run, SIGINT);
  EXPECT_EQ(wait_exit(run), 130);
  StateStreamReader r(stream.string());
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(r.warnings().empty());
  const auto summary = nlohmann::json::parse(slurp(dir_ / "int/summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_EQ(summary["stream"]["frames"].get<std::size_t>(), r.frames());
  ASSERT_GT(r.frames(), 2u);
  EXPECT_NO_THROW(r.read(r.frames() - 1));
}

TEST_F(Play, BadStreamsAreRefusedOrPlayedToTheLastGoodFrame) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1").code, 0);
  const std::string good = slurp(dir_ / "run/run.mcs");
  std::vector<FrameEntry> e;
  {
    StateStreamReader r((dir_ / "run/run.mcs").string());
    e = r.entries();
  }
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  };
  std::string magic = good;
  magic[1] ^= 0x55;
  write("magic.mcs", magic);
  const Result m = magchain("play magic.mcs --info");
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("magic.mcs: byte 0: not a magchain state stream"), std::string::npos)
      << m.err;
  // Cut inside frame 4: frames 0..3 play, the warning names frame 4's offset.
  write("cut.mcs", good.substr(0, e[4].offset + 10));
  const Result c = magchain("play cut.mcs --vtk cut");
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("warning: cut.mcs: byte " + std::to_string(e[4].offset) +
                       ": frame 4 is incomplete"),
            std::string::npos)
      << c.err;
  EXPECT_NE(c.out.find("play: 4 frames (0..3) exported"), std::string::npos) << c.out;
  // A flipped byte in frame 3 of a closed stream: frames 0..2 play, the error names its
  // offset, and the exit says the file is bad.
  std::string flip = good;
  flip[e[3].offset + e[3].size / 2] ^= 0x08;
  write("flip.mcs", flip);
  const Result f = magchain("play flip.mcs --vtk flip");
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_NE(
      f.err.find("error: flip.mcs: byte " + std::to_string(e[3].offset) + ": frame 3 is corrupt"),
      std::string::npos)
      << f.err;
  EXPECT_NE(f.out.find("play: 3 frames (0..2) exported"), std::string::npos) << f.out;
  const Result missing = magchain("play nothing.mcs --info");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nothing.mcs: cannot open"), std::string::npos) << missing.err;
}

// Rendering frame K reads frames 0..K-1 too (the theta(t) plot): a corrupt one among them
// is bad input (exit 2) named by the file and its byte offset, as a corrupt frame K is.
TEST_F(Play, CorruptEarlierFrameOfARenderedFrameIsBadInputNamingFileAndOffset) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1").code, 0);
  std::string bad = slurp(dir_ / "run/run.mcs");
  std::vector<FrameEntry> e;
  {
    StateStreamReader r((dir_ / "run/run.mcs").string());
    e = r.entries();
  }
  ASSERT_GE(e.size(), 5u);
  bad[e[2].offset] ^= 0x5a;  // frame 2's zstd magic: no decoder reads past it
  std::ofstream(dir_ / "bad.mcs", std::ios::binary) << bad;
  const std::string named =
      "error: bad.mcs: byte " + std::to_string(e[2].offset) + ": frame 2 is corrupt";
  const Result r = magchain("play bad.mcs --out png --size 160x120 --frame 4");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(read for the theta(t) plot of frame 4); no frame played"),
            std::string::npos)
      << r.err;
  // Frame 4 is there: no "no frame in the selected range" after the error.
  EXPECT_EQ(r.err.find("no frame in the selected range"), std::string::npos) << r.err;
  // The corrupt frame itself, alone: no "(none)".
  const Result alone = magchain("play bad.mcs --vtk vtk --frame 2");
  EXPECT_EQ(alone.code, 2) << alone.err;
  EXPECT_NE(alone.err.find(named), std::string::npos) << alone.err;
  EXPECT_NE(alone.err.find("; no frame played"), std::string::npos) << alone.err;
  EXPECT_EQ(alone.err.find("(none)"), std::string::npos) << alone.err;
}

// --- VTK ---------------------------------------------------------------------------

namespace {

std::vector<std::uint8_t> base64_decode(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    const int v = val(c);
    if (v < 0) continue;  // whitespace, padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

std::string attribute(const std::string& tag, const std::string& name) {
  const auto p = tag.find(" " + name + "=\"");
  if (p == std::string::npos) return "";
  const auto q = p + name.size() + 3;
  return tag.substr(q, tag.find('"', q) - q);
}

// The inline binary DataArrays of a .vtp file, by Name: raw bytes after the UInt64 count.
std::map<std::string, std::vector<std::uint8_t>> data_arrays(const std::string& xml) {
  std::map<std::string, std::vector<std::uint8_t>> arrays;
  std::size_t pos = 0;
  while ((pos = xml.find("<DataArray ", pos)) != std::string::npos) {
    const auto end_tag = xml.find('>', pos);
    const std::string tag = xml.substr(pos, end_tag - pos);
    const auto close = xml.find("</DataArray>", end_tag);
    if (attribute(tag, "format") == "binary") {
      auto bytes = base64_decode(xml.substr(end_tag + 1, close - end_tag - 1));
      std::uint64_t count = 0;
      std::memcpy(&count, bytes.data(), 8);
      EXPECT_EQ(count + 8, bytes.size()) << attribute(tag, "Name");
      arrays[attribute(tag, "Name")] = std::vector<std::uint8_t>(bytes.begin() + 8, bytes.end());
    }
    pos = close;
  }
  return arrays;
}

template <class T>
std::vector<T> as(const std::vector<std::uint8_t>& b) {
  std::vector<T> v(b.size() / sizeof(T));
  std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
  return v;
}

}  // namespace

TEST(Vtk, Base64MatchesKnownEncodings) {
  auto enc = [](const std::string& s) {
    return base64_encode(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

TEST_F(Play, VtkExportHoldsTheFramesPointsAndValues) {
  // An SPH chain of 2 beads, every fluid particle stored.
  std::ofstream(dir_ / "vtk.toml")
      << "name = \"vtk\"\n[beads]\ncount = 2\n[fluid]\nmodel = \"sph\"\ndx = 0.5\n"
         "[box]\nlx = 10\nly = 6\nlz = 10\n[field]\nomega_ratio = 0.8\n[time]\nduration = 1.0\n"
         "[output]\nstream_fluid = \"all\"\n";
  const Result run = magchain("run vtk.toml --out run -q --no-frames");
  ASSERT_EQ(run.code, 0) << run.err;
  const Result p = magchain("play run/run.mcs --vtk vtk");
  ASSERT_EQ(p.code, 0) << p.err;
  StateStreamReader r((dir_ / "run/run.mcs").string());
  ASSERT_GE(r.frames(), 2u);
  const std::size_t k = r.frames() - 1;
  const StreamFrame f = r.read(k);
  const StreamHeader& h = r.header();
  std::size_t bead_particles = 0;
  for (const auto& b : h.bead_particles) bead_particles += b.size();
  ASSERT_GT(bead_particles, 20u);  // about 33 per bead at dx = a/2
  const std::size_t fluid = f.snapshot.fluid->x.size();
  EXPECT_EQ(static_cast<std::int64_t>(fluid), h.fluid_particles);
  const std::size_t n = 2 + bead_particles + fluid;

  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.vtp", k);
  const std::string xml = slurp(dir_ / "vtk" / name);
  // Well formed (Debian's Python XML parser), when Python is there.
  if (std::system("test -x /usr/bin/python3") == 0) {
    const std::string cmd =
        "/usr/bin/python3 -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1]); "
        "m.parse(sys.argv[2])' '" +
        (dir_ / "vtk" / name).string() + "' '" + (dir_ / "vtk/series.pvd").string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  // VTK's own reader (Debian's python3-vtk9, when installed; not a dependency): the
  // same point count and the first bead's position and velocity.
  if (std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") == 0) {
    char expect[256];
    std::snprintf(expect, sizeof expect, "%zu %.17g %.17g", n, f.snapshot.beads.x[0].x(),
                  f.snapshot.beads.v[0].z());
    const std::string py =
        "import sys, vtk\n"
        "r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()\n"
        "d = r.GetOutput()\n"
        "got = '%d %.17g %.17g' % (d.GetNumberOfPoints(), d.GetPoint(0)[0], "
        "d.GetPointData().GetArray('velocity').GetTuple3(0)[2])\n"
        "sys.exit(0 if r.GetErrorCode() == 0 and d.GetNumberOfVerts() == d.GetNumberOfPoints() and "
        "got == sys.argv[2] else 1)\n";
    std::ofstream(dir_ / "check.py") << py;
    const std::string cmd = "/usr/bin/python3 '" + (dir_ / "check.py").string() + "' '" +
                            (dir_ / "vtk" / name).string() + "' '" + expect + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "VTK's vtkXMLPolyDataReader disagrees: " << expect;
  }
  const auto piece =
      xml.substr(xml.find("<Piece "), xml.find('>', xml.find("<Piece ")) - xml.find("<Piece "));
  EXPECT_EQ(attribute(piece, "NumberOfPoints"), std::to_string(n));
  EXPECT_EQ(attribute(piece, "NumberOfVerts"), std::to_string(n));
  auto arrays = data_arrays(xml);
  const auto kind = as<std::int32_t>(arrays["kind"]);
  const auto pts = as<double>(arrays["Points"]);
  const auto vel = as<double>(arrays["velocity"]);
  const auto radius = as<double>(arrays["radius"]);
  const auto ori = as<double>(arrays["orientation"]);
  const auto off = as<std::int64_t>(arrays["offsets"]);
  ASSERT_EQ(kind.size(), n);
  ASSERT_EQ(pts.size(), 3 * n);
  ASSERT_EQ(vel.size(), 3 * n);
  ASSERT_EQ(ori.size(), 4 * n);
  ASSERT_EQ(off.size(), n);
  EXPECT_EQ(off.back(), static_cast<std::int64_t>(n));
  EXPECT_EQ(std::count(kind.begin(), kind.end(), kVtkBead), 2);
  EXPECT_EQ(static_cast<std::size_t>(std::count(kind.begin(), kind.end(), kVtkBeadParticle)),
            bead_particles);
  EXPECT_EQ(static_cast<std::size_t>(std::count(kind.begin(), kind.end(), kVtkFluid)), fluid);
  const auto& b = f.snapshot.beads;
  for (int i = 0; i < 2; ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(pts[3 * i + c], b.x[i][c]);
      EXPECT_EQ(vel[3 * i + c], b.v[i][c]);
    }
    EXPECT_EQ(radius[i], 1.0);
    EXPECT_EQ(ori[4 * i], b.q[i].w());
  }
  // Bead particles sit within the bead's sphere, about its centre.
  for (std::size_t i = 2; i < 2 + bead_particles; ++i) {
    double d0 = 1e9;
    for (int bb = 0; bb < 2; ++bb)
      d0 = std::min(d0, std::hypot(pts[3 * i] - b.x[bb].x(), pts[3 * i + 1] - b.x[bb].y(),
                                   pts[3 * i + 2] - b.x[bb].z()));
    EXPECT_LT(d0, 1.0 + 1e-6);
  }
  const std::size_t first_fluid = 2 + bead_particles;
  for (std::size_t j = 0; j < fluid; j += 97) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(pts[3 * (first_fluid + j) + c], static_cast<double>(f.snapshot.fluid->x[j][c]));
      EXPECT_EQ(vel[3 * (first_fluid + j) + c], static_cast<double>(f.snapshot.fluid->v[j][c]));
    }
  }
  const std::string pvd = slurp(dir_ / "vtk/series.pvd");
  std::size_t datasets = 0;
  for (auto q = pvd.find("<DataSet "); q != std::string::npos; q = pvd.find("<DataSet ", q + 1))
    ++datasets;
  EXPECT_EQ(datasets, r.frames());
  EXPECT_NE(pvd.find(std::string("file=\"") + name + "\""), std::string::npos);
}
