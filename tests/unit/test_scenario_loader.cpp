// Tests of the scenario loader (app/scenario/scenario_loader) against the key table
// (engine/param_schema): strict checking of keys, types, ranges and cross-field rules,
// `--set key=value` overrides, and the effective scenario text. Messages are compared
// exactly where practical: `source:line:column: key: reason`, or `--set key: reason`.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "app/scenario/scenario_loader.hpp"
#include "app/scenario/toml_depth_guard.hpp"
#include "engine/param_schema.hpp"
#include "engine/params.hpp"

namespace mc = magchain;

namespace {

using Strings = std::vector<std::string>;

// The smallest complete scenario: one field frequency and one run length. Tests put
// their own lines before it (so their line numbers are easy to count) or after it.
const char* const kMinimal =
    "[field]\n"
    "omega_ratio = 1.6\n"
    "[time]\n"
    "rotations = 2\n";

// The messages of a scenario that must be refused; fails the test if it loads.
Strings errors_of(const std::string& text, const Strings& overrides = {}) {
  try {
    mc::parse_scenario(text, "test.toml", overrides);
  } catch (const mc::ScenarioError& e) {
    return e.messages();
  }
  ADD_FAILURE() << "the scenario loaded, but it should have been refused:\n" << text;
  return {};
}

// A scenario that must load; fails the test (with the messages) if it is refused.
mc::Scenario load(const std::string& text, const Strings& overrides = {}) {
  try {
    return mc::parse_scenario(text, "test.toml", overrides);
  } catch (const mc::ScenarioError& e) {
    ADD_FAILURE() << "the scenario was refused:\n" << e.what();
  }
  return {};
}

std::string joined(const Strings& m) {
  std::string s;
  for (const auto& line : m) s += "  " + line + "\n";
  return s;
}

// Exactly one message, equal to `expected`.
void expect_single(const Strings& messages, const std::string& expected) {
  ASSERT_EQ(messages.size(), 1u) << joined(messages);
  EXPECT_EQ(messages[0], expected);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Valid scenarios
// ---------------------------------------------------------------------------------------------

TEST(ScenarioLoad, CompleteScenarioLandsInParams) {
  const std::string text =
      "name = \"full\"\n"
      "description = \"every section\"\n"
      "[beads]\n"
      "count = 9\n"
      "radius = 1.5\n"
      "density = 2.5\n"
      "gap = 0.01\n"
      "[fluid]\n"
      "model = \"stokes\"\n"
      "dynamics = \"inertial\"\n"
      "viscosity = 0.3\n"
      "density = 1.2\n"
      "[magnetic]\n"
      "enabled = true\n"
      "F0 = 2.0\n"
      "[field]\n"
      "omega = 0.004\n"
      "phase = 0.25\n"
      "[repulsion]\n"
      "enabled = true\n"
      "F = 0.03\n"
      "range = 0.002\n"
      "cutoff_ranges = 30\n"
      "shifted = true\n"
      "[lubrication]\n"
      "enabled = false\n"
      "cutoff = 0.8\n"
      "min_gap = 0.002\n"
      "shifted = true\n"
      "[time]\n"
      "dt = 0.05\n"
      "duration = 500.0\n"
      "samples_per_rotation = 50\n"
      "max_substeps = 64\n"
      "[diagnostics]\n"
      "breakup_factor = 3.0\n"
      "[units]\n"
      "B0 = 0.02\n"
      "a = 1e-6\n"
      "chi = 1.2\n"
      "f = 0.5\n"
      "eta = 2e-3\n";
  const mc::Scenario sc = load(text);
  const mc::Params& p = sc.params;
  EXPECT_EQ(sc.source, "test.toml");
  EXPECT_EQ(p.name, "full");
  EXPECT_EQ(p.description, "every section");
  EXPECT_EQ(p.beads.count, 9);
  EXPECT_DOUBLE_EQ(p.beads.radius, 1.5);
  EXPECT_DOUBLE_EQ(p.beads.density, 2.5);
  EXPECT_EQ(p.beads.layout, "straight");
  EXPECT_DOUBLE_EQ(p.beads.gap, 0.01);
  EXPECT_EQ(p.fluid.model, "stokes");
  EXPECT_EQ(p.fluid.dynamics, "inertial");
  EXPECT_DOUBLE_EQ(p.fluid.viscosity, 0.3);
  EXPECT_DOUBLE_EQ(p.fluid.density, 1.2);
  EXPECT_TRUE(p.magnetic.enabled);
  EXPECT_DOUBLE_EQ(p.magnetic.F0, 2.0);
  EXPECT_DOUBLE_EQ(p.field.omega, 0.004);
  EXPECT_FALSE(p.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(p.field.phase, 0.25);
  EXPECT_DOUBLE_EQ(p.repulsion.F, 0.03);
  EXPECT_DOUBLE_EQ(p.repulsion.range, 0.002);
  EXPECT_DOUBLE_EQ(p.repulsion.cutoff_ranges, 30.0);
  EXPECT_TRUE(p.repulsion.shifted);
  EXPECT_FALSE(p.lubrication.enabled);
  EXPECT_DOUBLE_EQ(p.lubrication.cutoff, 0.8);
  EXPECT_DOUBLE_EQ(p.lubrication.min_gap, 0.002);
  EXPECT_TRUE(p.lubrication.shifted);
  EXPECT_DOUBLE_EQ(p.time.dt, 0.05);
  EXPECT_DOUBLE_EQ(p.time.duration, 500.0);
  EXPECT_DOUBLE_EQ(p.time.rotations, 0.0);
  EXPECT_DOUBLE_EQ(p.time.samples_per_rotation, 50.0);
  EXPECT_EQ(p.time.max_substeps, 64);
  EXPECT_DOUBLE_EQ(p.diagnostics.breakup_factor, 3.0);
  EXPECT_TRUE(p.units.given);
  EXPECT_DOUBLE_EQ(p.units.B0, 0.02);
  EXPECT_DOUBLE_EQ(p.units.a, 1e-6);
  EXPECT_DOUBLE_EQ(p.units.chi, 1.2);
  EXPECT_DOUBLE_EQ(p.units.f, 0.5);
  EXPECT_DOUBLE_EQ(p.units.eta, 2e-3);
}

TEST(ScenarioLoad, KeysNotGivenKeepTheirDefaults) {
  const mc::Scenario sc = load(kMinimal);
  const mc::Params defaults;
  EXPECT_EQ(sc.params.name, defaults.name);
  EXPECT_EQ(sc.params.beads.count, defaults.beads.count);
  EXPECT_EQ(sc.params.fluid.dynamics, defaults.fluid.dynamics);
  EXPECT_DOUBLE_EQ(sc.params.fluid.viscosity, defaults.fluid.viscosity);
  EXPECT_DOUBLE_EQ(sc.params.field.omega_ratio, 1.6);
  EXPECT_TRUE(sc.params.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(sc.params.time.rotations, 2.0);
  EXPECT_FALSE(sc.params.units.given);
}

TEST(ScenarioLoad, IntegerAcceptedForRealKey) {
  const mc::Scenario sc = load(std::string("[beads]\nradius = 1\n[fluid]\nviscosity = 2\n") +
                               kMinimal);
  EXPECT_DOUBLE_EQ(sc.params.beads.radius, 1.0);
  EXPECT_DOUBLE_EQ(sc.params.fluid.viscosity, 2.0);
}

TEST(ScenarioLoad, ExplicitPositionsLoad) {
  const mc::Scenario sc = load(
      "[beads]\n"
      "count = 3\n"
      "layout = \"positions\"\n"
      "positions = [[0, 0, 0], [2.5, 0, 0], [5, 0.5, 0]]\n"
      "[field]\n"
      "omega = 0.001\n"
      "[time]\n"
      "rotations = 1\n");
  ASSERT_EQ(sc.params.beads.positions.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.params.beads.positions[1].x(), 2.5);
  EXPECT_DOUBLE_EQ(sc.params.beads.positions[2].y(), 0.5);
  EXPECT_EQ(sc.params.beads.layout, "positions");
}

// ---------------------------------------------------------------------------------------------
// Unknown keys and tables
// ---------------------------------------------------------------------------------------------

TEST(ScenarioUnknown, TopLevelKeyWithSuggestion) {
  expect_single(errors_of(std::string("nmae = \"x\"\n") + kMinimal),
                "test.toml:1:8: nmae: unknown key (did you mean 'name'?)");
}

TEST(ScenarioUnknown, NestedKeyWithSuggestion) {
  expect_single(errors_of(std::string("[fluid]\nviscosty = 0.3\n") + kMinimal),
                "test.toml:2:12: fluid.viscosty: unknown key (did you mean 'fluid.viscosity'?)");
}

TEST(ScenarioUnknown, KeyFarFromAnyHasNoSuggestion) {
  expect_single(errors_of(std::string("[beads]\nwobble_amplitude = 3\n") + kMinimal),
                "test.toml:2:20: beads.wobble_amplitude: unknown key");
}

TEST(ScenarioUnknown, Table) {
  // The whole table is refused once (its keys are not listed one by one).
  expect_single(errors_of(std::string("[flows]\nspeed = 1\nx = 2\n") + kMinimal),
                "test.toml:1:1: flows: unknown key");
}

TEST(ScenarioUnknown, ValueWhereATableIsExpected) {
  expect_single(errors_of(std::string("fluid = 3\n") + kMinimal),
                "test.toml:1:9: fluid: expected a table of keys");
}

// ---------------------------------------------------------------------------------------------
// Wrong types
// ---------------------------------------------------------------------------------------------

TEST(ScenarioType, StringForInteger) {
  expect_single(errors_of(std::string("[beads]\ncount = \"seven\"\n") + kMinimal),
                "test.toml:2:9: beads.count: expected an integer");
}

TEST(ScenarioType, FloatForInteger) {
  expect_single(errors_of(std::string("[beads]\ncount = 7.5\n") + kMinimal),
                "test.toml:2:9: beads.count: expected an integer");
}

TEST(ScenarioType, NumberForString) {
  expect_single(errors_of(std::string("[fluid]\nmodel = 3\n") + kMinimal),
                "test.toml:2:9: fluid.model: expected a string");
}

TEST(ScenarioType, IntegerForBoolean) {
  expect_single(errors_of(std::string("[magnetic]\nenabled = 1\n") + kMinimal),
                "test.toml:2:11: magnetic.enabled: expected a boolean (true or false)");
}

TEST(ScenarioType, StringForReal) {
  expect_single(errors_of(std::string("[fluid]\nviscosity = \"thick\"\n") + kMinimal),
                "test.toml:2:13: fluid.viscosity: expected a number");
}

// ---------------------------------------------------------------------------------------------
// Out of range, cross-field and unavailable values
// ---------------------------------------------------------------------------------------------

TEST(ScenarioRange, NegativeViscosity) {
  expect_single(errors_of(std::string("[fluid]\nviscosity = -0.2\n") + kMinimal),
                "test.toml:2:13: fluid.viscosity: must be in (0, 1e+12], got -0.2");
}

// A kernel too narrow for its lattice: at h = 0.5 dx the fluid at rest started 53 % off
// its density (review C8). The bound 0.75 keeps the lattice sum of the kernel within 1 %
// (SphFlow.TheNarrowestKernelAllowedGivesTheRestDensityWithinOnePercent).
TEST(ScenarioRange, AKernelTooNarrowForTheLatticeIsRefused) {
  expect_single(errors_of(std::string("[fluid]\nh_over_dx = 0.5\n") + kMinimal),
                "test.toml:2:13: fluid.h_over_dx: must be in [0.75, 4], got 0.5");
}

TEST(ScenarioRange, ZeroViscosityIsOutsideTheOpenRange) {
  expect_single(errors_of(std::string("[fluid]\nviscosity = 0.0\n") + kMinimal),
                "test.toml:2:13: fluid.viscosity: must be in (0, 1e+12], got 0");
}

TEST(ScenarioRange, InfiniteValueIsRefused) {
  expect_single(errors_of(std::string("[fluid]\nviscosity = inf\n") + kMinimal),
                "test.toml:2:13: fluid.viscosity: must be in (0, 1e+12], got inf");
}

TEST(ScenarioRange, ZeroCount) {
  // 0 beads is a fluid-only run, which only the sph model has.
  const Strings zero = errors_of(std::string("[beads]\ncount = 0\n") + kMinimal);
  ASSERT_FALSE(zero.empty());
  EXPECT_EQ(zero[0], "test.toml:2:9: beads.count: the stokes model needs at least one bead");
  expect_single(errors_of(std::string("[beads]\ncount = -1\n") + kMinimal),
                "test.toml:2:9: beads.count: must be in [0, 10000], got -1");
}

TEST(ScenarioRange, CountTooBig) {
  expect_single(errors_of(std::string("[beads]\ncount = 20000\n") + kMinimal),
                "test.toml:2:9: beads.count: must be in [0, 10000], got 20000");
}

TEST(ScenarioRange, MinGapNotBelowCutoff) {
  expect_single(
      errors_of(std::string("[lubrication]\ncutoff = 0.5\nmin_gap = 0.5\n") + kMinimal),
      "test.toml:3:11: lubrication.min_gap: must be below lubrication.cutoff");
  // Each value is in its own range; only the pair is inconsistent.
  expect_single(
      errors_of(std::string("[lubrication]\ncutoff = 0.5\nmin_gap = 0.75\n") + kMinimal),
      "test.toml:3:11: lubrication.min_gap: must be below lubrication.cutoff");
  // Without lubrication the pair does not matter.
  load(std::string("[lubrication]\nenabled = false\ncutoff = 0.5\nmin_gap = 0.75\n") +
       kMinimal);
}

TEST(ScenarioRange, UnknownChoice) {
  expect_single(
      errors_of(std::string("[fluid]\nmodel = \"lbm\"\n") + kMinimal),
      "test.toml:2:9: fluid.model: must be one of \"stokes\" | \"rpy\" | \"sph\", got \"lbm\"");
  expect_single(
      errors_of(std::string("[fluid]\ndynamics = \"fast\"\n") + kMinimal),
      "test.toml:2:12: fluid.dynamics: must be one of \"overdamped\" | \"inertial\", got \"fast\"");
}

TEST(ScenarioRange, SphChainMustFitTheBoxAndBeadsNeedParticles) {
  // The default box (6 x 6 x 6) cannot hold the default chain of 7 beads.
  Strings m = errors_of(std::string("[fluid]\nmodel = \"sph\"\n") + kMinimal);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0].rfind("test.toml: box.lx: the chain of 7 beads", 0), 0u) << m[0];
  m = errors_of(std::string("[fluid]\nmodel = \"sph\"\ndx = 0.75\n[box]\nlx = 30\nly = 7.5\nlz = 30\n") +
                kMinimal);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0].rfind("test.toml:3:6: fluid.dx: a bead of radius 1 holds too few lattice particles", 0),
            0u)
      << m[0];
  EXPECT_NO_THROW(mc::parse_scenario(
      "[fluid]\nmodel = \"sph\"\n[beads]\ncount = 0\n[field]\nomega = 0.0\n[time]\nduration = 1.0\n",
      "test.toml"));
}

TEST(ScenarioLoad, TheSphNormalCutOffFollowsTheResolutionAndIsPinned) {
  const std::string tail = "[beads]\ncount = 2\n[box]\nlx = 12\nly = 8\nlz = 12\n" + std::string(kMinimal);
  // Not given: 0.625 dx to 1e-4 a, written into the effective scenario as a number.
  for (const auto& [dx, want] : {std::pair<const char*, double>{"0.5", 0.3125},
                                 {"0.3333333333333333", 0.2083},
                                 {"0.25", 0.1563}}) {
    const mc::Scenario sc = load("[fluid]\nmodel = \"sph\"\ndx = " + std::string(dx) + "\n" + tail);
    EXPECT_EQ(sc.params.lubrication.sph_cutoff, want) << dx;
    EXPECT_EQ(mc::effective_sph_cutoff(sc.params), want) << dx;
    const mc::Scenario again = mc::parse_scenario(sc.effective, "effective.toml");
    EXPECT_EQ(again.params.lubrication.sph_cutoff, want) << sc.effective;
    EXPECT_NE(std::find(sc.defaulted.begin(), sc.defaulted.end(),
                        "lubrication.sph_cutoff = " + mc::format_value(want)),
              sc.defaulted.end()) << dx;
  }
  // Given as 0: the same default, and the effective scenario says the number, not 0.
  const mc::Scenario zero =
      load("[fluid]\nmodel = \"sph\"\ndx = 0.5\n[lubrication]\nsph_cutoff = 0\n" + tail);
  EXPECT_EQ(zero.params.lubrication.sph_cutoff, 0.3125);
  EXPECT_EQ(toml::parse(zero.effective)["lubrication"]["sph_cutoff"].value<double>(), 0.3125)
      << zero.effective;
  // Given: kept, whatever the resolution.
  const mc::Scenario given =
      load("[fluid]\nmodel = \"sph\"\ndx = 0.5\n[lubrication]\nsph_cutoff = 0.125\n" + tail);
  EXPECT_EQ(given.params.lubrication.sph_cutoff, 0.125);
  EXPECT_EQ(given.params.lubrication.sph_cutoff_tangential, 0.125);
  // The minimum gap is checked against the cut-off that acts.
  const Strings m = errors_of("[fluid]\nmodel = \"sph\"\ndx = 0.25\n[lubrication]\nmin_gap = 0.16\nsph_cutoff_tangential = 0.2\n" + tail);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0], "test.toml:5:11: lubrication.min_gap: must be below lubrication.sph_cutoff (0.1563 a)");
}

TEST(ScenarioRange, TheNoSlipCurvatureTermNeedsTheRigidReference) {
  const std::string tail = "[beads]\ncount = 0\n[field]\nomega = 0.0\n[time]\nduration = 1.0\n";
  const Strings m = errors_of(
      "[fluid]\nmodel = \"sph\"\nno_slip_curvature = true\nno_slip_reference = \"surface\"\n" + tail);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0].rfind("test.toml:3:21: fluid.no_slip_curvature: the curvature term extrapolates", 0), 0u)
      << m[0];
  EXPECT_NO_THROW(mc::parse_scenario("[fluid]\nmodel = \"sph\"\nno_slip_curvature = true\n" + tail,
                                     "test.toml"));
  // The term is on by default: the authors' reference alone is refused with what to set.
  const Strings alone =
      errors_of("[fluid]\nmodel = \"sph\"\nno_slip_reference = \"surface\"\n" + tail);
  ASSERT_EQ(alone.size(), 1u) << joined(alone);
  EXPECT_NE(alone[0].find("fluid.no_slip_curvature: the curvature term"), std::string::npos)
      << alone[0];
  EXPECT_NE(alone[0].find("set fluid.no_slip_curvature = false"), std::string::npos) << alone[0];
  EXPECT_NO_THROW(mc::parse_scenario(
      "[fluid]\nmodel = \"sph\"\nno_slip_reference = \"surface\"\nno_slip_curvature = false\n" +
          tail,
      "test.toml"));
}

// ---------------------------------------------------------------------------------------------
// Exclusive groups: field.omega / field.omega_ratio, time.rotations / time.duration
// ---------------------------------------------------------------------------------------------

TEST(ScenarioExclusive, BothOmegaAndOmegaRatio) {
  expect_single(
      errors_of("[field]\nomega = 0.001\nomega_ratio = 1.6\n[time]\nrotations = 2\n"),
      "test.toml:3:15: field.omega_ratio: give only one of field.omega and field.omega_ratio");
}

TEST(ScenarioExclusive, NeitherOmegaNorOmegaRatio) {
  expect_single(errors_of("[time]\nrotations = 2\n"),
                "test.toml: give one of field.omega or field.omega_ratio");
}

TEST(ScenarioExclusive, BothRotationsAndDuration) {
  expect_single(
      errors_of("[field]\nomega_ratio = 1.6\n[time]\nrotations = 2\nduration = 100\n"),
      "test.toml:5:12: time.duration: give only one of time.rotations and time.duration");
}

TEST(ScenarioExclusive, NeitherRotationsNorDuration) {
  expect_single(errors_of("[field]\nomega_ratio = 1.6\n"),
                "test.toml: give one of time.rotations or time.duration");
}

TEST(ScenarioExclusive, EmptyScenarioNeedsBothGroups) {
  const Strings m = errors_of("");
  ASSERT_EQ(m.size(), 2u) << joined(m);
  EXPECT_EQ(m[0], "test.toml: give one of field.omega or field.omega_ratio");
  EXPECT_EQ(m[1], "test.toml: give one of time.rotations or time.duration");
}

TEST(ScenarioExclusive, RotationsNeedARotatingField) {
  expect_single(errors_of("[field]\nomega = 0\n[time]\nrotations = 2\n"),
                "test.toml:4:13: time.rotations: the field does not rotate (omega = 0); give "
                "time.duration");
  const mc::Scenario sc = load("[field]\nomega = 0\n[time]\nduration = 10\n");
  EXPECT_FALSE(sc.params.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(sc.params.time.duration, 10.0);
}

// ---------------------------------------------------------------------------------------------
// --set overrides
// ---------------------------------------------------------------------------------------------

TEST(ScenarioOverride, ChangesAValue) {
  const mc::Scenario sc =
      load(std::string("[fluid]\nviscosity = 0.2\n") + kMinimal, {"fluid.viscosity=0.5"});
  EXPECT_DOUBLE_EQ(sc.params.fluid.viscosity, 0.5);
  EXPECT_TRUE(contains(sc.effective, "viscosity = 0.5")) << sc.effective;
}

TEST(ScenarioOverride, SpacesAroundTheEqualsSign) {
  const mc::Scenario sc = load(kMinimal, {"fluid.viscosity = 0.5"});
  EXPECT_DOUBLE_EQ(sc.params.fluid.viscosity, 0.5);
}

TEST(ScenarioOverride, LaterOverrideWins) {
  const mc::Scenario sc = load(kMinimal, {"fluid.viscosity=0.5", "fluid.viscosity=0.7"});
  EXPECT_DOUBLE_EQ(sc.params.fluid.viscosity, 0.7);
}

// An override hidden by a later one of the same key (as `run --size` comes after
// `--set render.width=...`) is still checked: a bad value is refused, not ignored.
TEST(ScenarioOverride, AnOverriddenOverrideIsStillChecked) {
  expect_single(errors_of(kMinimal, {"fluid.viscosity=-1", "fluid.viscosity=0.7"}),
                "--set fluid.viscosity: must be in (0, 1e+12], got -1");
  expect_single(errors_of(kMinimal, {"render.width=0", "render.width=320"}),
                "--set render.width: must be in [16, 16384], got 0");
}

TEST(ScenarioOverride, BareWordIsAString) {
  const mc::Scenario sc = load(kMinimal, {"fluid.dynamics=inertial"});
  EXPECT_EQ(sc.params.fluid.dynamics, "inertial");
  const mc::Scenario quoted = load(kMinimal, {"fluid.dynamics=\"inertial\""});
  EXPECT_EQ(quoted.params.fluid.dynamics, "inertial");
  const mc::Scenario words = load(kMinimal, {"name=my first run"});
  EXPECT_EQ(words.params.name, "my first run");
}

// The name is the default output folder out/<name>: a name that would leave out/ or
// write into it directly is refused.
TEST(ScenarioOverride, NamesThatAreNotOneFolderAreRefused) {
  for (const char* bad : {"name=../../escaped", "name=a/b", "name=/tmp/x", "name=..", "name=\"\"",
                          "name=\"a\\nb\""}) {
    const Strings m = errors_of(kMinimal, {bad});
    ASSERT_EQ(m.size(), 1u) << bad << ": " << joined(m);
    EXPECT_TRUE(contains(m[0], "name: ")) << m[0];
    EXPECT_TRUE(contains(m[0], "cannot name the folder out/<name>")) << m[0];
  }
  EXPECT_EQ(load(kMinimal, {"name=run-1.b_2"}).params.name, "run-1.b_2");
}

TEST(ScenarioOverride, OmegaReplacesOmegaRatio) {
  const mc::Scenario sc = load(kMinimal, {"field.omega=0.001"});
  EXPECT_FALSE(sc.params.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(sc.params.field.omega, 0.001);
  EXPECT_FALSE(contains(sc.effective, "omega_ratio")) << sc.effective;
}

TEST(ScenarioOverride, OmegaRatioReplacesOmega) {
  const mc::Scenario sc =
      load("[field]\nomega = 0.001\n[time]\nrotations = 2\n", {"field.omega_ratio=0.5"});
  EXPECT_TRUE(sc.params.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(sc.params.field.omega_ratio, 0.5);
}

TEST(ScenarioOverride, DurationReplacesRotations) {
  const mc::Scenario sc = load(kMinimal, {"time.duration=100"});
  EXPECT_DOUBLE_EQ(sc.params.time.duration, 100.0);
  EXPECT_DOUBLE_EQ(sc.params.time.rotations, 0.0);
}

TEST(ScenarioOverride, BothKeysOfAGroupConflict) {
  expect_single(errors_of(kMinimal, {"field.omega=0.001", "field.omega_ratio=1"}),
                "--set field.omega_ratio: give only one of field.omega and field.omega_ratio");
}

TEST(ScenarioOverride, CreatesATableAbsentFromTheFile) {
  const mc::Scenario sc = load(kMinimal, {"lubrication.cutoff=0.5", "units.B0=0.02"});
  EXPECT_DOUBLE_EQ(sc.params.lubrication.cutoff, 0.5);
  EXPECT_TRUE(sc.params.units.given);
  EXPECT_DOUBLE_EQ(sc.params.units.B0, 0.02);
  EXPECT_TRUE(contains(sc.effective, "[lubrication]")) << sc.effective;
  EXPECT_TRUE(contains(sc.effective, "[units]")) << sc.effective;
}

TEST(ScenarioOverride, Malformed) {
  expect_single(errors_of(kMinimal, {"novalue"}), "--set novalue: expected key=value");
  expect_single(errors_of(kMinimal, {"=0.5"}), "--set =0.5: expected key=value");
}

TEST(ScenarioOverride, UnknownKeyWithSuggestion) {
  expect_single(errors_of(kMinimal, {"fluid.viscosty=0.5"}),
                "--set fluid.viscosty: unknown key (did you mean 'fluid.viscosity'?)");
}

TEST(ScenarioOverride, BadValueNamesTheSetKey) {
  expect_single(errors_of(kMinimal, {"fluid.viscosity=-1"}),
                "--set fluid.viscosity: must be in (0, 1e+12], got -1");
  expect_single(errors_of(kMinimal, {"beads.count=many"}),
                "--set beads.count: expected an integer");
  expect_single(errors_of(kMinimal, {"fluid.viscosity="}),
                "--set fluid.viscosity: expected a number");
  // The override replaces a good value from the file; the message still names --set.
  expect_single(errors_of(std::string("[beads]\ncount = 7\n") + kMinimal, {"beads.count=-2"}),
                "--set beads.count: must be in [0, 10000], got -2");
}

TEST(ScenarioOverride, CrossFieldErrorNamesTheSetKey) {
  expect_single(errors_of(kMinimal, {"lubrication.min_gap=1"}),
                "--set lubrication.min_gap: must be below lubrication.cutoff");
}

// ---------------------------------------------------------------------------------------------
// Explicit bead positions
// ---------------------------------------------------------------------------------------------

namespace {
std::string positions_scenario(int count, const std::string& layout,
                               const std::string& positions) {
  return "[beads]\ncount = " + std::to_string(count) + "\nlayout = \"" + layout +
         "\"\npositions = " + positions + "\n[field]\nomega = 0.001\n[time]\nrotations = 1\n";
}
}  // namespace

TEST(ScenarioPositions, WrongNumberOfPositions) {
  expect_single(errors_of(positions_scenario(3, "positions", "[[0, 0, 0], [2.5, 0, 0]]")),
                "test.toml:4:13: beads.positions: has 2 entries but beads.count is 3");
}

TEST(ScenarioPositions, OverlappingBeads) {
  const Strings m =
      errors_of(positions_scenario(3, "positions", "[[0, 0, 0], [2.5, 0, 0], [4, 0, 0]]"));
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0],
            "test.toml:4:13: beads.positions: beads 1 and 2 overlap (centre distance 1.5 < "
            "2a = 2)");
}

// Finite but absurd positions (their squared distances overflow) are refused up front.
TEST(ScenarioPositions, PositionsFarBeyondAnyChainAreRefused) {
  expect_single(errors_of(positions_scenario(2, "positions", "[[0, 0, 1e300], [2.5, 0, 0]]")),
                "test.toml:4:13: beads.positions: bead 0 at (0, 0, 1e+300) is beyond +-1e6 a of "
                "the origin");
  load(positions_scenario(2, "positions", "[[0, 0, 999999], [2.5, 0, 0]]"));
}

TEST(ScenarioPositions, TouchingBeadsDoNotOverlap) {
  load(positions_scenario(2, "positions", "[[0, 0, 0], [2, 0, 0]]"));
}

TEST(ScenarioPositions, GivenWithStraightLayout) {
  expect_single(errors_of(positions_scenario(2, "straight", "[[0, 0, 0], [2.5, 0, 0]]")),
                "test.toml:4:13: beads.positions: given, but beads.layout is \"straight\"");
}

TEST(ScenarioPositions, MalformedEntry) {
  expect_single(errors_of(positions_scenario(2, "positions", "[[0, 0, 0], [1, 2]]")),
                "test.toml:4:13: beads.positions: entry 1 is not [x, y, z]");
  expect_single(errors_of(positions_scenario(2, "positions", "[[0, 0, 0], [1, \"y\", 2]]")),
                "test.toml:4:13: beads.positions: entry 1 has a non-number coordinate");
  expect_single(errors_of(positions_scenario(2, "positions", "3")),
                "test.toml:4:13: beads.positions: expected a list of [x, y, z]");
}

// ---------------------------------------------------------------------------------------------
// Syntax errors and several errors at once
// ---------------------------------------------------------------------------------------------

TEST(ScenarioSyntax, ReportsLineAndColumn) {
  const Strings m = errors_of("name = \"x\"\n[beads\ncount = 3\n");
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0].rfind("test.toml:2:7: TOML syntax error: ", 0), 0u) << m[0];

  const Strings m2 = errors_of("[beads]\ncount = = 3\n");
  ASSERT_EQ(m2.size(), 1u) << joined(m2);
  EXPECT_EQ(m2[0].rfind("test.toml:2:9: TOML syntax error: ", 0), 0u) << m2[0];
}

TEST(ScenarioSyntax, DuplicateTableIsASyntaxError) {
  const Strings m = errors_of("[beads]\ncount = 3\n[beads]\nradius = 1\n");
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_EQ(m[0].rfind("test.toml:3:", 0), 0u) << m[0];
  EXPECT_TRUE(contains(m[0], "TOML syntax error")) << m[0];
}

TEST(ScenarioErrors, AllAreReportedAtOnce) {
  const std::string text =
      "nmae = \"x\"\n"          // 1: unknown key
      "[beads]\n"               // 2
      "count = -1\n"            // 3: out of range
      "radius = \"big\"\n"      // 4: wrong type
      "[fluid]\n"               // 5
      "viscosity = -1\n"        // 6: out of range
      "model = 3\n"             // 7: wrong type
      "[field]\n"               // 8
      "omega_ratio = 1\n";      // 9; no run length: missing group
  const Strings m = errors_of(text, {"fluid.dynamics=fast", "magnetic.F00=1"});
  const Strings expected = {
      "--set magnetic.F00: unknown key (did you mean 'magnetic.F0'?)",
      "test.toml:3:9: beads.count: must be in [0, 10000], got -1",
      "test.toml:4:10: beads.radius: expected a number",
      "--set fluid.dynamics: must be one of \"overdamped\" | \"inertial\", got \"fast\"",
      "test.toml:7:9: fluid.model: expected a string",
      "test.toml:6:13: fluid.viscosity: must be in (0, 1e+12], got -1",
      "test.toml:1:8: nmae: unknown key (did you mean 'name'?)",
      "test.toml: give one of time.rotations or time.duration",
  };
  ASSERT_EQ(m.size(), expected.size()) << joined(m);
  // Every one is reported; the order (overrides, then the keys in table order) is not part
  // of the contract, so compare as sets.
  EXPECT_EQ(std::multiset<std::string>(m.begin(), m.end()),
            std::multiset<std::string>(expected.begin(), expected.end()))
      << joined(m);
  // The exception's text lists them all, one a line.
  try {
    mc::parse_scenario(text, "test.toml", {"fluid.dynamics=fast", "magnetic.F00=1"});
  } catch (const mc::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(static_cast<std::size_t>(std::count(what.begin(), what.end(), '\n')),
              expected.size() - 1);
  }
}

TEST(ScenarioErrors, CrossFieldChecksWaitForValidValues) {
  // With an invalid value, the cross-field checks are not run (they would see defaults).
  const Strings m =
      errors_of(std::string("[fluid]\nviscosity = -1\n[lubrication]\nmin_gap = 1\n") + kMinimal);
  expect_single(m, "test.toml:2:13: fluid.viscosity: must be in (0, 1e+12], got -1");
}

// ---------------------------------------------------------------------------------------------
// The effective scenario text
// ---------------------------------------------------------------------------------------------

TEST(ScenarioEffective, RoundTrip) {
  const std::string text =
      "name = \"trip\"\n"
      "description = \"it's a \\\"round\\\" trip\"\n"
      "[beads]\n"
      "count = 5\n"
      "radius = 1\n"
      "[fluid]\n"
      "viscosity = 0.2\n"
      "[field]\n"
      "omega_ratio = 1.6\n"
      "phase = 0.1\n"
      "[time]\n"
      "rotations = 2\n"
      "samples_per_rotation = 200\n";
  const Strings overrides = {"field.omega=0.0123456789012345", "fluid.dynamics=inertial",
                             "lubrication.cutoff=0.5", "units.B0=0.02"};
  const mc::Scenario first = load(text, overrides);
  ASSERT_FALSE(first.effective.empty());
  const mc::Scenario second = load(first.effective);
  EXPECT_EQ(second.effective, first.effective);

  const mc::Params& a = first.params;
  const mc::Params& b = second.params;
  EXPECT_EQ(b.name, "trip");
  EXPECT_EQ(b.description, "it's a \"round\" trip");
  EXPECT_EQ(b.beads.count, 5);
  EXPECT_EQ(b.fluid.dynamics, "inertial");
  EXPECT_EQ(b.field.omega, 0.0123456789012345);  // exact: the text keeps every digit
  EXPECT_FALSE(b.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(b.lubrication.cutoff, 0.5);
  EXPECT_TRUE(b.units.given);
  // Every key reads back the same.
  for (const auto& spec : mc::param_schema())
    EXPECT_TRUE(spec.get(a) == spec.get(b))
        << spec.key << ": " << mc::format_value(spec.get(a)) << " vs "
        << mc::format_value(spec.get(b));
  EXPECT_EQ(a.field.omega_is_ratio, b.field.omega_is_ratio);
  EXPECT_EQ(a.units.given, b.units.given);
}

TEST(ScenarioEffective, RoundTripWithPositions) {
  const mc::Scenario first =
      load(positions_scenario(3, "positions", "[[0, 0, 0], [2.25, 0, 0], [4.5, 0.125, 0]]"));
  const mc::Scenario second = load(first.effective);
  EXPECT_EQ(second.effective, first.effective);
  ASSERT_EQ(second.params.beads.positions.size(), 3u);
  EXPECT_TRUE(second.params.beads.positions == first.params.beads.positions);
}

// The effective text names every key, the ones the scenario left out at the value they
// took, so that a stream, checkpoint or scenario.toml written now runs the same under a
// later build whose defaults differ. Left out: the other key of each exclusive group,
// and the units.* keys when none was given (giving one asks for SI outputs).
TEST(ScenarioEffective, TheTextPinsEveryKeyAtTheValueItTook) {
  for (const bool units : {false, true}) {
    const mc::Scenario first = load(kMinimal, units ? Strings{"units.B0=0.02"} : Strings{});
    const toml::table doc = toml::parse(first.effective);
    const mc::Scenario second = load(first.effective);
    for (const auto& spec : mc::param_schema()) {
      const bool left_out = spec.key == "field.omega" || spec.key == "time.duration" ||
                            (!units && spec.key.rfind("units.", 0) == 0);
      EXPECT_EQ(doc.at_path(spec.key).node() != nullptr, !left_out) << spec.key;
      EXPECT_TRUE(spec.get(first.params) == spec.get(second.params)) << spec.key;
    }
    for (const auto& key : mc::render_schema()) {
      EXPECT_NE(doc.at_path(key.spec.key).node(), nullptr) << key.spec.key;
      EXPECT_TRUE(key.get(first.render) == key.get(second.render)) << key.spec.key;
    }
    EXPECT_EQ(second.params.units.given, units);
    EXPECT_EQ(second.effective, first.effective);
  }
  // The no-slip keys whose defaults changed (docs/physics.md, *No-slip*): now in every stream.
  EXPECT_TRUE(contains(load(kMinimal).effective, "no_slip_reference = 'rigid'"));
}

// Every shipped scenario reads back from its effective text to the same values.
TEST(ScenarioEffective, EveryAssetScenarioRoundTrips) {
  const std::filesystem::path dir =
      std::filesystem::path(mc::resolve_scenario_path("quick")).parent_path();
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++n;
    const mc::Scenario first = mc::load_scenario(entry.path().string());
    const mc::Scenario second = mc::parse_scenario(first.effective, "effective");
    EXPECT_EQ(second.effective, first.effective) << entry.path();
    for (const auto& spec : mc::param_schema())
      EXPECT_TRUE(spec.get(first.params) == spec.get(second.params))
          << entry.path() << ": " << spec.key;
    for (const auto& key : mc::render_schema())
      EXPECT_TRUE(key.get(first.render) == key.get(second.render))
          << entry.path() << ": " << key.spec.key;
  }
  EXPECT_GE(n, 10);
}

TEST(ScenarioEffective, DefaultScenarioIsComplete) {
  const mc::Scenario sc = mc::default_scenario({});
  EXPECT_EQ(sc.source, "(defaults)");
  EXPECT_TRUE(sc.params.field.omega_is_ratio);
  EXPECT_DOUBLE_EQ(sc.params.field.omega_ratio, 1.0);
  EXPECT_DOUBLE_EQ(sc.params.time.rotations, 1.0);
  const mc::Scenario with = mc::default_scenario({"time.duration=50", "field.omega=0.01"});
  EXPECT_DOUBLE_EQ(with.params.time.duration, 50.0);
  EXPECT_DOUBLE_EQ(with.params.time.rotations, 0.0);
  EXPECT_FALSE(with.params.field.omega_is_ratio);
}

// ---------------------------------------------------------------------------------------------
// The whole key table
// ---------------------------------------------------------------------------------------------

TEST(ScenarioSchema, KeysAreUniqueAndFindable) {
  std::set<std::string> seen;
  for (const auto& spec : mc::param_schema()) {
    EXPECT_TRUE(seen.insert(spec.key).second) << "duplicate key " << spec.key;
    EXPECT_EQ(mc::find_param(spec.key), &spec) << spec.key;
    EXPECT_TRUE(spec.set && spec.get) << spec.key;
  }
  EXPECT_EQ(mc::find_param("no.such.key"), nullptr);
  for (const auto& g : mc::exclusive_groups())
    for (const auto& k : g.keys) EXPECT_NE(mc::find_param(k), nullptr) << k;
}

// Every key can be set through --set to its default as `magchain keys` prints it.
TEST(ScenarioSchema, EveryKeyCanBeSetToItsDefault) {
  const mc::Params defaults;
  // A complete base; the run length is a duration so that field.omega = 0 stays valid.
  const std::string base = "[field]\nomega_ratio = 1.0\n[time]\nduration = 100.0\n";
  // Defaults outside their own range by design: "not given" for the run length, which
  // must be given. They are set to a valid value instead.
  const std::set<std::string> expected_out_of_range = {"time.rotations", "time.duration"};
  std::set<std::string> out_of_range;
  int checked = 0;
  for (const auto& spec : mc::param_schema()) {
    if (spec.kind == mc::ParamKind::Vec3List) continue;  // beads.positions: needs a layout
    SCOPED_TRACE(spec.key);
    mc::ParamValue value = spec.get(defaults);
    if (!mc::check_value(spec, value).empty()) {
      out_of_range.insert(spec.key);
      ASSERT_TRUE(spec.kind == mc::ParamKind::Real || spec.kind == mc::ParamKind::Int);
      const double v = std::min(spec.max, spec.min + 1.0);
      if (spec.kind == mc::ParamKind::Real)
        value = v;
      else
        value = static_cast<std::int64_t>(v);
      ASSERT_EQ(mc::check_value(spec, value), "");
    }
    const std::string kv = spec.key + "=" + mc::format_value(value);
    try {
      const mc::Scenario sc = mc::parse_scenario(base, "test.toml", {kv});
      // A default derived from other keys (0 = by the resolution) reads back as the number.
      if (spec.key == "lubrication.sph_cutoff") value = mc::default_sph_cutoff(sc.params.fluid.dx, 1.0);
      EXPECT_TRUE(spec.get(sc.params) == value)
          << "--set " << kv << " read back as " << mc::format_value(spec.get(sc.params));
      ++checked;
    } catch (const mc::ScenarioError& e) {
      ADD_FAILURE() << "--set " << kv << " was refused:\n" << e.what();
    }
  }
  EXPECT_EQ(out_of_range, expected_out_of_range);
  EXPECT_EQ(static_cast<std::size_t>(checked), mc::param_schema().size() - 1);
}

// Every key given in a file at its default (as `magchain keys` prints it) loads too.
TEST(ScenarioSchema, EveryKeyCanBeWrittenInAFileAtItsDefault) {
  const mc::Params defaults;
  std::string top, tables;
  std::string current_table;
  for (const auto& spec : mc::param_schema()) {
    if (spec.kind == mc::ParamKind::Vec3List) continue;
    if (spec.key == "field.omega" || spec.key == "time.rotations" ||
        spec.key == "time.duration")
      continue;  // one of each exclusive group, below
    std::string value = mc::format_value(spec.get(defaults));
    if (spec.key == "field.omega_ratio") value = "1.0";
    const auto dot = spec.key.rfind('.');
    if (dot == std::string::npos) {
      top += spec.key + " = " + value + "\n";
      continue;
    }
    const std::string table = spec.key.substr(0, dot);
    if (table != current_table) {
      ASSERT_EQ(tables.find("[" + table + "]\n"), std::string::npos)
          << "keys of [" << table << "] are not adjacent in the schema";
      tables += "[" + table + "]\n";
      current_table = table;
    }
    tables += spec.key.substr(dot + 1) + " = " + value + "\n";
  }
  const std::string text = top + tables;
  // The run length (one of an exclusive group) is given through --set.
  const mc::Scenario sc = load(text, {"time.duration=100"});
  EXPECT_TRUE(sc.params.units.given);
  EXPECT_EQ(sc.params.fluid.model, "stokes");
}

// ---------------------------------------------------------------------------------------------
// Bugs found while writing these tests (they fail until the loader is fixed)
// ---------------------------------------------------------------------------------------------

// Regression (fixed): app/scenario/scenario_loader.cpp, Loader::walk: the key path is built by joining TOML keys
// with '.', so a quoted top-level key "fluid.viscosity" (a single TOML key that contains a
// dot) is taken for [fluid] viscosity. A scenario can then give the same parameter twice
// without an error, and the one that wins depends on the table's key order.
TEST(ScenarioBug, QuotedDottedKeyIsNotANestedKey) {
  const Strings m = errors_of(
      std::string("\"fluid.viscosity\" = 0.5\n[fluid]\nviscosity = 0.3\n") + kMinimal);
  ASSERT_FALSE(m.empty());
  EXPECT_TRUE(contains(m[0], "fluid.viscosity")) << joined(m);
}

// Regression (fixed): app/scenario/scenario_loader.cpp, Loader::run: the exclusive-group check counts only keys
// that passed their check (given_), so an invalid field.omega is reported twice: once for
// its range and once as "give one of field.omega or field.omega_ratio", though it was given.
TEST(ScenarioBug, InvalidOmegaIsNotAlsoReportedMissing) {
  expect_single(errors_of("[field]\nomega = -1\n[time]\nrotations = 2\n"),
                "test.toml:2:9: field.omega: must be in [0, 1e+12], got -1");
}

// Regression (fixed): app/scenario/scenario_loader.cpp, Loader::apply_override: when a table on the override's path
// is not a table in the file (fluid = 3), the override silently replaces it, so the
// file's error ("fluid: expected a table of keys") is lost.
TEST(ScenarioBug, OverrideDoesNotHideAnErrorInTheFile) {
  const Strings m = errors_of(std::string("fluid = 3\n") + kMinimal, {"fluid.viscosity=0.5"});
  ASSERT_FALSE(m.empty());
  EXPECT_TRUE(contains(m[0], "fluid")) << joined(m);
}

// ---------------------------------------------------------------------------------------------
// Hostile input: keys and headers too deep for the parser (toml++ recurses once per segment)
// ---------------------------------------------------------------------------------------------

namespace {

// `x.x. ... .x` of `segments` segments.
std::string dotted(std::size_t segments) {
  std::string s = "x";
  for (std::size_t i = 1; i < segments; ++i) s += ".x";
  return s;
}

}  // namespace

TEST(ScenarioHostile, DeepDottedKeyIsRefusedNamingItsLine) {
  expect_single(errors_of(std::string(kMinimal) + "name = \"deep\"\n" + dotted(50000) + " = 1\n"),
                "test.toml:6: a dotted key or table header of more than 64 segments (refused "
                "before parsing)");
}

TEST(ScenarioHostile, DeepTableHeaderIsRefusedNamingItsLine) {
  expect_single(errors_of(std::string(kMinimal) + "[" + dotted(50000) + "]\n"),
                "test.toml:5: a dotted key or table header of more than 64 segments (refused "
                "before parsing)");
  expect_single(errors_of(std::string(kMinimal) + "[[" + dotted(65) + "]]\n"),
                "test.toml:5: a dotted key or table header of more than 64 segments (refused "
                "before parsing)");
}

TEST(ScenarioHostile, DeepKeyInSetIsRefused) {
  const Strings m = errors_of(kMinimal, {"name={" + dotted(50000) + "=1}"});
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_TRUE(
      contains(m[0], "--set name: the value:1: a dotted key or table header of more than 64"))
      << m[0];
}

TEST(ScenarioHostile, DotsInStringsAndCommentsAndSixtyFourSegmentsAreNoDepth) {
  // 64 segments is the bound itself: the parser reads it (its first part is an unknown
  // key of [time], said so).
  const Strings m = errors_of(std::string(kMinimal) + dotted(64) + " = 1\n");
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_TRUE(contains(m[0], "test.toml:5:1: time.x: unknown key")) << m[0];
  EXPECT_TRUE(contains(m[0], "unknown key")) << m[0];
  // Dots in strings (basic, literal, multi-line) and comments are not key segments.
  const std::string many(500, '.');
  const mc::Scenario sc =
      load("name = \"" + many + "\" # " + many + "\n" + "# " + many + "\n" + kMinimal);
  EXPECT_EQ(sc.params.name, many);
  EXPECT_EQ(load("name = '" + many + "'\n" + kMinimal).params.name, many);
  EXPECT_EQ(load("name = \"\"\"\n" + many + "\"\"\"\n" + kMinimal).params.name, many);
  EXPECT_EQ(load("name = '''" + many + "'''\n" + kMinimal).params.name, many);
}

TEST(ScenarioHostile, OversizedTextIsRefused) {
  const std::string big =
      std::string(kMinimal) + "# " + std::string(mc::kMaxScenarioBytes, 'a') + "\n";
  const Strings m = errors_of(big);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_TRUE(contains(m[0], "bytes, more than a scenario may have")) << m[0];
}

// ---------------------------------------------------------------------------------------------
// Hostile input: a bad value in the file is refused even when an override replaces it
// ---------------------------------------------------------------------------------------------

TEST(ScenarioHostile, BadFileValueUnderSetIsRefusedNamingItsLine) {
  for (const std::string bad : {"nan", "-inf", "-5", "\"\"", "1979-05-27"}) {
    const std::string text = "[field]\nomega_ratio = 1.6\n[time]\nduration = " + bad + "\n";
    const Strings m = errors_of(text, {"time.duration=0.01"});
    ASSERT_EQ(m.size(), 1u) << bad << "\n" << joined(m);
    EXPECT_EQ(m[0].rfind("test.toml:4:12: time.duration: ", 0), 0u) << bad << ": " << m[0];
    // The same file with a good value runs with the override's.
    EXPECT_DOUBLE_EQ(
        load("[field]\nomega_ratio = 1.6\n[time]\nduration = 3\n", {"time.duration=0.01"})
            .params.time.duration,
        0.01);
  }
}

TEST(ScenarioHostile, BadRenderValueUnderNoFramesIsRefusedNamingItsLine) {
  // --no-frames adds these two overrides (app/run/run_plan.cpp).
  const Strings no_frames = {"render.frames=false", "render.movie=false"};
  for (const std::string line :
       {"movie = inf", "movie = -nan", "movie = {a=1}", "frames = 9223372036854775807"}) {
    const std::string text = std::string(kMinimal) + "[render]\n" + line + "\n";
    const Strings m = errors_of(text, no_frames);
    ASSERT_EQ(m.size(), 1u) << line << "\n" << joined(m);
    const std::string key = line.substr(0, line.find(' '));
    const std::string column = std::to_string(line.find('=') + 3);
    EXPECT_EQ(m[0], "test.toml:6:" + column + ": render." + key + ": expected a boolean (true or false)")
        << line;
  }
  EXPECT_FALSE(load(std::string(kMinimal) + "[render]\nmovie = true\n", no_frames).render.movie);
}
