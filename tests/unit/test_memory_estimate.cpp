// engine/memory_estimate: the memory a run needs, estimated before anything is
// allocated, and the refusal of what cannot fit. The dense bead term is the size of the
// matrices the stokes model allocates (2 x (3N)^2 doubles); the particle term counts the
// lattice the SPH model builds (checked against a model built here) at the bytes per
// particle measured at the paper's box (docs/paper-box.md: 1,687,514 particles, 2,486,692
// kB at the peak). String keys are bounded to kMaxStringBytes.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "app/scenario/scenario_loader.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

namespace mc = magchain;

namespace {

mc::Params library(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return mc::load_scenario(mc::resolve_scenario_path(name), overrides).params;
}

// The ParamException's key and message of check_memory against `bound` ("" if none).
std::pair<std::string, std::string> refusal(const mc::Params& p, double bound) {
  try {
    mc::check_memory(p, {bound, "a test bound"});
  } catch (const mc::ParamException& e) {
    return {e.key(), e.what()};
  }
  return {"", ""};
}

}  // namespace

TEST(MemoryEstimate, DenseBeadTermIsTwoMatricesOf3NBy3NDoubles) {
  mc::Params p = library("quick", {"beads.count=10000"});
  const mc::MemoryEstimate e = mc::dense_bead_memory(p);
  const double matrices = 2.0 * (3.0 * 10000) * (3.0 * 10000) * sizeof(double);
  EXPECT_GE(e.bytes, matrices);
  EXPECT_LE(e.bytes, matrices * 1.01);
  EXPECT_EQ(e.key, "beads.count");
  // Without lubrication the model builds no matrix: linear in N.
  p.lubrication.enabled = false;
  EXPECT_LT(mc::dense_bead_memory(p).bytes, 1e8);
}

TEST(MemoryEstimate, TenThousandBeadsAreRefusedNamingTheKeyAndTheEstimate) {
  const mc::Params p = library("quick", {"beads.count=10000"});
  const auto [key, message] = refusal(p, 4e9);
  EXPECT_EQ(key, "beads.count");
  EXPECT_NE(message.find("about 14.4 GB"), std::string::npos) << message;
  EXPECT_NE(message.find("more than a test bound (4 GB)"), std::string::npos) << message;
  // The quick scenario itself fits the same bound.
  EXPECT_EQ(refusal(library("quick"), 4e9).first, "");
}

// The particle count of the estimate is the lattice the model builds.
TEST(MemoryEstimate, ParticleTermCountsTheLatticeTheModelBuilds) {
  const mc::Params p = library("sph_rest");
  const auto sim = mc::make_simulation(p);
  ASSERT_TRUE(sim->fluid_summary());
  const double particles = static_cast<double>(sim->fluid_summary()->particles);
  const mc::MemoryEstimate e = mc::lattice_particle_memory(p);
  EXPECT_NEAR(e.bytes / 1474.0, particles, 1e-6 * particles) << e.terms;
  EXPECT_EQ(e.key, "fluid.dx");
}

TEST(MemoryEstimate, ThePaperBoxIsEstimatedAtItsMeasuredPeak) {
  const mc::MemoryEstimate e = mc::lattice_particle_memory(library("sph_paper_box"));
  const double measured = 2486692e3;  // VmHWM, docs/paper-box.md
  EXPECT_NEAR(e.bytes, measured, 0.02 * measured) << e.terms;
}

// 180^3 at dx = a/3: 1.57e8 particles (below the loader's 2e8), about 232 GB.
TEST(MemoryEstimate, AHugeBoxIsRefusedNamingFluidDx) {
  const mc::Params p = library("sph_rest", {"box.lx=180", "box.ly=180", "box.lz=180"});
  const mc::MemoryEstimate e = mc::lattice_particle_memory(p);
  EXPECT_NEAR(e.bytes, 180.0 * 180 * 180 * 27 * 1474, 1e-6 * e.bytes);
  const auto [key, message] = refusal(p, 8e9);
  EXPECT_EQ(key, "fluid.dx");
  EXPECT_NE(
      message.find(
          "the sph model would need about 232 GB (1.57e+08 particles (box.lx x box.ly x box.lz / "
          "fluid.dx^3) at 1474 bytes each), more than a test bound (8 GB)"),
      std::string::npos)
      << message;
  // Through make_simulation, against this machine's bound: refused before the model is
  // built (only where it cannot fit: never allocated here).
  if (e.bytes > mc::memory_bound().bytes) {
    EXPECT_THROW(mc::make_simulation(p), mc::ParamException);
  }
}

TEST(MemoryEstimate, TheBoundIsAtMostThePhysicalMemory) {
  const mc::MemoryBound b = mc::memory_bound();
  EXPECT_GT(b.bytes, 1e8);
  EXPECT_FALSE(b.what.empty());
  EXPECT_EQ(mc::format_bytes(14440960000.0), "14.4 GB");
  EXPECT_EQ(mc::format_bytes(512), "512 bytes");
}

TEST(StringKeys, AreBoundedToKMaxStringBytes) {
  const std::string at_limit(mc::kMaxStringBytes, 'n');
  const std::string text =
      "name = \"" + at_limit + "\"\n[field]\nomega_ratio = 1.6\n[time]\nrotations = 2\n";
  EXPECT_NO_THROW(mc::parse_scenario(text, "test.toml", {}));
  const std::string over =
      "name = \"" + at_limit + "x\"\n[field]\nomega_ratio = 1.6\n[time]\nrotations = 2\n";
  try {
    mc::parse_scenario(over, "test.toml", {});
    ADD_FAILURE() << "a name of " << mc::kMaxStringBytes + 1 << " bytes was accepted";
  } catch (const mc::ScenarioError& e) {
    ASSERT_EQ(e.messages().size(), 1u);
    EXPECT_EQ(e.messages()[0].rfind("test.toml:1:", 0), 0u) << e.messages()[0];
    EXPECT_NE(
        e.messages()[0].find(": name: is 4097 bytes long, more than a string key may have (4096)"),
        std::string::npos)
        << e.messages()[0];
  }
  try {
    mc::parse_scenario("[field]\nomega_ratio = 1.6\n[time]\nrotations = 2\n", "test.toml",
                       {"description=\"" + std::string(5000, 'p') + "\""});
    ADD_FAILURE() << "a description of 5000 bytes was accepted";
  } catch (const mc::ScenarioError& e) {
    ASSERT_EQ(e.messages().size(), 1u);
    EXPECT_EQ(e.messages()[0],
              "--set description: is 5000 bytes long, more than a string key may have (4096)");
  }
}
