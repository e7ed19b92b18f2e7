// The model table (engine/model_traits) against the factory and the schema: every name
// fluid.model accepts has a row, every row builds the model of that name with what its
// row says of it (fluid particles in the snapshot, its dynamics), a stream header and a
// checkpoint name it; and no file of the program outside the engine (app/, render/)
// names a model, so that a new model is a row and a class in the engine.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/checkpoint.hpp"
#include "engine/io/run_stream_header.hpp"
#include "engine/model_traits.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

using namespace magchain;

namespace {

// A short run of each model: two beads in the default field, in a box of 8 a (which only
// particle models fill) that holds the chain and the cut-offs at its ends.
Params short_run(const char* model) {
  Params p;
  p.name = "traits";
  p.fluid.model = model;
  p.beads.count = 2;
  p.box = {8, 8, 8};
  p.time.rotations = 0;
  p.time.duration = 0.01;
  return p;
}

}  // namespace

TEST(ModelTraits, TheSchemaAcceptsExactlyTheModelsOfTheTable) {
  const ParamSpec* spec = find_param("fluid.model");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->choices, model_names());
  EXPECT_FALSE(model_names().empty());
  const Params defaults;
  EXPECT_NE(find_model(defaults.fluid.model), nullptr) << "the default fluid.model has no row";
  EXPECT_EQ(find_model("no-such-model"), nullptr);
  Params p = defaults;
  p.fluid.model = "no-such-model";
  EXPECT_THROW(model_of(p), ParamException);
}

TEST(ModelTraits, EveryRowBuildsItsModel) {
  for (const ModelTraits& m : model_table()) {
    SCOPED_TRACE(m.name);
    const Params p = short_run(m.name);
    const auto errors = validate(p);
    ASSERT_TRUE(errors.empty()) << errors.front().key << ": " << errors.front().message;
    const auto sim = make_simulation(p);
    ASSERT_NE(sim, nullptr);
    EXPECT_EQ(std::string(sim->model_name()), m.name);
    const Snapshot snap = sim->snapshot();
    EXPECT_EQ(snap.fluid != nullptr, m.fluid_particles);
    EXPECT_EQ(sim->fluid_summary().has_value(), m.fluid_particles);
    const FluidLattice lattice = fluid_lattice(p);
    EXPECT_EQ(lattice.spacing > 0, m.fluid_particles);
    if (m.fixed_dynamics)
      EXPECT_EQ(run_dynamics(p), m.fixed_dynamics);
    else
      EXPECT_EQ(run_dynamics(p), p.fluid.dynamics);
    EXPECT_EQ(model_heading(p).rfind(std::string(m.name) + " model", 0), 0u) << model_heading(p);
    // What the model stores names it: the stream header and the checkpoint.
    EXPECT_EQ(stream::run_stream_header(*sim, "").model, m.name);
    const std::vector<std::uint8_t> blob = save_checkpoint(*sim);
    const auto again = make_simulation(p);
    EXPECT_NO_THROW(restore_checkpoint(*again, blob.data(), blob.size()));
    sim->step();
  }
}

TEST(ModelTraits, NothingOutsideTheEngineNamesAModel) {
  namespace fs = std::filesystem;
  const fs::path root = MAGCHAIN_SOURCE_DIR;
  std::vector<std::string> found;
  std::size_t files = 0;
  for (const char* part : {"app", "render"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / part)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n)
        for (const auto& name : model_names())
          if (line.find('"' + name + '"') != std::string::npos)
            found.push_back(fs::relative(e.path(), root).string() + ":" + std::to_string(n) + ": " +
                            line);
    }
  }
  EXPECT_GT(files, 20u);  // the folders were found
  std::string all;
  for (const auto& f : found) all += f + "\n";
  EXPECT_TRUE(found.empty()) << "model names outside the engine (use engine/model_traits):\n"
                             << all;
}
