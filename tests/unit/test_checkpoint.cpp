// Exact checkpoints (engine/checkpoint.hpp): run K steps, checkpoint, run M more (state
// A); a fresh simulation from the same parameters restored from the checkpoint and run
// M steps (state B) must equal A bit for bit, compared array by array with memcmp (not
// through the checkpoint code). For stokes (overdamped, inertial), rpy and sph with beads,
// with the checkpoint between neighbour-list rebuilds and after set_omega; a resumed
// chain run reports the same breakups and summary; damaged blobs are refused with the
// byte offset and leave the simulation as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "engine/chain_run.hpp"
#include "engine/checkpoint.hpp"
#include "engine/models/sph_model.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;

namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_state(const Simulation& a, const Simulation& b) {
  const SimState &sa = a.state(), &sb = b.state();
  EXPECT_EQ(sa.step, sb.step);
  EXPECT_TRUE(same_bits(sa.t, sb.t)) << sa.t << " vs " << sb.t;
  EXPECT_TRUE(same_bits(sa.field_phase, sb.field_phase)) << sa.field_phase << " vs " << sb.field_phase;
  EXPECT_TRUE(same_bits(a.omega(), b.omega()));
  EXPECT_TRUE(same_bits(sa.beads.x, sb.beads.x)) << "bead positions";
  EXPECT_TRUE(same_bits(sa.beads.v, sb.beads.v)) << "bead velocities";
  EXPECT_TRUE(same_bits(sa.beads.w, sb.beads.w)) << "bead angular velocities";
  EXPECT_TRUE(same_bits(sa.beads.q, sb.beads.q)) << "bead orientations";
  EXPECT_EQ(a.stats().substeps, b.stats().substeps);
  EXPECT_EQ(a.stats().sweeps, b.stats().sweeps);
}

void expect_same_particles(const SphModel& a, const SphModel& b) {
  const auto &qa = a.particles(), &qb = b.particles();
  EXPECT_TRUE(same_bits(qa.x, qb.x) && same_bits(qa.y, qb.y) && same_bits(qa.z, qb.z)) << "positions";
  EXPECT_TRUE(same_bits(qa.vx, qb.vx) && same_bits(qa.vy, qb.vy) && same_bits(qa.vz, qb.vz)) << "velocities";
  EXPECT_TRUE(same_bits(qa.ax, qb.ax) && same_bits(qa.ay, qb.ay) && same_bits(qa.az, qb.az)) << "accelerations";
  EXPECT_TRUE(same_bits(qa.d, qb.d) && same_bits(qa.p, qb.p)) << "densities, pressures";
  EXPECT_TRUE(same_bits(qa.id, qb.id)) << "particle order";
  EXPECT_TRUE(same_bits(qa.bead, qb.bead)) << "bead membership";
  EXPECT_EQ(a.list_builds(), b.list_builds());
  ASSERT_EQ(a.beads().size(), b.beads().size());
  for (std::size_t k = 0; k < a.beads().size(); ++k) {
    const auto &A = a.beads()[k], &B = b.beads()[k];
    EXPECT_EQ(A.com, B.com);
    EXPECT_EQ(A.q.coeffs(), B.q.coeffs());
    EXPECT_EQ(A.L, B.L);
    EXPECT_EQ(A.omega, B.omega);
    EXPECT_EQ(A.v, B.v);
    EXPECT_EQ(A.force, B.force);
    EXPECT_EQ(A.members, B.members);
  }
}

void expect_same_list(const SphModel& a, const SphModel& b) {
  const auto &la = a.neighbour_list(), &lb = b.neighbour_list();
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(a.particles().size()); ++i) {
    ASSERT_EQ(la.count(i), lb.count(i)) << "particle " << i;
    ASSERT_TRUE(std::equal(la.neighbours().begin() + la.begin(i), la.neighbours().begin() + la.end(i),
                           lb.neighbours().begin() + lb.begin(i)))
        << "neighbours of particle " << i;
  }
}

void steps(Simulation& s, int n) {
  for (int k = 0; k < n; ++k) s.step();
}

// K steps, (omega changed after k_omega of them), checkpoint, M steps: A. Fresh + restore + M: B.
void check_resume(const Params& p, int K, int M, int k_omega = -1, double omega_factor = 1.0) {
  auto a = make_simulation(p);
  for (int k = 0; k < K; ++k) {
    if (k == k_omega) a->set_omega(a->omega() * omega_factor);
    a->step();
  }
  const auto blob = save_checkpoint(*a);
  steps(*a, M);
  auto b = make_simulation(p);
  restore_checkpoint(*b, blob.data(), blob.size());
  EXPECT_EQ(b->state().step, K);
  steps(*b, M);
  expect_same_state(*a, *b);
  EXPECT_EQ(save_checkpoint(*a), save_checkpoint(*b));
}

Params sph_pair() {
  // Two beads 0.2 a apart in a 6^3 box at dx = a/2 (1 728 particles), with dipole forces,
  // repulsion and lubrication, in a uniform flow (which the beads do not stop: momentum
  // is conserved) fast enough to rebuild the neighbour list every few steps and to
  // reorder the particles every second build.
  Params p = scenes::sph_beads(6, 6, 6, 0.5, 1e9, {Vec3(-1.1, 0.05, 0), Vec3(1.1, -0.05, 0.02)});
  p.magnetic.enabled = true;
  p.repulsion.enabled = true;
  p.lubrication.enabled = true;
  p.field.omega = 0.02;
  p.field.phase = 0.4;
  p.flow.initial = "uniform";
  p.flow.velocity = 0.19;  // Mach 0.095 (the loader allows up to 0.1)
  p.flow.force_direction = Vec3(1, 0.4, 0.2);
  p.fluid.reorder_every = 2;
  p.fluid.threads = 2;
  return p;
}

}  // namespace

TEST(Checkpoint, StokesOverdampedResumesWithTheSameBits) {
  check_resume(scenes::paper_chain(7, 1.6, 0.5), 613, 900);
}

TEST(Checkpoint, RpyResumesWithTheSameBits) {
  Params p = scenes::paper_chain(7, 2.0, 0.5);
  p.fluid.model = "rpy";
  check_resume(p, 613, 900);
}

TEST(Checkpoint, StokesInertialResumesWithTheSameBits) {
  check_resume(scenes::paper_chain(5, 1.6, 0.3, "inertial"), 411, 500);
}

TEST(Checkpoint, AFrequencyChangedBySetOmegaIsKeptAndThePhaseStaysContinuous) {
  const Params p = scenes::paper_chain(7, 1.6, 0.5);
  check_resume(p, 500, 400, 300, 1.37);
  // And the restored simulation runs at the new omega, the phase continuing from there.
  auto a = make_simulation(p);
  steps(*a, 300);
  const double w = a->omega() * 1.37;
  a->set_omega(w);
  steps(*a, 200);
  const auto blob = save_checkpoint(*a);
  auto b = make_simulation(p);
  restore_checkpoint(*b, blob.data(), blob.size());
  EXPECT_EQ(b->omega(), w);
  const double phase = b->state().field_phase;
  b->step();
  EXPECT_EQ(b->state().field_phase, phase + w * b->setup().dt);
}

TEST(Checkpoint, SphWithBeadsResumesWithTheSameBitsBetweenListRebuilds) {
  const Params p = sph_pair();
  // Where the rebuilds fall: a checkpoint step K with no rebuild at K - 1, K or K + 1,
  // after at least one reordering build, and rebuilds (and a reordering) after it.
  auto probe = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*probe);
  std::vector<std::int64_t> builds{m.list_builds()};
  for (int k = 0; k < 60; ++k) {
    probe->step();
    builds.push_back(m.list_builds());
  }
  int K = -1;
  for (int k = 20; k + 1 < 40; ++k)
    if (builds[k - 1] == builds[k] && builds[k] == builds[k + 1] && builds[k] >= 3) {
      K = k;
      break;
    }
  ASSERT_GT(K, 0) << "no step between rebuilds";
  const int M = 60 - K;
  ASSERT_GE(builds[60] - builds[K], 3) << "too few rebuilds after the checkpoint";

  auto a = make_simulation(p);
  steps(*a, K - 5);
  a->set_omega(a->omega() * 2.5);
  steps(*a, 5);
  const auto blob = save_checkpoint(*a);
  auto b = make_simulation(p);
  restore_checkpoint(*b, blob.data(), blob.size());
  const auto &ma = dynamic_cast<SphModel&>(*a), &mb = dynamic_cast<SphModel&>(*b);
  expect_same_particles(ma, mb);
  expect_same_list(ma, mb);  // rebuilt from the build-time positions: the same list
  for (int k = 0; k < M; ++k) {
    const auto before = ma.list_builds();
    a->step();
    b->step();
    ASSERT_EQ(ma.list_builds(), mb.list_builds()) << "a rebuild moved, step " << a->state().step;
    if (ma.list_builds() != before) expect_same_list(ma, mb);
  }
  EXPECT_GE(ma.list_builds() - builds[K], 3);
  expect_same_state(*a, *b);
  expect_same_particles(ma, mb);
  EXPECT_EQ(save_checkpoint(*a), save_checkpoint(*b));
  std::printf("sph checkpoint at step %d of 60: %zu bytes for %zu particles, %zu beads\n", K,
              blob.size(), ma.particles().size(), ma.beads().size());
}

TEST(Checkpoint, SphResumesAtARebuildStepToo) {
  const Params p = sph_pair();
  auto probe = make_simulation(p);
  auto& m = dynamic_cast<SphModel&>(*probe);
  int K = -1;
  for (int k = 1; k <= 40 && K < 0; ++k) {
    const auto before = m.list_builds();
    probe->step();
    if (k > 10 && m.list_builds() != before) K = k;
  }
  ASSERT_GT(K, 0);
  auto a = make_simulation(p);
  steps(*a, K);
  const auto blob = save_checkpoint(*a);
  steps(*a, 30);
  auto b = make_simulation(p);
  restore_checkpoint(*b, blob.data(), blob.size());
  steps(*b, 30);
  expect_same_state(*a, *b);
  expect_same_particles(dynamic_cast<SphModel&>(*a), dynamic_cast<SphModel&>(*b));
}

TEST(Checkpoint, AResumedChainRunReportsTheSameBreakupsAndSummary) {
  // 7 beads at 1.6 w_c for 0.7 rotations: the chain breaks at its centre near 0.25 turn.
  const Params p = scenes::paper_chain(7, 1.6, 0.7);
  auto a = make_simulation(p);
  std::vector<std::uint8_t> blob;
  std::int64_t saved_at = -1, samples_after = 0;
  ChainProgress progress;
  const ChainRunResult ra = run_chain(*a, ChainRunOptions{}, [&](const Simulation& s, const ChainSample& cs) {
    if (cs.step > 0 && blob.empty() && cs.breakups == 0 && s.state().t > 0.1 * s.setup().t_end) {
      blob = save_checkpoint(s, progress);
      saved_at = cs.step;
    } else if (!blob.empty()) {
      ++samples_after;
    }
    return true;
  }, &progress);
  ASSERT_TRUE(ra.completed);
  ASSERT_TRUE(ra.broke) << "the scene should break after the checkpoint";
  ASSERT_FALSE(blob.empty());

  auto b = make_simulation(p);
  ChainProgress resumed;
  ASSERT_TRUE(restore_checkpoint(*b, blob.data(), blob.size(), &resumed));
  EXPECT_EQ(b->state().step, saved_at);
  std::int64_t samples_b = 0;
  const ChainRunResult rb = run_chain(*b, ChainRunOptions{}, [&](const Simulation&, const ChainSample& cs) {
    EXPECT_GT(cs.step, saved_at) << "the checkpoint's sample is not repeated";
    ++samples_b;
    return true;
  }, &resumed);
  EXPECT_EQ(samples_b, samples_after);
  EXPECT_EQ(rb.steps, ra.steps);
  EXPECT_EQ(rb.breakups, ra.breakups);
  EXPECT_EQ(rb.reattachments, ra.reattachments);
  EXPECT_TRUE(same_bits(rb.first_breakup_time, ra.first_breakup_time));
  EXPECT_EQ(rb.first_breakup_bond, ra.first_breakup_bond);
  ASSERT_EQ(rb.events.size(), ra.events.size());
  for (std::size_t k = 0; k < ra.events.size(); ++k) {
    EXPECT_EQ(rb.events[k].kind, ra.events[k].kind);
    EXPECT_TRUE(same_bits(rb.events[k].t, ra.events[k].t));
  }
  expect_same_state(*a, *b);
}

TEST(Checkpoint, ASteadyRunResumesToTheSameSteadyLag) {
  // 0.4 w_c for 2 rotations follows the field: the steady window (last rotation) spans
  // the checkpoint at 1.5 rotations.
  const Params p = scenes::paper_chain(5, 0.4, 2.0);
  auto a = make_simulation(p);
  ChainProgress progress;
  std::vector<std::uint8_t> blob;
  const ChainRunResult ra = run_chain(*a, ChainRunOptions{}, [&](const Simulation& s, const ChainSample&) {
    if (blob.empty() && s.state().t > 0.75 * s.setup().t_end) blob = save_checkpoint(s, progress);
    return true;
  }, &progress);
  ASSERT_TRUE(std::isfinite(ra.steady_phase_lag));
  auto b = make_simulation(p);
  ChainProgress resumed;
  restore_checkpoint(*b, blob.data(), blob.size(), &resumed);
  EXPECT_FALSE(resumed.lags.empty());
  const ChainRunResult rb = run_chain(*b, ChainRunOptions{}, nullptr, &resumed);
  EXPECT_TRUE(same_bits(rb.steady_phase_lag, ra.steady_phase_lag));
  EXPECT_TRUE(same_bits(rb.steady_central_angle, ra.steady_central_angle));
}

// ---- damaged blobs ----

namespace {

// The error's byte offset, or -1 when restore did not throw.
long long refused_at(Simulation& sim, const std::vector<std::uint8_t>& blob, std::string* what = nullptr) {
  try {
    restore_checkpoint(sim, blob.data(), blob.size());
  } catch (const CheckpointError& e) {
    if (what) *what = e.what();
    return static_cast<long long>(e.offset());
  }
  return -1;
}

}  // namespace

TEST(Checkpoint, TruncatedBlobsAreRefusedWithTheOffsetAndChangeNothing) {
  const Params p = scenes::paper_chain(7, 1.6, 0.5);
  auto a = make_simulation(p);
  steps(*a, 100);
  const auto blob = save_checkpoint(*a);
  auto b = make_simulation(p);
  steps(*b, 7);
  const auto untouched = save_checkpoint(*b);
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{8}, std::size_t{10}, std::size_t{16},
                          std::size_t{23}, std::size_t{24}, std::size_t{30}, blob.size() / 2, blob.size() - 1}) {
    std::vector<std::uint8_t> part(blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(cut));
    std::string what;
    const long long at = refused_at(*b, part, &what);
    EXPECT_GE(at, 0) << "a blob cut at " << cut << " bytes was accepted";
    EXPECT_LE(at, static_cast<long long>(cut)) << what;
    EXPECT_NE(what.find("byte " + std::to_string(at)), std::string::npos) << what;
    EXPECT_TRUE(what.find("truncated") != std::string::npos) << what;
  }
  // A blob whose header size was made to match its cut length is still too short inside.
  std::vector<std::uint8_t> part(blob.begin(), blob.begin() + 200);
  const std::uint64_t n = part.size();
  std::memcpy(part.data() + 16, &n, sizeof n);
  std::string what;
  EXPECT_GT(refused_at(*b, part, &what), 24) << what;
  EXPECT_NE(what.find("truncated"), std::string::npos) << what;
  EXPECT_EQ(save_checkpoint(*b), untouched);
}

TEST(Checkpoint, BitFlippedHeadersAreRefusedWithTheOffset) {
  const Params p = scenes::paper_chain(7, 1.6, 0.5);
  auto a = make_simulation(p);
  const auto blob = save_checkpoint(*a);
  auto b = make_simulation(p);
  std::string what;
  auto flipped = [&](std::size_t byte, int bit) {
    auto c = blob;
    c[byte] ^= static_cast<std::uint8_t>(1u << bit);
    return c;
  };
  EXPECT_EQ(refused_at(*b, flipped(0, 3), &what), 0);
  EXPECT_NE(what.find("bad magic"), std::string::npos) << what;
  EXPECT_EQ(refused_at(*b, flipped(7, 0), &what), 0);
  EXPECT_EQ(refused_at(*b, flipped(8, 1), &what), 8);
  EXPECT_NE(what.find("unsupported version 3"), std::string::npos) << what;
  EXPECT_EQ(refused_at(*b, flipped(12, 4), &what), 12);
  EXPECT_NE(what.find("flags"), std::string::npos) << what;
  EXPECT_GE(refused_at(*b, flipped(16, 2), &what), 0);  // the size field
  EXPECT_NE(what.find("the header says"), std::string::npos) << what;
  EXPECT_EQ(refused_at(*b, flipped(28, 0), &what), 24);  // a letter of the model name
  EXPECT_NE(what.find("model"), std::string::npos) << what;
}

TEST(Checkpoint, ABlobOfAnotherModelOrSizeIsRefused) {
  auto stokes = make_simulation(scenes::paper_chain(2, 1.6, 0.5));
  Params ps = scenes::sph_beads(6, 6, 6, 0.5, 10, {Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0)});
  ps.fluid.threads = 1;
  auto sph = make_simulation(ps);
  std::string what;
  EXPECT_EQ(refused_at(*sph, save_checkpoint(*stokes), &what), 24);
  EXPECT_NE(what.find("model \"stokes\", but this simulation is \"sph\""), std::string::npos) << what;
  EXPECT_EQ(refused_at(*stokes, save_checkpoint(*sph), &what), 24);

  // Another bead count: the offset of the bead array's count.
  Params p7 = scenes::paper_chain(7, 1.6, 0.5), p5 = scenes::paper_chain(5, 1.6, 0.5);
  p7.time.dt = p5.time.dt = 0.05;
  auto seven = make_simulation(p7);
  auto five = make_simulation(p5);
  const long long at = refused_at(*five, save_checkpoint(*seven), &what);
  EXPECT_GT(at, 24);
  EXPECT_NE(what.find("beads.x: 7 elements, but this simulation has 5"), std::string::npos) << what;

  // Another time step.
  Params p1 = scenes::paper_chain(7, 1.6, 0.5), p2 = p1;
  p1.time.dt = 0.05;
  p2.time.dt = 0.04;
  auto s1 = make_simulation(p1), s2 = make_simulation(p2);
  EXPECT_GT(refused_at(*s2, save_checkpoint(*s1), &what), 24);
  EXPECT_NE(what.find("dt:"), std::string::npos) << what;

  // Another particle count (box size) for sph.
  Params pb = ps;
  pb.box.lx = 7;
  auto bigger = make_simulation(pb);
  EXPECT_GT(refused_at(*bigger, save_checkpoint(*sph), &what), 24);
  EXPECT_NE(what.find("sph.particles"), std::string::npos) << what;

  // Trailing bytes.
  auto blob = save_checkpoint(*seven);
  blob.push_back(0);
  EXPECT_EQ(refused_at(*seven, blob, &what), static_cast<long long>(blob.size() - 1));
  EXPECT_NE(what.find("trailing"), std::string::npos) << what;
}

TEST(Checkpoint, CorruptParticleIdsAreRefusedNotACrash) {
  Params ps = scenes::sph_beads(6, 6, 6, 0.5, 10, {Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0)});
  ps.fluid.threads = 1;
  auto sph = make_simulation(ps);
  auto blob = save_checkpoint(*sph);
  // Find the id array: the 12th array after the particle count; simpler: corrupt every
  // int32 that equals a small id and look for a refusal naming sph.id or sph.bead.
  const auto& q = dynamic_cast<SphModel&>(*sph).particles();
  const std::size_t n = q.size();
  // Locate the id array by its content (ids 0, 1, 2, ... of the first particles).
  std::vector<std::uint8_t> pattern(4 * 4);
  for (int k = 0; k < 4; ++k) std::memcpy(pattern.data() + 4 * k, &q.id[k], 4);
  auto it = std::search(blob.begin(), blob.end(), pattern.begin(), pattern.end());
  ASSERT_NE(it, blob.end());
  const std::int32_t bad = static_cast<std::int32_t>(n + 5);
  std::memcpy(&*it, &bad, 4);
  std::string what;
  EXPECT_EQ(refused_at(*sph, blob, &what), it - blob.begin());
  EXPECT_NE(what.find("sph.id"), std::string::npos) << what;
}

// Found by tests/fuzz/fuzz_checkpoint_file (its regression file is in the corpus): a
// particle position of 1.24e232 in the list-build positions reached the neighbour list's
// cell arithmetic (a double-to-int overflow). Every particle number must be finite and
// positions near the periodic box; the refusal names the array and the byte offset.
TEST(Checkpoint, AParticlePositionFarOutsideTheBoxOrNotFiniteIsRefusedNotACrash) {
  Params ps = scenes::sph_beads(6, 6, 6, 0.5, 10, {Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0)});
  ps.fluid.threads = 1;
  auto sph = make_simulation(ps);
  const auto saved = save_checkpoint(*sph);
  const auto& q = dynamic_cast<SphModel&>(*sph).particles();
  // The first particles' x: first the current positions (sph.x), last the positions of the
  // list build (sph.build_x; in the order of that build).
  std::vector<std::uint8_t> pattern(8 * 4);
  for (int k = 0; k < 4; ++k) std::memcpy(pattern.data() + 8 * k, &q.x[k], 8);
  const auto first = std::search(saved.begin(), saved.end(), pattern.begin(), pattern.end());
  const auto last = std::find_end(saved.begin(), saved.end(), pattern.begin(), pattern.end());
  ASSERT_NE(first, saved.end());
  ASSERT_NE(first, last);
  struct Case {
    std::ptrdiff_t at;
    double value;
    const char* what;
  };
  for (const Case c : {Case{first - saved.begin(), 1.24201e232, "sph.x: particle 0: "},
                       Case{first - saved.begin(), std::nan(""), "sph.x: particle 0: "},
                       Case{last - saved.begin(), 1.24201e232, "sph.build_x: particle "},
                       Case{last - saved.begin(), -1e3, "sph.build_x: particle "}}) {
    auto blob = saved;
    std::memcpy(blob.data() + c.at, &c.value, 8);
    std::string what;
    EXPECT_EQ(refused_at(*sph, blob, &what), c.at) << c.what << c.value;
    EXPECT_NE(what.find(c.what), std::string::npos) << what;
  }
  // The unchanged blob restores.
  EXPECT_EQ(refused_at(*sph, saved), -1);
}
