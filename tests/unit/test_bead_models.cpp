// What every bead model (`stokes`, `rpy`) owes its user, checked on each: the same input
// gives the same bits, and the time step it picks is converged (halving it moves the
// chain's steady phase lag by less than 0.2 %).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/chain_run.hpp"
#include "engine/simulation.hpp"
#include "tests/support/bead_model_checks.hpp"
#include "tests/support/scenes.hpp"

using namespace magchain;

namespace {

struct BeadModel {
  const char* name;
  double critical_ratio7;  // the N = 7 chain's w_c in this model, over Eq. 27's
};

class BeadModels : public ::testing::TestWithParam<BeadModel> {};

std::string model_name(const ::testing::TestParamInfo<BeadModel>& p) { return p.param.name; }

INSTANTIATE_TEST_SUITE_P(Each, BeadModels,
                         ::testing::Values(BeadModel{"stokes", 1.0},
                                           BeadModel{"rpy", scenes::kRpyCriticalRatio7}),
                         model_name);

}  // namespace

TEST_P(BeadModels, SameInputGivesTheSameBits) {
  const Params p = scenes::model_chain(GetParam().name, 7, 1.6, 0.3);
  auto a = make_simulation(p);
  auto b = make_simulation(p);
  for (int k = 0; k < 1000; ++k) {
    a->step();
    b->step();
  }
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(a->state().beads.x[i], b->state().beads.x[i]);
    EXPECT_EQ(a->state().beads.v[i], b->state().beads.v[i]);
    EXPECT_EQ(a->state().beads.w[i], b->state().beads.w[i]);
  }
}

TEST_P(BeadModels, HalvingTheTimeStepChangesTheSteadyLagLittle) {
  Params p = scenes::model_chain(GetParam().name, 7, 0.6 * GetParam().critical_ratio7, 2.0);
  auto s1 = make_simulation(p);
  p.time.dt = 0.5 * s1->setup().dt;
  auto s2 = make_simulation(p);
  const auto r1 = run_chain(*s1, ChainRunOptions{});
  const auto r2 = run_chain(*s2, ChainRunOptions{});
  ASSERT_TRUE(std::isfinite(r1.steady_phase_lag) && std::isfinite(r2.steady_phase_lag));
  EXPECT_NEAR(r1.steady_phase_lag, r2.steady_phase_lag, 2e-3 * r2.steady_phase_lag);
}
