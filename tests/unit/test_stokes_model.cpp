// The `stokes` bead-level model: force superposition, the overdamped solver against an
// independent scalar ODE, and the chain behaviour of the paper (Fig. 3, Eqs. 20, 27).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/chain_run.hpp"
#include "engine/critical_frequency.hpp"
#include "engine/lubrication.hpp"
#include "engine/models/stokes_model.hpp"
#include "engine/param_schema.hpp"
#include "engine/theory.hpp"
#include "tests/support/bead_model_checks.hpp"
#include "tests/support/scenes.hpp"

using namespace magchain;

namespace {

StokesModel& as_stokes(Simulation& s) { return dynamic_cast<StokesModel&>(s); }

}  // namespace

TEST(StokesModel, TotalForceIsTheSumOfItsTerms) {
  // A bent chain with random velocities: every pair term is active.
  Params p = scenes::paper_chain(6, 1.0, 1.0);
  auto sim = make_simulation(p);
  auto& m = as_stokes(*sim);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 1);
  const Vec3s x = scenes::bent_chain(6);
  Vec3s v;
  for (int i = 0; i < 6; ++i) v.emplace_back(0.01 * g(rng), 0.01 * g(rng), 0.01 * g(rng));
  const double psi = 0.4;
  const ForceTerms none{false, false, false, false};
  ForceTerms only_mag = none, only_rep = none, only_lub = none, only_drag = none;
  only_mag.magnetic = only_rep.repulsion = only_lub.lubrication = only_drag.drag = true;
  const Vec3s all = m.forces(x, v, psi, ForceTerms{});
  const Vec3s parts[4] = {m.forces(x, v, psi, only_mag), m.forces(x, v, psi, only_rep),
                          m.forces(x, v, psi, only_lub), m.forces(x, v, psi, only_drag)};
  for (const auto& part : parts) {
    double size = 0;
    for (const auto& f : part) size = std::max(size, f.norm());
    EXPECT_GT(size, 1e-6);  // each term alone is really there
  }
  for (int i = 0; i < 6; ++i) {
    const Vec3 sum = parts[0][i] + parts[1][i] + parts[2][i] + parts[3][i];
    EXPECT_LT((all[i] - sum).norm(), 1e-13 * (1 + all[i].norm())) << "bead " << i;
  }
  // The magnetic term alone equals Eq. 4 summed over pairs, evaluated here directly.
  for (int i = 0; i < 6; ++i) {
    const Vec3 ref = scenes::eq4_force_on(x, i, psi, 1.63);
    EXPECT_LT((parts[0][i] - ref).norm(), 1e-12 * ref.norm());
  }
  // Switching a term off in the scenario removes exactly that term.
  auto sim2 = make_simulation(scenes::without_magnetic(p));
  const Vec3s no_mag = as_stokes(*sim2).forces(x, v, psi, ForceTerms{});
  for (int i = 0; i < 6; ++i) EXPECT_LT((no_mag[i] + parts[0][i] - all[i]).norm(), 1e-13);
}

namespace {
// Repulsion only (no field), two beads at gap 0.002: ds/dt = 2 F_rep(s) / (zeta + 2 A(s)),
// integrated by RK4 on the scalar gap with tiny steps: the reference.
double reference_gap(double t_end) {
  const RepulsionLaw rep;
  const LubricationLaw lub{0.2, 1.0, 1e-3, false};
  const double zeta = 6 * M_PI * 0.2;
  auto rate = [&](double s) {
    return 2 * rep.force(s) / (zeta + 2 * lub.resistance(s, 1, 1).normal);
  };
  return scenes::rk4_gap(rate, 0.002, t_end, 1e-4);
}

// Gap of the bead model after t_end; dt = 0 for the automatic step.
double simulated_gap(double t_end, double dt, Vec3* momentum = nullptr) {
  Params p = scenes::bead_pair(0.002);
  p.magnetic.enabled = false;
  p.beads.gap = 0.002;
  p.time.duration = t_end;
  p.time.dt = dt;
  auto sim = make_simulation(p);
  while (sim->state().step < sim->setup().steps) sim->step();
  const auto& b = sim->state().beads;
  if (momentum) *momentum = b.v[0] + b.v[1];
  return (b.x[1] - b.x[0]).norm() - 2;
}
}  // namespace

TEST(StokesModel, OverdampedPairSeparatesAsTheScalarOdePredicts) {
  const double s = reference_gap(20);
  Vec3 momentum;
  const double s_sim = simulated_gap(20, 0, &momentum);
  EXPECT_GT(s, 0.004);  // it really moved
  EXPECT_NEAR(s_sim, s, 1e-3 * s);
  EXPECT_LT(momentum.norm(), 1e-15);  // equal and opposite velocities
}

TEST(StokesModel, OverdampedIntegratorIsSecondOrder) {
  const double s = reference_gap(4);
  const double e1 = std::abs(simulated_gap(4, 0.1) - s);
  const double e2 = std::abs(simulated_gap(4, 0.05) - s);
  EXPECT_GT(e1 / e2, 3.0);  // midpoint rule: error / 4 per halving (Euler: / 2)
  EXPECT_LT(e1 / e2, 5.5);
}

TEST(StokesModel, ChainBelowCriticalFollowsWithSteadyLagAndLeadingEnds) {
  const double lag_ref[2] = {theory::steady_phase_lag(0.4, 1.0),
                             theory::steady_phase_lag(0.8, 1.0)};
  double lag[2];
  for (int k = 0; k < 2; ++k) {
    auto sim = make_simulation(scenes::paper_chain(7, k == 0 ? 0.4 : 0.8, 3.0));
    double worst_central = 0;
    bool ends_lead = true;
    int samples = 0;
    const ChainRunResult r =
        run_chain(*sim, ChainRunOptions{}, [&](const Simulation& s, const ChainSample& cs) {
          if (cs.t > 0.5 * s.setup().t_end) {  // after the transient
            ++samples;
            worst_central = std::max(worst_central, cs.geometry.central_angle);
            // S-shape in the direction of rotation: the end bonds lag less than the centre.
            if (!(cs.geometry.end_lag < cs.geometry.central_angle)) ends_lead = false;
          }
          return true;
        });
    ASSERT_TRUE(r.completed) << r.error;
    EXPECT_FALSE(r.broke);
    ASSERT_TRUE(std::isfinite(r.steady_phase_lag));
    EXPECT_GT(samples, 50);
    EXPECT_TRUE(ends_lead);
    EXPECT_LT(worst_central, M_PI / 4);
    lag[k] = r.steady_phase_lag;
    // Eq. 20 holds for a straight chain with nearest-neighbour torque at the ends only;
    // the bead model also has the torque of farther pairs (+14 % for N = 7), no spin drag
    // (-6.5 %) and bends: within 20 %.
    EXPECT_NEAR(lag[k], lag_ref[k], 0.2 * lag_ref[k]);
  }
  // Eq. 20's form, sin(2 phi0) proportional to omega, holds closely.
  EXPECT_NEAR(std::sin(2 * lag[1]) / std::sin(2 * lag[0]), 2.0, 0.04);
}

TEST(StokesModel, ChainAboveCriticalBreaksAtItsCentreAndReattaches) {
  auto sim = make_simulation(scenes::paper_chain(7, 1.6, 2.0));
  const double theta_c = std::acos(1 / std::sqrt(3.0));
  double max_central_before_break = 0;
  bool broken = false;
  const ChainRunResult r =
      run_chain(*sim, ChainRunOptions{}, [&](const Simulation&, const ChainSample& cs) {
        if (cs.breakups > 0) broken = true;
        if (!broken && std::isfinite(cs.geometry.central_angle))
          max_central_before_break = std::max(max_central_before_break, cs.geometry.central_angle);
        return true;
      });
  ASSERT_TRUE(r.completed) << r.error;
  ASSERT_TRUE(r.broke);
  EXPECT_TRUE(BreakupTracker::is_central_bond(r.first_breakup_bond, 7)) << r.first_breakup_bond;
  // Before breaking, the central angle passes pi/4 and approaches theta_c (Fig. 3).
  EXPECT_GT(max_central_before_break, M_PI / 4);
  EXPECT_LT(max_central_before_break, theta_c + 0.1);
  // Periodic breakup and re-attachment, the first re-attachment about half a turn later.
  EXPECT_GE(r.breakups, 2);
  EXPECT_GE(r.reattachments, 2);
  const ChainEvent* first_re = nullptr;
  for (const auto& e : r.events)
    if (e.kind == ChainEvent::Reattachment) {
      first_re = &e;
      break;
    }
  ASSERT_NE(first_re, nullptr);
  const double turns = (first_re->t - r.first_breakup_time) * sim->setup().omega / (2 * M_PI);
  EXPECT_GT(turns, 0.25);
  EXPECT_LT(turns, 0.75);
}

TEST(StokesModel, SimulatedCriticalFrequencyIsNearEq27) {
  CriticalSweepOptions o;
  o.tolerance = 0.02;
  o.rotations = 4;
  const CriticalSweepResult r = find_critical_frequency(scenes::paper_chain(7, 1, 1), 7, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const double ratio = r.omega_c_sim / r.omega_c_eq27;
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.15);
  EXPECT_TRUE(chain_breaks(scenes::paper_chain(7, 1, 1), 7, r.hi, o.rotations));
  EXPECT_FALSE(chain_breaks(scenes::paper_chain(7, 1, 1), 7, r.lo, o.rotations));
}

// A chain given no time to lag (a run far shorter than the steady window of one
// rotation) must not read as steady at lag 0; the same chain over 1.5 rotations does
// reach its steady lag.
TEST(StokesModel, ARunShorterThanARotationHasNoSteadyLag) {
  for (const double rotations : {1e-50, 1e-6, 0.3}) {
    Params p = scenes::paper_chain(7, 0.5, rotations);
    p.time.samples_per_rotation = 1e9;  // every step a sample: enough for a steady test
    const auto r = run_chain(*make_simulation(p), ChainRunOptions{});
    ASSERT_TRUE(r.completed) << r.error;
    EXPECT_FALSE(r.window_covered) << rotations;
    EXPECT_TRUE(std::isnan(r.steady_phase_lag)) << rotations << ": " << r.steady_phase_lag;
    EXPECT_TRUE(std::isnan(r.steady_central_angle)) << rotations;
  }
  const auto r = run_chain(*make_simulation(scenes::paper_chain(7, 0.5, 1.5)), ChainRunOptions{});
  EXPECT_TRUE(r.window_covered);
  ASSERT_TRUE(std::isfinite(r.steady_phase_lag));
  EXPECT_GT(r.steady_phase_lag, 0.5 * theory::steady_phase_lag(0.5, 1.0));
}

TEST(StokesModel, InertialAndOverdampedAgreeAtLowReynoldsNumber) {
  const auto ro = run_chain(*make_simulation(scenes::paper_chain(7, 0.5, 2.0)), ChainRunOptions{});
  Params p = scenes::paper_chain(7, 0.5, 2.0, "inertial");
  const auto rs = run_chain(*make_simulation(p), ChainRunOptions{});
  p.lubrication.solver = "direct";
  const auto rd = run_chain(*make_simulation(p), ChainRunOptions{});
  ASSERT_TRUE(std::isfinite(ro.steady_phase_lag) && std::isfinite(rs.steady_phase_lag));
  EXPECT_NEAR(rs.steady_phase_lag, ro.steady_phase_lag, 0.01 * ro.steady_phase_lag);
  EXPECT_NEAR(rs.steady_phase_lag, rd.steady_phase_lag, 1e-6);
}

// Run lengths that overflow the step count, or that no machine could finish (more than
// 1e11 steps), are refused naming a key; a sample interval longer than the run samples
// its start and end (its stride is the step count, not an overflowed integer).
TEST(StokesModel, RunLengthsBeyondAnyMachineAreRefusedNamingTheKey) {
  auto refused_key = [](const Params& p) -> std::string {
    try {
      make_simulation(p);
    } catch (const ParamException& e) {
      return e.key();
    }
    return "accepted";
  };
  Params p = scenes::paper_chain(7, 1.0, 1.0);
  p.time.dt = 1e-300;
  EXPECT_EQ(refused_key(p), "time.dt");
  p.time.dt = 1e-8;  // 3.5e11 steps over the two rotations of this chain
  EXPECT_EQ(refused_key(p), "time.dt");
  p.time.dt = 0;  // automatic: the inertial step of beads 1e50 times lighter than water
  p.fluid.dynamics = "inertial";
  p.beads.density = 1e-50;
  EXPECT_EQ(refused_key(p), "time.dt");
  p = scenes::paper_chain(7, 1.0, 1.0);
  p.fluid.viscosity = 5e-324;  // w_c of Eq. 27 overflows
  EXPECT_EQ(refused_key(p), "field.omega_ratio");

  p = scenes::paper_chain(7, 1.0, 1.0);
  p.beads.gap = 10;  // every bond past the breakup gap at t = 0
  EXPECT_EQ(refused_key(p), "beads.gap");

  p = scenes::paper_chain(7, 1.0, 1.0);
  p.time.samples_per_rotation = 1e-300;
  const auto sim = make_simulation(p);
  EXPECT_EQ(sim->setup().sample_every, sim->setup().steps);
  EXPECT_GT(sim->setup().steps, 100);
}

TEST(StokesModel, UnstableOrUnresolvedTimeStepsAreRefused) {
  Params p = scenes::paper_chain(7, 1.0, 1.0);
  p.time.dt = 300;  // omega dt > 2 pi/20
  try {
    make_simulation(p);
    FAIL() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "time.dt");
  }
  p.time.dt = 5;  // resolvable, but needs more substeps than allowed
  p.time.max_substeps = 2;
  try {
    make_simulation(p);
    FAIL() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "time.dt");
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos);
  }
  p.time.max_substeps = 4096;
  auto sim = make_simulation(p);  // substepping keeps it stable
  const auto r = run_chain(*sim, ChainRunOptions{});
  EXPECT_TRUE(r.completed) << r.error;
  EXPECT_GT(sim->stats().max_substeps, 1);
  // The splits are counted: every substep beyond the first of each step was forced.
  const StepStats& st = sim->stats();
  EXPECT_EQ(st.counted_steps, sim->state().step);
  EXPECT_GT(st.split_steps, 0);
  EXPECT_LE(st.split_steps, st.counted_steps);
  EXPECT_EQ(st.forced_substeps, st.substeps - st.counted_steps);
}

// Two beads at rest at a surface gap s along a static field, lubricated (min_gap 1e-3).
std::unique_ptr<Simulation> lubricated_pair(double gap) {
  Params p;
  p.name = "pair";
  p.beads.count = 2;
  p.beads.layout = "positions";
  p.beads.positions = {Vec3(-1 - gap / 2, 0, 0), Vec3(1 + gap / 2, 0, 0)};
  p.field.omega_is_ratio = false;
  p.field.omega = 0;
  p.time.duration = 1e-3;
  p.time.dt = 1e-4;
  return make_simulation(p);
}

TEST(StokesModel, AGapBelowTheLubricationMinimumIsCountedOncePerStep) {
  auto close = lubricated_pair(5e-4);  // below lubrication.min_gap = 1e-3: the gap is clamped
  ASSERT_LT(5e-4, close->params().lubrication.min_gap);
  for (int k = 0; k < 3; ++k) close->step();
  EXPECT_EQ(close->stats().counted_steps, 3);
  EXPECT_EQ(close->stats().min_gap_steps, 3);
  EXPECT_EQ(close->stats().overlap_steps, 0);
  auto apart = lubricated_pair(0.05);  // lubricated, above the minimum
  for (int k = 0; k < 3; ++k) apart->step();
  EXPECT_EQ(apart->stats().min_gap_steps, 0);
}
