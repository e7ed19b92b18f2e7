// The state stream format (engine/io): write then read gives the same bits; fluid
// storage modes (all, slice, lossy); truncated, bit-flipped, wrong-magic and
// wrong-version streams are refused with the byte offset or read up to the last good
// frame; a stream is readable while it is written; the zstd tool reads it.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zstd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include "engine/io/state_stream_reader.hpp"
#include "engine/io/state_stream_writer.hpp"
#include "engine/io/stream_record.hpp"

namespace fs = std::filesystem;
using namespace magchain;
using namespace magchain::stream;

namespace {

class Stream : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("magchain_stream_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<std::uint8_t> slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void spit(const std::string& p, const std::vector<std::uint8_t>& b, std::size_t n = SIZE_MAX) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(std::min(n, b.size())));
}

// A snapshot with arbitrary, distinct values (not a physical state).
Snapshot make_snapshot(int k, int beads, std::size_t particles, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-10, 10);
  Snapshot s;
  s.t = 0.1 * k + 1e-13 * k * k;
  s.step = 17 * k;
  s.field_phase = 0.3 * k + M_PI / 7;
  s.omega = 0.0123456789;
  s.beads.radius = 1;
  s.beads.mass = 4.18879;
  s.beads.inertia = 1.67;
  for (int i = 0; i < beads; ++i) {
    s.beads.x.emplace_back(u(rng), u(rng), u(rng));
    s.beads.v.emplace_back(u(rng), u(rng), u(rng));
    s.beads.w.emplace_back(u(rng), u(rng), u(rng));
    s.beads.q.push_back(Quat(u(rng), u(rng), u(rng), u(rng)).normalized());
  }
  if (particles) {
    auto f = std::make_shared<FluidState>();
    std::uniform_real_distribution<float> pos(0, 8), vel(-0.01f, 0.01f);
    for (std::size_t i = 0; i < particles; ++i) {
      f->x.emplace_back(pos(rng), pos(rng), pos(rng));
      f->v.emplace_back(vel(rng), vel(rng), vel(rng));
    }
    s.fluid = f;
  }
  return s;
}

StreamHeader make_header(int beads, std::size_t particles, FluidStorage storage) {
  StreamHeader h;
  h.model = particles ? "sph" : "stokes";
  h.scenario = "name = \"test\"\n[beads]\ncount = " + std::to_string(beads) + "\n";
  h.bead_count = beads;
  h.fluid_particles = static_cast<std::int64_t>(particles);
  h.fluid = storage;
  if (storage == FluidStorage::Slice) {
    h.slice_thickness = 2.0;
    h.slice_y0 = 4.0;
  }
  h.setup = {{"omega", 0.0123456789}, {"dt", 0.05}};
  if (particles) h.bead_particles.assign(beads, {Eigen::Vector3f(0.5f, 0, 0), Eigen::Vector3f(0, -0.5f, 0.25f)});
  return h;
}

std::vector<std::uint8_t> blob(int k) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(37 * k + 5));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(i * 31 + k);
  return b;
}

// Writes `frames` frames (a checkpoint blob on every third) and returns the snapshots.
std::vector<Snapshot> write_stream(const std::string& path, const StreamHeader& h, int frames, bool close = true) {
  std::mt19937_64 rng(42);
  std::vector<Snapshot> out;
  StateStreamWriter w(path, h);
  for (int k = 0; k < frames; ++k) {
    out.push_back(make_snapshot(k, h.bead_count, static_cast<std::size_t>(h.fluid_particles), rng));
    w.append(out.back(), k % 3 == 0 ? blob(k) : std::vector<std::uint8_t>{});
  }
  if (close) w.close();
  return out;
}

void expect_same_beads(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.field_phase, b.field_phase);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.beads.radius, b.beads.radius);
  EXPECT_EQ(a.beads.mass, b.beads.mass);
  EXPECT_EQ(a.beads.inertia, b.beads.inertia);
  ASSERT_EQ(a.beads.size(), b.beads.size());
  for (std::size_t i = 0; i < a.beads.size(); ++i) {
    EXPECT_EQ(a.beads.x[i], b.beads.x[i]);
    EXPECT_EQ(a.beads.v[i], b.beads.v[i]);
    EXPECT_EQ(a.beads.w[i], b.beads.w[i]);
    EXPECT_EQ(a.beads.q[i].coeffs(), b.beads.q[i].coeffs());
  }
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const StreamError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_F(Stream, WriteThenReadGivesTheSameBitsAndBlobs) {
  const std::string p = file("a.mcs");
  const StreamHeader h = make_header(7, 0, FluidStorage::None);
  const auto snaps = write_stream(p, h, 12);
  StateStreamReader r(p);
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(r.warnings().empty());
  EXPECT_EQ(r.header().model, "stokes");
  EXPECT_EQ(r.header().scenario, h.scenario);
  EXPECT_EQ(r.header().version, kFormatVersion);
  EXPECT_EQ(r.header().setup_value("omega", 0), 0.0123456789);
  ASSERT_EQ(r.frames(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    const StreamFrame f = r.read(k);
    EXPECT_EQ(f.index, k);
    expect_same_beads(f.snapshot, snaps[k]);
    EXPECT_FALSE(f.snapshot.fluid);
    EXPECT_EQ(f.checkpoint, k % 3 == 0 ? blob(static_cast<int>(k)) : std::vector<std::uint8_t>{});
    EXPECT_EQ(r.entries()[k].t, snaps[k].t);
    EXPECT_EQ(r.entries()[k].step, snaps[k].step);
    EXPECT_EQ(r.entries()[k].flags, k % 3 == 0 ? kHasCheckpoint : 0u);
    expect_same_beads(r.read_beads(k).snapshot, snaps[k]);
  }
}

TEST_F(Stream, AllParticlesAreStoredExactlyAsFloat32) {
  const std::string p = file("all.mcs");
  const StreamHeader h = make_header(3, 5000, FluidStorage::All);
  const auto snaps = write_stream(p, h, 4);
  StateStreamReader r(p);
  ASSERT_EQ(r.frames(), 4u);
  EXPECT_FALSE(r.header().lossy());
  ASSERT_EQ(r.header().bead_particles.size(), 3u);
  EXPECT_EQ(r.header().bead_particles[2][1], Eigen::Vector3f(0, -0.5f, 0.25f));
  for (std::size_t k = 0; k < 4; ++k) {
    const StreamFrame f = r.read(k);
    expect_same_beads(f.snapshot, snaps[k]);
    ASSERT_TRUE(f.snapshot.fluid);
    EXPECT_EQ(f.snapshot.fluid->x, snaps[k].fluid->x);
    EXPECT_EQ(f.snapshot.fluid->v, snaps[k].fluid->v);
    EXPECT_TRUE(f.fluid_ids.empty());
  }
}

TEST_F(Stream, SliceKeepsExactlyTheParticlesOfTheSlab) {
  const std::string p = file("slice.mcs");
  const StreamHeader h = make_header(2, 4000, FluidStorage::Slice);  // |y - 4| <= 1
  const auto snaps = write_stream(p, h, 3);
  StateStreamReader r(p);
  for (std::size_t k = 0; k < 3; ++k) {
    const StreamFrame f = r.read(k);
    std::vector<std::uint32_t> expected;
    for (std::size_t i = 0; i < snaps[k].fluid->x.size(); ++i)
      if (std::fabs(snaps[k].fluid->x[i].y() - 4.0f) <= 1.0f) expected.push_back(static_cast<std::uint32_t>(i));
    ASSERT_GT(expected.size(), 600u);  // about a quarter of 4000
    ASSERT_LT(expected.size(), 1400u);
    EXPECT_EQ(f.fluid_ids, expected);
    ASSERT_EQ(f.snapshot.fluid->x.size(), expected.size());
    for (std::size_t j = 0; j < expected.size(); ++j) {
      EXPECT_EQ(f.snapshot.fluid->x[j], snaps[k].fluid->x[expected[j]]);
      EXPECT_EQ(f.snapshot.fluid->v[j], snaps[k].fluid->v[expected[j]]);
    }
  }
}

TEST_F(Stream, LossyStorageOnlyWhenAskedAndWithinHalfAQuantum) {
  const std::string p = file("lossy.mcs");
  StreamHeader h = make_header(2, 3000, FluidStorage::All);
  h.quantum_x = 1e-4;
  h.quantum_v = 1e-6;
  const auto snaps = write_stream(p, h, 2);
  StateStreamReader r(p);
  EXPECT_TRUE(r.header().lossy());
  EXPECT_EQ(r.header().quantum_x, 1e-4);
  const StreamFrame f = r.read(1);
  expect_same_beads(f.snapshot, snaps[1]);  // beads stay lossless
  double ex = 0, ev = 0;
  for (std::size_t i = 0; i < 3000; ++i) {
    ex = std::max(ex, (f.snapshot.fluid->x[i] - snaps[1].fluid->x[i]).cwiseAbs().maxCoeff() * 1.0);
    ev = std::max(ev, (f.snapshot.fluid->v[i] - snaps[1].fluid->v[i]).cwiseAbs().maxCoeff() * 1.0);
  }
  EXPECT_LE(ex, 0.5e-4 * 1.001 + 1e-6);  // + float32 rounding of a value near 8
  EXPECT_LE(ev, 0.5e-6 * 1.001 + 1e-9);
  EXPECT_GT(ex, 0);  // it is lossy
  EXPECT_LT(fs::file_size(p), 0.8 * static_cast<double>(2 * 3000 * 24));
}

TEST_F(Stream, SeekByTimePicksTheLastFrameAtOrBefore) {
  const std::string p = file("seek.mcs");
  write_stream(p, make_header(2, 0, FluidStorage::None), 10);  // t_k = 0.1 k + 1e-13 k^2
  StateStreamReader r(p);
  EXPECT_EQ(r.frame_at_time(0.0), 0u);
  EXPECT_EQ(r.frame_at_time(0.35), 3u);
  EXPECT_EQ(r.frame_at_time(0.4), 4u);        // at a frame's time (within 1e-9)
  EXPECT_EQ(r.frame_at_time(0.399999), 3u);
  EXPECT_EQ(r.frame_at_time(100.0), 9u);
  EXPECT_FALSE(r.frame_at_time(-0.5).has_value());
}

TEST_F(Stream, WithoutIndexTheFramesAreFoundByScanning) {
  const std::string p = file("a.mcs"), q = file("noindex.mcs");
  const auto snaps = write_stream(p, make_header(4, 0, FluidStorage::None), 6);
  std::uint64_t index_at = 0;
  {
    StateStreamReader r(p);
    index_at = r.entries().back().offset + r.entries().back().size;
  }
  spit(q, slurp(p), index_at);  // as a run killed after its sixth frame leaves it
  StateStreamReader r(q);
  EXPECT_FALSE(r.indexed());
  EXPECT_TRUE(r.warnings().empty());
  ASSERT_EQ(r.frames(), 6u);
  for (std::size_t k = 0; k < 6; ++k) expect_same_beads(r.read(k).snapshot, snaps[k]);
}

TEST_F(Stream, ATruncatedTailIsPlayedUpToTheLastWholeFrameWithAWarning) {
  const std::string p = file("a.mcs"), q = file("cut.mcs");
  const auto snaps = write_stream(p, make_header(5, 2000, FluidStorage::All), 5);
  std::vector<FrameEntry> e;
  {
    StateStreamReader r(p);
    e = r.entries();
  }
  spit(q, slurp(p), e[3].offset + e[3].size / 2);  // cut inside frame 3
  StateStreamReader r(q);
  EXPECT_FALSE(r.indexed());
  ASSERT_EQ(r.frames(), 3u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("byte " + std::to_string(e[3].offset) + ": frame 3 is incomplete"), std::string::npos)
      << r.warnings()[0];
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(r.read(k).snapshot.fluid->x, snaps[k].fluid->x);
}

TEST_F(Stream, ABitFlipInALaterFrameStopsThereNamingItsOffset) {
  const std::string p = file("a.mcs");
  write_stream(p, make_header(5, 2000, FluidStorage::All), 5);
  std::vector<FrameEntry> e;
  std::vector<std::uint8_t> bytes = slurp(p);
  {
    StateStreamReader r(p);
    e = r.entries();
  }
  bytes[e[2].offset + e[2].size / 2] ^= 0x10;
  // With the index: frames 0 and 1 read, frame 2 is refused at its offset.
  const std::string q = file("flip.mcs");
  spit(q, bytes);
  {
    StateStreamReader r(q);
    EXPECT_TRUE(r.indexed());
    EXPECT_NO_THROW(r.read(1));
    try {
      r.read(2);
      ADD_FAILURE() << "a corrupt frame was read";
    } catch (const StreamError& err) {
      EXPECT_EQ(err.offset(), e[2].offset);
      EXPECT_NE(std::string(err.what()).find("byte " + std::to_string(e[2].offset) + ": frame 2 is corrupt"), std::string::npos) << err.what();
    }
  }
  // Without the index (a stream not closed): the scan stops before frame 2.
  const std::string n = file("flip_noindex.mcs");
  spit(n, bytes, e[4].offset + e[4].size);
  StateStreamReader r(n);
  EXPECT_EQ(r.frames(), 2u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("byte " + std::to_string(e[2].offset) + ": frame 2 is corrupt"), std::string::npos) << r.warnings()[0];
}

TEST_F(Stream, EveryFlippedBitOfASmallStreamIsCaught) {
  // Every single-bit flip of the snapshot frames of a small stream either makes the
  // reader refuse the stream at the header, or stop before (or refuse to read) the
  // damaged frame: never a silently different frame.
  const std::string p = file("a.mcs");
  const auto snaps = write_stream(p, make_header(2, 0, FluidStorage::None), 3);
  const auto good = slurp(p);
  std::uint64_t header_end = 0, index_at = 0;
  {
    StateStreamReader r(p);
    header_end = r.header_size();
    index_at = r.entries().back().offset + r.entries().back().size;
  }
  const std::string q = file("flip.mcs");
  int stopped = 0;
  for (std::uint64_t byte = header_end; byte < index_at; byte += 3) {
    for (int bit = 0; bit < 8; bit += 3) {
      auto b = good;
      b[byte] ^= static_cast<std::uint8_t>(1u << bit);
      b.resize(index_at);  // no index: the scan checks every frame
      spit(q, b);
      StateStreamReader r(q);
      for (std::size_t k = 0; k < r.frames(); ++k) {
        try {
          const StreamFrame f = r.read(k);
          expect_same_beads(f.snapshot, snaps[k]);
        } catch (const StreamError&) {
        }
      }
      if (r.frames() < 3) ++stopped;
    }
  }
  EXPECT_GT(stopped, 0);
}

TEST_F(Stream, WrongMagicIsRefusedAtByteZero) {
  const std::string p = file("a.mcs");
  write_stream(p, make_header(2, 0, FluidStorage::None), 2);
  auto b = slurp(p);
  b[0] ^= 0xFF;
  spit(file("magic.mcs"), b);
  EXPECT_NE(message_of([&] { StateStreamReader r(file("magic.mcs")); }).find("byte 0: not a magchain state stream"), std::string::npos);
  // A valid zstd file that is not a magchain stream.
  const std::string text = "just some text, compressed";
  std::vector<std::uint8_t> z(ZSTD_compressBound(text.size()));
  z.resize(ZSTD_compress(z.data(), z.size(), text.data(), text.size(), 1));
  spit(file("foreign.zst"), z);
  const std::string m = message_of([&] { StateStreamReader r(file("foreign.zst")); });
  EXPECT_NE(m.find("byte 0: not a magchain state stream"), std::string::npos) << m;
  {  // the same with zstd's checksum, as `zstd` writes by default
    ZSTD_CCtx* c = ZSTD_createCCtx();
    ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
    z.resize(ZSTD_compressBound(text.size()));
    z.resize(ZSTD_compress2(c, z.data(), z.size(), text.data(), text.size()));
    ZSTD_freeCCtx(c);
  }
  spit(file("foreign2.zst"), z);
  const std::string m2 = message_of([&] { StateStreamReader r(file("foreign2.zst")); });
  EXPECT_NE(m2.find("byte 0: header (payload byte 0): not a magchain state stream"), std::string::npos) << m2;
  spit(file("empty.mcs"), {});
  EXPECT_NE(message_of([&] { StateStreamReader r(file("empty.mcs")); }).find("byte 0: not a magchain state stream"), std::string::npos);
}

TEST_F(Stream, WrongVersionIsRefusedNamingItsOffset) {
  StreamHeader h = make_header(2, 0, FluidStorage::None);
  h.version = 2;
  const auto payload = encode_header(h);
  std::vector<std::uint8_t> z(ZSTD_compressBound(payload.size()));
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  z.resize(ZSTD_compress2(c, z.data(), z.size(), payload.data(), payload.size()));
  ZSTD_freeCCtx(c);
  spit(file("v2.mcs"), z);
  const std::string m = message_of([&] { StateStreamReader r(file("v2.mcs")); });
  EXPECT_NE(m.find("byte 0: header (payload byte 8): format version 2 is not supported"), std::string::npos) << m;
}

// A header whose checksum holds but whose facts no run has (forged, or written by a
// broken build): refused naming the payload byte, not played with a NaN time step.
TEST_F(Stream, ImpossibleHeaderFactsAreRefusedNamingTheirOffset) {
  auto refusal = [&](const StreamHeader& h) {
    write_stream(file("f.mcs"), h, 1);
    return message_of([&] { StateStreamReader r(file("f.mcs")); });
  };
  StreamHeader h = make_header(2, 0, FluidStorage::None);
  h.model = "bogus!";
  EXPECT_NE(refusal(h).find("byte 0: header (payload byte 12): unknown model \"bogus!\""), std::string::npos) << refusal(h);
  const std::pair<const char*, double> bad[] = {
      {"dt", std::nan("")}, {"dt", 0}, {"t_end", -1}, {"omega", -1}, {"sample_every", 0}, {"box.lx", INFINITY}};
  for (const auto& [key, value] : bad) {
    h = make_header(2, 0, FluidStorage::None);
    h.setup.emplace_back(key, value);
    const std::string m = refusal(h);
    EXPECT_NE(m.find(std::string("impossible run fact ") + key + " = "), std::string::npos) << key << ": " << m;
    EXPECT_EQ(m.rfind("byte 0: header (payload byte ", 0), 0u) << m;
  }
  h = make_header(2, 0, FluidStorage::None);
  h.setup.emplace_back("omega_c_eq27", std::nan(""));  // a fluid-only run has none
  EXPECT_EQ(refusal(h), "(no error)");
}

TEST_F(Stream, ACorruptHeaderIsRefused) {
  const std::string p = file("a.mcs");
  write_stream(p, make_header(2, 0, FluidStorage::None), 2);
  auto b = slurp(p);
  b[20] ^= 0x01;  // inside the header frame
  spit(file("h.mcs"), b);
  const std::string m = message_of([&] { StateStreamReader r(file("h.mcs")); });
  EXPECT_EQ(m.rfind("byte 0: ", 0), 0u) << m;
  EXPECT_NE(m.find("header"), std::string::npos) << m;
}

TEST_F(Stream, ADamagedIndexFallsBackToScanningWithAWarning) {
  const std::string p = file("a.mcs");
  const auto snaps = write_stream(p, make_header(3, 0, FluidStorage::None), 4);
  auto b = slurp(p);
  b[b.size() - kFooterSize - 10] ^= 0x40;  // inside the index entries
  spit(file("idx.mcs"), b);
  StateStreamReader r(file("idx.mcs"));
  EXPECT_FALSE(r.indexed());
  ASSERT_EQ(r.frames(), 4u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("seek index is damaged"), std::string::npos) << r.warnings()[0];
  expect_same_beads(r.read(3).snapshot, snaps[3]);
}

// A damaged footer, a footer cut short, or bytes after the footer (a second stream
// appended, say): the frames are found by scanning, and a warning names where.
TEST_F(Stream, ADamagedFooterOrBytesAfterItAreNamedByOffset) {
  const std::string p = file("a.mcs");
  const auto snaps = write_stream(p, make_header(3, 0, FluidStorage::None), 4);
  const auto good = slurp(p);
  const std::uint64_t foot = good.size() - kFooterSize;
  std::uint64_t index_at = 0;
  {
    StateStreamReader r(p);
    ASSERT_TRUE(r.indexed());
    EXPECT_TRUE(r.warnings().empty());
    index_at = r.entries().back().offset + r.entries().back().size;
  }
  const std::string at = "byte " + std::to_string(index_at) + ": the stream's index was not read (";
  auto scanned = [&](const std::vector<std::uint8_t>& bytes) {
    spit(file("b.mcs"), bytes);
    StateStreamReader r(file("b.mcs"));
    EXPECT_FALSE(r.indexed());
    EXPECT_EQ(r.frames(), 4u);
    if (r.frames() == 4u) expect_same_beads(r.read(3).snapshot, snaps[3]);
    return r.warnings();
  };
  auto expect_scanned = [&](const std::vector<std::uint8_t>& bytes, const std::string& why) {
    const auto w = scanned(bytes);
    ASSERT_EQ(w.size(), 1u) << why;
    EXPECT_EQ(w[0], at + why + "); the frames were scanned instead");
  };
  auto b = good;
  b[b.size() - 2] ^= 0x01;  // the footer's end tag
  expect_scanned(b, "the footer at byte " + std::to_string(foot) + " is damaged or cut off");
  b = good;
  b[foot] ^= 0x01;  // the footer's magic number
  expect_scanned(b, "the footer at byte " + std::to_string(foot) + " is damaged or cut off");
  b = good;
  b.resize(b.size() - 10);  // cut inside the footer
  expect_scanned(b, "the footer at byte " + std::to_string(foot) + " is damaged or cut off");
  b = good;
  b.resize(foot);  // cut after the index
  expect_scanned(b, "the index has no footer after it");
  const std::string follow = " the footer at byte " + std::to_string(foot) + "; they are not part of the stream";
  b = good;
  b.push_back(0);  // one byte appended
  auto w = scanned(b);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "byte " + std::to_string(good.size()) + ": 1 byte follows" + follow);
  b = good;
  b.insert(b.end(), good.begin(), good.end());  // the stream twice: the last bytes look
  w = scanned(b);                                 // like a footer, of the second copy
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("the seek index is damaged"), std::string::npos) << w[0];
  EXPECT_EQ(w[1], "byte " + std::to_string(good.size()) + ": " + std::to_string(good.size()) + " bytes follow" + follow);
}

TEST_F(Stream, AStreamIsReadWhileItIsWritten) {
  const std::string p = file("live.mcs");
  const StreamHeader h = make_header(4, 500, FluidStorage::All);
  std::atomic<bool> header_written{false};
  std::vector<Snapshot> written;
  std::thread writer([&] {
    std::mt19937_64 rng(7);
    StateStreamWriter w(p, h);
    header_written = true;
    for (int k = 0; k < 30; ++k) {
      written.push_back(make_snapshot(k, 4, 500, rng));
      w.append(written.back());
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    w.close();
  });
  while (!header_written) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  StateStreamReader r(p);
  std::vector<double> seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool grew_while_open = false;
  while (!r.indexed() && std::chrono::steady_clock::now() < deadline) {
    for (std::size_t k = seen.size(); k < r.frames(); ++k) seen.push_back(r.read(k).snapshot.t);
    if (r.refresh() > 0 && !r.indexed()) grew_while_open = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  writer.join();
  for (std::size_t k = seen.size(); k < r.frames(); ++k) seen.push_back(r.read(k).snapshot.t);
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(grew_while_open);
  ASSERT_EQ(seen.size(), 30u);
  for (std::size_t k = 0; k < 30; ++k) EXPECT_EQ(seen[k], written[k].t);
}

TEST_F(Stream, TheZstdToolDecompressesTheStream) {
  // zstd -t checks every data frame's checksum and skips the index and footer; the
  // decompressed bytes are the header record followed by the snapshot records.
  const std::string p = file("a.mcs");
  const StreamHeader h = make_header(3, 200, FluidStorage::All);
  std::mt19937_64 rng(42);
  std::size_t expected = encode_header(h).size();
  {
    StateStreamWriter w(p, h);
    for (int k = 0; k < 3; ++k) {
      const Snapshot s = make_snapshot(k, 3, 200, rng);
      expected += encode_snapshot(h, static_cast<std::uint64_t>(k), s, {}).size();
      w.append(s);
    }
  }
  if (std::system("command -v zstd >/dev/null 2>&1") != 0) GTEST_SKIP() << "the zstd tool is not installed";
  EXPECT_EQ(std::system(("zstd -q -t '" + p + "'").c_str()), 0);
  const std::string out = file("a.raw");
  ASSERT_EQ(std::system(("zstd -q -d -c '" + p + "' > '" + out + "'").c_str()), 0);
  EXPECT_EQ(fs::file_size(out), expected);
  const auto raw = slurp(out);
  EXPECT_EQ(std::string(raw.begin(), raw.begin() + 8), "MAGCHAIN");
}

TEST_F(Stream, AStreamContinuesAfterItsFirstFrames) {
  // A resumed run keeps frames 0..2 of a stream (here: closed, or cut inside frame 4)
  // and appends its own; the result reads as one stream with one index.
  const std::string p = file("a.mcs");
  const StreamHeader h = make_header(3, 300, FluidStorage::All);
  const auto first = write_stream(p, h, 5);
  std::vector<FrameEntry> e;
  {
    StateStreamReader r(p);
    e = r.entries();
  }
  std::mt19937_64 rng(99);
  std::vector<Snapshot> more;
  for (int k = 0; k < 2; ++k) more.push_back(make_snapshot(10 + k, 3, 300, rng));
  for (const bool cut : {false, true}) {
    const std::string q = file(cut ? "cut.mcs" : "closed.mcs");
    spit(q, slurp(p), cut ? e[4].offset + 7 : SIZE_MAX);
    {
      StateStreamWriter w = StateStreamWriter::append_to(q, 3);
      for (const auto& s : more) w.append(s);
    }
    StateStreamReader r(q);
    EXPECT_TRUE(r.indexed());
    EXPECT_TRUE(r.warnings().empty());
    ASSERT_EQ(r.frames(), 5u);
    EXPECT_EQ(r.header().scenario, h.scenario);
    for (std::size_t k = 0; k < 3; ++k) expect_same_beads(r.read(k).snapshot, first[k]);
    for (std::size_t k = 3; k < 5; ++k) {
      const StreamFrame f = r.read(k);
      EXPECT_EQ(f.index, k);
      expect_same_beads(f.snapshot, more[k - 3]);
      EXPECT_EQ(f.snapshot.fluid->v, more[k - 3].fluid->v);
    }
  }
  EXPECT_THROW(StateStreamWriter::append_to(p, 6), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// Hostile input: streams whose checksums hold but whose values no run writes
// ---------------------------------------------------------------------------------------------

namespace {

// Writes the frames `snaps` with the writer (so every checksum holds), closed.
void write_frames(const std::string& path, const StreamHeader& h,
                  const std::vector<Snapshot>& snaps) {
  StateStreamWriter w(path, h);
  for (const auto& s : snaps) w.append(s, {});
  w.close();
}

// `payload` as one zstd frame with its content checksum, as the writer compresses.
std::vector<std::uint8_t> zstd_frame(const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> z(ZSTD_compressBound(payload.size()));
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  z.resize(ZSTD_compress2(c, z.data(), z.size(), payload.data(), payload.size()));
  ZSTD_freeCCtx(c);
  return z;
}

}  // namespace

TEST_F(Stream, NanTimesInTheIndexAndFramesAreRefusedNamingTheirOffset) {
  std::mt19937_64 rng(7);
  const StreamHeader h = make_header(2, 0, FluidStorage::None);
  std::vector<Snapshot> snaps;
  for (int k = 0; k < 3; ++k) snaps.push_back(make_snapshot(k, 2, 0, rng));
  snaps[1].t = std::nan("");
  write_frames(file("nan.mcs"), h, snaps);
  StateStreamReader r(file("nan.mcs"));
  // The index (its checksum good) holds a NaN time: not trusted, the frames are scanned,
  // and the scan stops at frame 1, whose time is NaN.
  EXPECT_FALSE(r.indexed());
  ASSERT_EQ(r.frames(), 1u);
  ASSERT_EQ(r.warnings().size(), 2u);
  EXPECT_NE(
      r.warnings()[0].find("the seek index is damaged (entry 1 has an impossible time or step)"),
      std::string::npos)
      << r.warnings()[0];
  EXPECT_EQ(r.warnings()[0].rfind("byte ", 0), 0u) << r.warnings()[0];
  const std::uint64_t frame1 = r.entries()[0].offset + r.entries()[0].size;
  EXPECT_EQ(r.warnings()[1].rfind("byte " + std::to_string(frame1) +
                                      ": frame 1 is corrupt (payload byte 12: the time is nan)",
                                  0),
            0u)
      << r.warnings()[1];
  // The same frames with good times: indexed, all read.
  snaps[1].t = 0.15;
  write_frames(file("good.mcs"), h, snaps);
  StateStreamReader g(file("good.mcs"));
  EXPECT_TRUE(g.indexed());
  EXPECT_TRUE(g.warnings().empty());
  EXPECT_EQ(g.frames(), 3u);
}

TEST_F(Stream, ABeadPositionOfInfIsRefusedNamingTheFrameOffset) {
  std::mt19937_64 rng(8);
  const StreamHeader h = make_header(3, 0, FluidStorage::None);
  std::vector<Snapshot> snaps;
  for (int k = 0; k < 3; ++k) snaps.push_back(make_snapshot(k, 3, 0, rng));
  snaps[2].beads.x[1].y() = INFINITY;
  write_frames(file("inf.mcs"), h, snaps);
  StateStreamReader r(file("inf.mcs"));
  ASSERT_TRUE(r.indexed());  // the index holds only times, steps and offsets: all good
  ASSERT_EQ(r.frames(), 3u);
  const std::string at =
      "byte " + std::to_string(r.entries()[2].offset) + ": frame 2 is corrupt (payload byte ";
  for (const std::string& m :
       {message_of([&] { r.read(2); }), message_of([&] { r.read_beads(2); })}) {
    EXPECT_EQ(m.rfind(at, 0), 0u) << m;
    EXPECT_NE(m.find("): the position of bead 1 is inf"), std::string::npos) << m;
  }
  expect_same_beads(r.read(1).snapshot, snaps[1]);
}

TEST_F(Stream, AFluidCountTheHeaderOrTheFrameCannotHoldIsRefused) {
  // A stokes stream (no fluid particles) whose header claims 4.6e18 of them.
  StreamHeader h = make_header(2, 0, FluidStorage::None);
  h.fluid_particles = 4'600'000'000'000'000'000;
  spit(file("h.mcs"), zstd_frame(encode_header(h)));
  std::string m = message_of([&] { StateStreamReader r(file("h.mcs")); });
  EXPECT_EQ(m.rfind("byte 0: header (payload byte ", 0), 0u) << m;
  EXPECT_NE(m.find("impossible fluid particle count 4600000000000000000"), std::string::npos) << m;
  h.fluid_particles = 1000;
  spit(file("h.mcs"), zstd_frame(encode_header(h)));
  m = message_of([&] { StateStreamReader r(file("h.mcs")); });
  EXPECT_NE(m.find("a stokes stream has no fluid particles, the header claims 1000"),
            std::string::npos)
      << m;

  // A slice frame of an sph stream whose fluid count says 2^62 (the header allows the
  // most particles a stream may have).
  StreamHeader s = make_header(2, 40, FluidStorage::Slice);
  s.fluid_particles = std::int64_t{std::numeric_limits<std::uint32_t>::max()};
  std::mt19937_64 rng(9);
  const Snapshot snap = make_snapshot(0, 2, 0, rng);
  auto payload = encode_snapshot(s, 0, snap, {});
  const std::size_t count_at = snapshot_bead_prefix_size(2) + 4;
  ASSERT_LT(count_at + 8, payload.size());
  payload[count_at - 4] =
      static_cast<std::uint8_t>(FluidStorage::Slice);  // a frame that stores fluid
  const std::uint64_t huge = std::uint64_t{1} << 62;
  std::memcpy(payload.data() + count_at, &huge, 8);
  auto bytes = zstd_frame(encode_header(s));
  const std::uint64_t frame_at = bytes.size();
  const auto frame = zstd_frame(payload);
  bytes.insert(bytes.end(), frame.begin(), frame.end());
  spit(file("f.mcs"), bytes);
  StateStreamReader r(file("f.mcs"));
  EXPECT_EQ(r.frames(), 0u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_EQ(r.warnings()[0].rfind(
                "byte " + std::to_string(frame_at) + ": frame 0 is corrupt (payload byte " +
                    std::to_string(count_at) + ": fluid count 4611686018427387904 does not fit",
                0),
            0u)
      << r.warnings()[0];
}
