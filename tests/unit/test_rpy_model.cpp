// The `rpy` bead model (engine/models/rpy_model.hpp): the near field against the exact
// two-sphere squeeze, the pair's relaxation against a scalar ODE built on that exact
// series, the chain's friction against the rigid multiblob, force superposition, the
// Fig. 3 regimes at its own critical frequency, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/chain_run.hpp"
#include "engine/critical_frequency.hpp"
#include "engine/hydro/near_field.hpp"
#include "engine/models/rpy_model.hpp"
#include "engine/param_schema.hpp"
#include "engine/reference/hydrodynamic_reference.hpp"
#include "engine/reference/rigid_multiblob.hpp"
#include "engine/theory.hpp"
#include "tests/support/bead_model_checks.hpp"
#include "tests/support/scenes.hpp"

using namespace magchain;

namespace {

Params rpy_chain(int n, double ratio, double rotations) {
  return scenes::model_chain("rpy", n, ratio, rotations);
}

Params rpy_pair(double gap) { return scenes::bead_pair(gap, "rpy"); }

RpyModel& as_rpy(Simulation& s) { return dynamic_cast<RpyModel&>(s); }

// Force on bead 0 along x when the pair approaches at relative speed 1 (U_0 = +1/2 x,
// U_1 = -1/2 x, no spin), over 6 pi eta a (1/2): the lambda of the squeeze.
double model_squeeze(const RpyModel& m, const Vec3s& x) {
  const Eigen::MatrixXd R = m.resistance(x);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
  u(0) = 0.5;
  u(6) = -0.5;
  return (R * u)(0) / (6 * M_PI * 0.2 * 0.5);
}

}  // namespace

TEST(RpyModel, TwoBeadsSqueezeAsTheExactTwoSphereSeries) {
  // gaps 1 a .. 0.005 a; the near field reaches 1.5 a here so that 1 a is inside it.
  for (const double s : {1.0, 0.7, 0.5, 0.3, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005}) {
    SCOPED_TRACE(s);
    Params p = rpy_pair(s);
    p.lubrication.cutoff = 1.5;
    auto sim = make_simulation(p);
    const double exact = reference::approach_lambda(s, 1.0);
    const double got = model_squeeze(as_rpy(*sim), sim->state().beads.x);
    EXPECT_NEAR(got, exact, 1e-5 * exact);
    // Without the near field the RPY far field alone: lambda_rpy = 1/(1 - 3/(2R) + 1/R^3).
    p.lubrication.enabled = false;
    auto far = make_simulation(p);
    const double R = 2 + s;
    EXPECT_NEAR(model_squeeze(as_rpy(*far), far->state().beads.x),
                1 / (1 - 1.5 / R + 1 / (R * R * R)), 1e-12);
    // Eq. 31's f on top of the far field counts the far field's squeeze twice near contact.
    p.lubrication.enabled = true;
    p.lubrication.near_field = "eq31";
    auto eq31 = make_simulation(p);
    const double with_eq31 = model_squeeze(as_rpy(*eq31), eq31->state().beads.x);
    if (s <= 0.1) {
      EXPECT_GT(with_eq31, exact);
    }
    std::printf("gap %.3f: exact %.6f, model %.6f, far field alone %.6f, eq31 %.6f\n", s, exact,
                got, 1 / (1 - 1.5 / R + 1 / (R * R * R)), with_eq31);
  }
}

TEST(RpyModel, TheTangentialNearFieldIsEq31sLogarithmOnTheSlidingOfNonSpinningBeads) {
  for (const double s : {0.5, 0.05, 0.005}) {
    Params p = rpy_pair(s);
    auto with = make_simulation(p);
    p.lubrication.enabled = false;
    auto without = make_simulation(p);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
    u(2) = 0.5;  // bead 0 along +z, bead 1 along -z: shear at relative speed 1
    u(8) = -0.5;
    const double extra = (as_rpy(*with).resistance(with->state().beads.x) * u)(2) -
                         (as_rpy(*without).resistance(without->state().beads.x) * u)(2);
    // B = 6 pi eta a (1/6) ln(a/s) for equal beads (Eq. 31's g), times the relative speed.
    EXPECT_NEAR(extra, M_PI * 0.2 * std::log(1 / s), 1e-12) << s;
  }
}

TEST(RpyModel, APairTurningRigidlyDoesNotSlideSoFeelsNoTangentialNearField) {
  // Two beads turning as one body about y through their midpoint: U = w x r, W = w. Their
  // surfaces do not slide, so the "exact" near field adds nothing to the far field's
  // resistance; "eq31" (on the relative translation) adds B times the relative speed.
  for (const double s : {0.05, 0.005}) {
    SCOPED_TRACE(s);
    for (const char* form : {"exact", "eq31"}) {
      Params p = rpy_pair(s);
      p.lubrication.near_field = form;
      auto with = make_simulation(p);
      p.lubrication.enabled = false;
      auto without = make_simulation(p);
      const Vec3s& x = with->state().beads.x;
      const Vec3 w(0, 1, 0), c = 0.5 * (x[0] + x[1]);
      Eigen::VectorXd q(12);
      for (int i = 0; i < 2; ++i) {
        q.segment<3>(6 * i) = w.cross(x[i] - c);
        q.segment<3>(6 * i + 3) = w;
      }
      const Eigen::VectorXd extra =
          as_rpy(*with).resistance(x) * q - as_rpy(*without).resistance(x) * q;
      const double relative = (2 + s);  // |U_0 - U_1|, along z
      if (std::string(form) == "exact")
        EXPECT_LT(extra.cwiseAbs().maxCoeff(), 1e-12);
      else
        EXPECT_NEAR(std::abs(extra(2)), M_PI * 0.2 * std::log(1 / s) * relative, 1e-12);
    }
  }
}

TEST(RpyModel, APairRelaxesAsTheScalarOdeOfTheExactSqueeze) {
  // Repulsion only, from a gap of 0.002 a: ds/dt = 2 F_rep(s) / (6 pi eta a lambda(s)),
  // lambda the exact series (the reference's), RK4 on the gap with small steps.
  const RepulsionLaw rep;
  const double zeta = 6 * M_PI * 0.2;
  auto rate = [&](double s) {
    return 2 * rep.force(s) / (zeta * reference::approach_lambda(s, 1));
  };
  const double t_end = 10;
  const double s = scenes::rk4_gap(rate, 0.002, t_end, 2e-3);
  Params p = rpy_pair(0.002);
  p.magnetic.enabled = false;
  p.time.duration = t_end;
  p.time.dt = 0.05;  // the ODE's, not the time step's, error is tested here
  auto sim = make_simulation(p);
  while (sim->state().step < sim->setup().steps) sim->step();
  const auto& b = sim->state().beads;
  const double s_sim = (b.x[1] - b.x[0]).norm() - 2;
  EXPECT_GT(s, 0.004);  // it really moved
  EXPECT_NEAR(s_sim, s, 2e-4 * s);
  EXPECT_LT((b.v[0] + b.v[1]).norm(), 1e-15);       // equal and opposite
  EXPECT_LT(b.w[0].norm() + b.w[1].norm(), 1e-15);  // an approach makes no spin
}

TEST(RpyModel, ChainFrictionIsTheMultiblobsWithinItsStatedTolerance) {
  // A straight chain at gap 0.005 a turning about its normal, the beads free to spin:
  // the model's resistance (RPY far field + near field) against the rigid multiblob of
  // 162 blobs a sphere (engine/reference/rigid_multiblob.hpp), in unbounded fluid.
  for (const int N : {2, 4, 7}) {
    SCOPED_TRACE(N);
    const Vec3s c = reference::straight_chain(N, 2.005);
    Params p = scenes::beads_at(c, "rpy");
    p.fluid.viscosity = 1;
    auto sim = make_simulation(p);
    const auto model =
        reference::turning_friction(as_rpy(*sim).resistance(c), c, Vec3::Zero(), Vec3(0, 1, 0));
    const auto blobs = reference::turning_friction(reference::multiblob_resistance(c, 1, 1, 2), c,
                                                   Vec3::Zero(), Vec3(0, 1, 0));
    const double c25 = theory::chain_friction_eq25(N, 1, 1, 2.005, true);
    std::printf("N = %d: rpy %.4f, multiblob %.4f (free spins, / Eq. 25)\n", N,
                model.free_spin / c25, blobs.free_spin / c25);
    // RPY is the far field of each pair (exact to O(r^-3) for translation): least
    // accurate for an isolated touching pair, where the multiblob of 162 blobs itself
    // reads 2 % below its 642-blob value (docs/validation.md). Measured: +7.8 % at N = 2,
    // +0.4 % at N = 4, -1.2 % at N = 7.
    EXPECT_NEAR(model.free_spin / blobs.free_spin, 1.0, N == 2 ? 0.09 : 0.025);
    // Eqs. 30-31 on the relative translation instead ("eq31") make the turning chain pay
    // the tangential logarithm of beads sliding past each other, which it does not do.
    p.lubrication.near_field = "eq31";
    auto eq31 = make_simulation(p);
    const auto paper =
        reference::turning_friction(as_rpy(*eq31).resistance(c), c, Vec3::Zero(), Vec3(0, 1, 0));
    std::printf("N = %d: eq31 %.4f (free spins, / Eq. 25)\n", N, paper.free_spin / c25);
    EXPECT_GT(paper.free_spin / blobs.free_spin, 1.15);
  }
}

TEST(RpyModel, EachTermSwitchedOffChangesTheResultByExactlyItsOwnPart) {
  Params p = rpy_chain(6, 1.0, 1.0);
  auto sim = make_simulation(p);
  auto& m = as_rpy(*sim);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 1);
  const Vec3s x = scenes::bent_chain(6);
  Eigen::VectorXd uw(36);
  for (int k = 0; k < 36; ++k) uw(k) = 0.01 * g(rng);
  const double psi = 0.4;
  const RpyTerms none{false, false, false, false};
  RpyTerms mag = none, rep = none, near = none, far = none;
  mag.magnetic = rep.repulsion = near.near_field = far.far_field = true;
  const Eigen::VectorXd all = m.forces(x, uw, psi, RpyTerms{});
  const Eigen::VectorXd parts[4] = {m.forces(x, uw, psi, mag), m.forces(x, uw, psi, rep),
                                    m.forces(x, uw, psi, near), m.forces(x, uw, psi, far)};
  for (const auto& part : parts) EXPECT_GT(part.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((all - parts[0] - parts[1] - parts[2] - parts[3]).cwiseAbs().maxCoeff(),
            1e-13 * (1 + all.cwiseAbs().maxCoeff()));
  // The magnetic part is Eq. 4 summed over the pairs, written out; no torque.
  for (int i = 0; i < 6; ++i) {
    const Vec3 ref = scenes::eq4_force_on(x, i, psi, 1.63);
    EXPECT_LT((Vec3(parts[0].segment<3>(6 * i)) - ref).norm(), 1e-12 * ref.norm());
    EXPECT_EQ(parts[0].segment<3>(6 * i + 3).norm(), 0.0);
  }
  // The velocities balance the forces, and are linear in the conservative terms: the
  // magnetic and repulsive parts' velocities add up to the whole.
  const Eigen::VectorXd v = m.velocities(x, psi);
  EXPECT_LT(m.forces(x, v, psi, RpyTerms{}).cwiseAbs().maxCoeff(),
            1e-10 * all.cwiseAbs().maxCoeff());
  const Eigen::VectorXd v_mag = m.velocities(x, psi, RpyTerms{true, false, true, true});
  const Eigen::VectorXd v_rep = m.velocities(x, psi, RpyTerms{false, true, true, true});
  EXPECT_LT((v - v_mag - v_rep).cwiseAbs().maxCoeff(), 1e-12 * v.cwiseAbs().maxCoeff());
  // Switching the magnetic term off in the scenario removes exactly its part.
  auto sim2 = make_simulation(scenes::without_magnetic(p));
  const Eigen::VectorXd no_mag = as_rpy(*sim2).forces(x, uw, psi, RpyTerms{});
  EXPECT_LT((no_mag + parts[0] - all).cwiseAbs().maxCoeff(),
            1e-13 * (1 + all.cwiseAbs().maxCoeff()));
}

TEST(RpyModel, ChainFollowsBelowItsOwnCriticalFrequencyAndBreaksAbove) {
  // Fig. 3's regimes for N = 7 at 0.4, 0.8, 1.6 and 3.2 of the model's own w_c.
  for (const double k : {0.4, 0.8, 1.6, 3.2}) {
    SCOPED_TRACE(k);
    auto sim = make_simulation(rpy_chain(7, k * scenes::kRpyCriticalRatio7, 3.0));
    const ChainRunResult r = run_chain(*sim, ChainRunOptions{});
    ASSERT_TRUE(r.completed) << r.error;
    ASSERT_EQ(r.broke, k > 1);
    if (k < 1) {  // follows, bent by less than 45 degrees at its centre
      ASSERT_TRUE(std::isfinite(r.steady_phase_lag));
      EXPECT_LT(r.steady_central_angle, M_PI / 4);
    } else {  // breaks at its centre, periodically, and re-attaches
      EXPECT_TRUE(BreakupTracker::is_central_bond(r.first_breakup_bond, 7)) << r.first_breakup_bond;
      EXPECT_GE(r.breakups, 2);
      EXPECT_GE(r.reattachments, 1);
    }
  }
}

// In a periodic box a chain moves as in unbounded fluid when the box is large (no net
// force acts, so the images' mean flow cancels and what is left falls as 1/L^3), and a
// pair split by the box's boundary moves as the same pair side by side (the pairs and the
// mobility at their nearest image).
TEST(RpyModel, APeriodicBoxIsUnboundedFluidWhenLargeAndHasNoSeamAtItsBoundary) {
  Vec3s x = scenes::bent_chain(4);
  Params free = scenes::beads_at(x, "rpy");
  Params box = free;
  box.fluid.rpy_box = "periodic";
  box.box.lx = box.box.ly = box.box.lz = 200;
  const auto v_free = as_rpy(*make_simulation(free)).velocities(x, 0.4);
  const auto v_box = as_rpy(*make_simulation(box)).velocities(x, 0.4);
  EXPECT_GT(v_free.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((v_box - v_free).cwiseAbs().maxCoeff(), 1e-4 * v_free.cwiseAbs().maxCoeff());
  box.box.lx = box.box.lz = 16;
  box.box.ly = 8;
  auto sim = make_simulation(box);
  const auto side_by_side = as_rpy(*sim).velocities(x, 0.4);
  EXPECT_GT((side_by_side - v_free).cwiseAbs().maxCoeff(), 1e-3 * v_free.cwiseAbs().maxCoeff());
  Vec3s split = x;
  split[0] += Vec3(16, -8, 16);  // bead 0 one box over: its image is where it was
  split[3] += Vec3(-16, 0, 0);
  const auto across = as_rpy(*sim).velocities(split, 0.4);
  EXPECT_LT((across - side_by_side).cwiseAbs().maxCoeff(), 1e-10 * side_by_side.cwiseAbs().maxCoeff());
}

TEST(RpyModel, BadKeysAreRefusedNamingTheKey) {
  auto first_key = [](const Params& p) -> std::string {
    const auto errors = validate(p);
    return errors.empty() ? "accepted" : errors.front().key;
  };
  Params p = rpy_chain(7, 1, 1);
  EXPECT_EQ(first_key(p), "accepted");
  p.lubrication.min_gap = 1e-5;  // below the exact squeeze's table
  EXPECT_EQ(first_key(p), "lubrication.min_gap");
  p = rpy_chain(7, 1, 1);
  p.lubrication.cutoff = 5;  // beyond it
  EXPECT_EQ(first_key(p), "lubrication.cutoff");
  p.lubrication.near_field = "eq31";  // Eq. 31 has no table
  EXPECT_EQ(first_key(p), "accepted");
  p = rpy_chain(401, 1, 1);
  EXPECT_EQ(first_key(p), "beads.count");
  p = rpy_chain(7, 1, 1);
  p.fluid.rpy_box = "periodic";
  p.box.lx = p.box.lz = 32;
  p.box.ly = 3.5;  // below 4 radii
  EXPECT_EQ(first_key(p), "box.ly");
  p.box.ly = 16;
  EXPECT_EQ(first_key(p), "accepted");
  p.box.lx = 12;  // the chain of 7 does not fit across
  EXPECT_EQ(first_key(p), "box.lx");
  // Values outside a key's choices, through the schema the loader uses.
  const ParamSpec* near = find_param("lubrication.near_field");
  ASSERT_NE(near, nullptr);
  EXPECT_NE(check_value(*near, ParamValue(std::string("exactly"))), "");
  const ParamSpec* model = find_param("fluid.model");
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(check_value(*model, ParamValue(std::string("rpy"))), "");
  EXPECT_NE(check_value(*model, ParamValue(std::string("rpy2"))), "");
  p = rpy_chain(7, 1, 1);
  p.fluid.model = "rpy2";
  try {
    make_simulation(p);
    ADD_FAILURE() << "accepted";
  } catch (const ParamException& e) {
    EXPECT_EQ(e.key(), "fluid.model");
  }
}
