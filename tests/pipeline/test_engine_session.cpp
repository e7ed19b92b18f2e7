// The engine thread of sessions (app/pipeline/engine_session) and the session render thread
// (app/pipeline/render_worker): stepping through the session gives the same bits as stepping the
// simulation directly; commands apply in order between steps; frequency changes are
// checked; a checkpoint taken through the session restores exactly; stop() interrupts
// a long command from another thread; the sample hook runs at every sample; renders of
// different settings from a thread that is not the GL thread. These tests (with the
// frame pipeline's) also run under ThreadSanitizer (scripts/test.sh).
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <set>
#include <thread>

#include "app/pipeline/engine_session.hpp"
#include "app/pipeline/render_worker.hpp"
#include "engine/checkpoint.hpp"
#include "render/image.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
namespace fs = std::filesystem;

namespace {

bool same_bits(const Vec3s& a, const Vec3s& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

Params sph_pair() {
  Params p = scenes::sph_beads(6, 6, 6, 0.5, 1e9, {Vec3(-1.1, 0, 0), Vec3(1.1, 0, 0.02)});
  p.magnetic.enabled = true;
  p.repulsion.enabled = true;
  p.lubrication.enabled = true;
  p.field.omega = 0.02;
  p.fluid.threads = 1;  // OpenMP's own threads are not instrumented for ThreadSanitizer
  return p;
}

}  // namespace

TEST(EngineSession, SteppingThroughTheSessionGivesTheSameBitsAsSteppingDirectly) {
  for (const Params& p : {scenes::paper_chain(7, 1.6, 0.5), sph_pair()}) {
    auto direct = make_simulation(p);
    EngineSession s(make_simulation(p));
    const double w2 = direct->omega() * 1.5;
    for (int k = 0; k < 7; ++k) direct->step();
    direct->set_omega(w2);
    for (int k = 0; k < 13; ++k) direct->step();

    EXPECT_EQ(s.call(session::Step{7}).steps_taken, 7);
    EXPECT_TRUE(s.call(session::SetOmega{w2, false}).ok);
    const SessionReply r = s.call(session::Step{13});
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.status.step, 20);
    EXPECT_EQ(r.status.t, direct->state().t);
    EXPECT_EQ(r.status.field_phase, direct->state().field_phase);
    EXPECT_EQ(r.status.omega, w2);
    const SessionReply f = s.call(session::Snapshot{});
    EXPECT_TRUE(same_bits(f.snapshot.beads.x, direct->state().beads.x)) << p.fluid.model;
    EXPECT_TRUE(same_bits(f.snapshot.beads.v, direct->state().beads.v)) << p.fluid.model;
    EXPECT_EQ(f.snapshot.step, 20);
    EXPECT_EQ(bool(f.snapshot.fluid), p.fluid.model == "sph");
  }
}

TEST(EngineSession, RunToStopsAtTheStepNearestTheTime) {
  EngineSession s(make_simulation(scenes::paper_chain(5, 1.6, 0.5)));
  const double dt = s.setup().dt;
  SessionReply r = s.call(session::RunTo{10.4 * dt});
  EXPECT_EQ(r.steps_taken, 10);
  r = s.call(session::RunTo{12.6 * dt});
  EXPECT_EQ(r.status.step, 13);
  EXPECT_NEAR(r.status.t, 13 * dt, 1e-12 * 13 * dt);
  r = s.call(session::RunTo{dt});  // in the past: nothing to do
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.steps_taken, 0);
  EXPECT_FALSE(s.call(session::RunTo{std::nan("")}).ok);
  EXPECT_FALSE(s.call(session::Step{-1}).ok);
}

TEST(EngineSession, FrequencyChangesAreCheckedAndTheRatioUsesEq27) {
  EngineSession s(make_simulation(scenes::paper_chain(7, 1.6, 0.5)));
  const double wc = s.setup().omega_c_eq27;
  SessionReply r = s.call(session::SetOmega{2.5, true});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.status.omega, 2.5 * wc);
  r = s.call(session::SetOmega{-1, false});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("omega: must be a finite number >= 0"), std::string::npos) << r.error;
  r = s.call(session::SetOmega{100.0, false});  // omega dt far above 2 pi / 20
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("too fast for the time step"), std::string::npos) << r.error;
  EXPECT_DOUBLE_EQ(r.status.omega, 2.5 * wc) << "a refused value changes nothing";
  // The phase continues at the new rate.
  const double phase = s.call(session::Status{}).status.field_phase;
  r = s.call(session::Step{4});
  EXPECT_NEAR(r.status.field_phase, phase + 4 * 2.5 * wc * s.setup().dt, 1e-15);
}

TEST(EngineSession, ACheckpointThroughTheSessionRestoresExactly) {
  const Params p = scenes::paper_chain(7, 1.6, 0.6);
  EngineSession a(make_simulation(p));
  a.call(session::Step{400});
  a.call(session::SetOmega{1.2, true});
  a.call(session::Step{100});
  const SessionReply c = a.call(session::Checkpoint{});
  ASSERT_FALSE(c.checkpoint.empty());
  const SessionReply fa = a.call(session::Step{700});

  auto sim = make_simulation(p);
  ChainProgress progress;
  ASSERT_TRUE(restore_checkpoint(*sim, c.checkpoint.data(), c.checkpoint.size(), &progress));
  EngineSession b(std::move(sim), std::move(progress));
  const SessionReply fb = b.call(session::Step{700});
  EXPECT_EQ(fb.status.t, fa.status.t);
  EXPECT_EQ(fb.status.field_phase, fa.status.field_phase);
  EXPECT_EQ(fb.status.breakups, fa.status.breakups);
  EXPECT_EQ(fb.status.reattachments, fa.status.reattachments);
  EXPECT_TRUE(same_bits(a.call(session::Snapshot{}).snapshot.beads.x,
                        b.call(session::Snapshot{}).snapshot.beads.x));
}

TEST(EngineSession, StopInterruptsALongCommandFromAnotherThread) {
  Params p = scenes::paper_chain(7, 1.6, 1000.0);  // millions of steps
  std::atomic<int> samples{0};                     // counted on the engine thread
  EngineSession s(make_simulation(p), {},
                  [&](const Simulation&, const ChainSample&, const ChainProgress&) {
                    ++samples;
                    return true;
                  });
  auto future = s.submit(session::RunTo{1e9});  // billions of steps (1e11 is the most)
  auto queued = s.submit(session::Step{3});     // waits behind the run-to
  while (samples.load() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // it runs
  s.stop();
  const SessionReply r = future.get();
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.interrupted);
  EXPECT_GT(r.steps_taken, 0);
  const SessionReply q = queued.get();  // the stop does not carry over to the next command
  EXPECT_FALSE(q.interrupted);
  EXPECT_EQ(q.steps_taken, 3);
  EXPECT_EQ(q.status.step, r.status.step + 3);
}

TEST(EngineSession, CommandsFromTwoThreadsApplyInOrderBetweenSteps) {
  EngineSession s(make_simulation(scenes::paper_chain(5, 1.6, 0.5)));
  std::vector<std::int64_t> a, b;
  std::thread ta([&] {
    for (int k = 0; k < 50; ++k) a.push_back(s.call(session::Step{1}).status.step);
  });
  std::thread tb([&] {
    for (int k = 0; k < 50; ++k) b.push_back(s.call(session::Step{2}).status.step);
  });
  ta.join();
  tb.join();
  std::set<std::int64_t> seen;
  for (std::size_t k = 0; k < 50; ++k) {
    if (k > 0) {
      EXPECT_GT(a[k], a[k - 1]);
      EXPECT_GT(b[k], b[k - 1]);
    }
    seen.insert(a[k]);
    seen.insert(b[k]);
  }
  EXPECT_EQ(seen.size(), 100u) << "every command saw its own step count";
  EXPECT_EQ(s.call(session::Status{}).status.step, 150);
}

TEST(EngineSession, TheSampleHookRunsOnTheEngineThreadAtEverySample) {
  const Params p = scenes::paper_chain(5, 1.6, 0.2);
  std::vector<std::int64_t> steps;
  std::thread::id hook_thread;
  EngineSession s(make_simulation(p), {},
                  [&](const Simulation& sim, const ChainSample& cs, const ChainProgress& progress) {
                    EXPECT_TRUE(progress.started);
                    hook_thread = std::this_thread::get_id();
                    EXPECT_EQ(cs.step, sim.state().step);
                    steps.push_back(cs.step);
                    return cs.step <
                           3 * sim.setup().sample_every;  // stops the command at the 3rd sample
                  });
  const SessionReply r = s.call(session::RunTo{1e9});
  EXPECT_TRUE(r.interrupted);
  const std::int64_t every = s.setup().sample_every;
  ASSERT_EQ(steps.size(), 4u);  // the initial state and three samples
  EXPECT_EQ(steps[0], 0);
  EXPECT_EQ(steps[3], 3 * every);
  EXPECT_NE(hook_thread, std::this_thread::get_id());
  EXPECT_EQ(r.status.step, 3 * every);
}

TEST(EngineSession, ABlowUpIsReportedAndFurtherSteppingRefused) {
  // No substeps allowed and a step twice the chain's stability limit: accepted at t = 0
  // (the straight chain at the equilibrium gap is stable for it) and blowing up soon.
  Params p = scenes::paper_chain(7, 1.6, 0.5);
  p.time.max_substeps = 1;
  p.time.dt = 0.5;
  auto sim = make_simulation(p);
  EngineSession s(std::move(sim));
  SessionReply r = s.call(session::Step{100000});
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("the run failed"), std::string::npos) << r.error;
  EXPECT_TRUE(r.status.failed);
  EXPECT_LT(r.steps_taken, 100000);
  r = s.call(session::Step{1});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot step on"), std::string::npos) << r.error;
  EXPECT_TRUE(s.call(session::Snapshot{}).ok) << "the state can still be inspected";
}

TEST(EngineSession, CommandsAfterQuitAreRefused) {
  EngineSession s(make_simulation(scenes::paper_chain(3, 1.6, 0.5)));
  EXPECT_TRUE(s.call(session::Quit{}).ok);
  const SessionReply r = s.call(session::Step{1});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("ended"), std::string::npos);
}

// The thread that built a simulation has an OpenMP pool (its workers docked, alive), which
// `run` and `step` end before the engine thread takes over (end_openmp_workers_of_this_thread).
TEST(EngineSession, TheBuildingThreadsOpenMpWorkersEndBeforeTheEngineThreadTakesOver) {
  auto threads_alive = [] {
    return std::distance(fs::directory_iterator("/proc/self/task"), fs::directory_iterator{});
  };
  std::thread builder([&] {
    std::atomic<int> team{0};  // (OpenMP's barriers are not seen by ThreadSanitizer)
#pragma omp parallel num_threads(2)
    {
#pragma omp single
      team = omp_get_num_threads();
    }
    ASSERT_EQ(team.load(), 2);
    const auto with_pool = threads_alive();
    end_openmp_workers_of_this_thread();
    EXPECT_EQ(threads_alive(), with_pool - 1);
    {
      EngineSession s(make_simulation(scenes::paper_chain(3, 1.6, 0.5)));
      EXPECT_EQ(threads_alive(), with_pool);  // the engine thread
      EXPECT_TRUE(s.call(session::Status{}).ok);
    }
    EXPECT_EQ(threads_alive(), with_pool - 1);
  });
  builder.join();
}

TEST(RenderWorker, RendersSnapshotsOfAnotherThreadWithChangingSettings) {
  const fs::path dir =
      fs::temp_directory_path() / ("magchain_render_worker_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EngineSession s(make_simulation(scenes::paper_chain(7, 1.6, 0.5)));
  s.call(session::Step{300});
  const SessionReply f = s.call(session::Snapshot{});
  RenderWorker w;
  RenderSettings a;
  a.width = 160;
  a.height = 120;
  a.view = "fig4";
  RenderSettings b = a;
  b.view = "fig2";
  std::vector<std::future<RenderResult>> results;
  for (int k = 0; k < 3; ++k) {
    RenderRequest q;
    q.settings = k == 1 ? b : a;
    q.settings_key = k == 1 ? "b" : "a";
    q.snapshot = f.snapshot;
    q.info.omega_c = f.status.omega_c_eq27;
    q.history = k == 0 ? f.history : std::vector<std::pair<double, double>>{};
    q.path = (dir / ("f" + std::to_string(k) + ".png")).string();
    results.push_back(w.render(std::move(q)));
  }
  for (int k = 0; k < 3; ++k) {
    const RenderResult r = results[k].get();
    EXPECT_EQ(r.width, 160);
    const Image img = read_png((dir / ("f" + std::to_string(k) + ".png")).string());
    std::set<std::uint32_t> colours;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
      std::uint32_t c;
      std::memcpy(&c, &img.rgba[i], 4);
      colours.insert(c);
    }
    EXPECT_GT(colours.size(), 10u) << "frame " << k << " is blank";
  }
  // The same settings and state give the same picture (the Renderer is made again for
  // the third request, with the history replayed).
  EXPECT_EQ(read_png((dir / "f0.png").string()).rgba, read_png((dir / "f2.png").string()).rgba);
  // A bad path is an error of that request only.
  RenderRequest bad;
  bad.settings = a;
  bad.settings_key = "a";
  bad.snapshot = f.snapshot;
  bad.path = (dir / "no-such-folder" / "x.png").string();
  EXPECT_THROW(w.render(std::move(bad)).get(), std::runtime_error);
  fs::remove_all(dir);
}
