// A core lent to other work of the process (engine/core_loan.hpp: a live session's frame)
// takes one thread from the engine's parallel passes while it lasts, and changes only the
// speed: the same bits as a run that never lent one.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "engine/core_loan.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/simulation.hpp"
#include "tests/support/sph_scenes.hpp"

namespace magchain {
namespace {

SphModel& as_sph(Simulation& s) { return dynamic_cast<SphModel&>(s); }

int team_size(int threads) {
  int n = 0;
#pragma omp parallel num_threads(threads_for_pass(threads))
  {
#pragma omp single
    n = omp_get_num_threads();
  }
  return n;
}

}  // namespace

TEST(CoreLoan, APassRunsOnOneThreadFewerWhileACoreIsLentAndNeverOnNone) {
  EXPECT_EQ(team_size(2), 2);
  {
    CoreLoan loan;
    EXPECT_EQ(threads_for_pass(4), 3);
    EXPECT_EQ(team_size(2), 1);
    {
      CoreLoan second;
      EXPECT_EQ(threads_for_pass(4), 2);
      EXPECT_EQ(threads_for_pass(2), 1);  // never fewer than one
      EXPECT_EQ(team_size(1), 1);
    }
    EXPECT_EQ(threads_for_pass(4), 3);
  }
  EXPECT_EQ(team_size(2), 2);
}

// Loans taken and given back by another thread every few tens of microseconds while the
// chain steps, so that passes of one step run on different thread counts.
TEST(CoreLoan, AnSphRunLendingCoresMidStepGivesTheSameBitsAsOneThatNeverDoes) {
  Params p = scenes::sph_beads(8, 6, 6, 0.5, 1e9, {Vec3(-1.3, 0, 0.1), Vec3(1.3, 0.05, -0.1)});
  p.magnetic.enabled = true;
  p.magnetic.F0 = 1.63;
  p.field.omega = 0.01;
  p.repulsion.enabled = true;
  p.lubrication.enabled = true;
  p.fluid.threads = 2;
  constexpr int kSteps = 60;
  auto plain = make_simulation(p);
  for (int k = 0; k < kSteps; ++k) plain->step();

  auto lent = make_simulation(p);
  std::atomic<bool> done{false};
  std::atomic<long> loans{0};
  std::thread lender([&] {
    std::optional<CoreLoan> loan;
    while (!done.load()) {
      if (loan) {
        loan.reset();
      } else {
        loan.emplace();
        ++loans;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(37));
    }
  });
  for (int k = 0; k < kSteps; ++k) lent->step();
  done = true;
  lender.join();
  EXPECT_GT(loans.load(), kSteps);  // the passes did run on both thread counts

  const auto &a = as_sph(*plain).particles(), &b = as_sph(*lent).particles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.vx[i], b.vx[i]) << i;
    ASSERT_EQ(a.vz[i], b.vz[i]) << i;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(plain->state().beads.x[i], lent->state().beads.x[i]);
    EXPECT_EQ(plain->state().beads.w[i], lent->state().beads.w[i]);
  }
}

}  // namespace magchain
