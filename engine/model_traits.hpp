// The fluid models and what the program outside the engine needs to know of each: one
// row per model, so that a new model is a new row here and a new class behind the
// Simulation interface, and the program (app/, render/) names no model. The table is
// also the factory: make_simulation builds a model through its row.
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/params.hpp"
#include "engine/snapshot.hpp"

namespace magchain {

class Simulation;
struct ParamError;
struct RunSetup;
struct MemoryEstimate;

// The flow a bead-level model implies, drawn by the fig2 view (render/implied_flow.hpp):
// each bead's drag as a Stokeslet and a rotlet (stokes), or the beads' loads from the
// Rotne-Prager-Yamakawa mobility and each sphere's Rotne-Prager field (rpy).
enum class ImpliedFlow { stokeslets, rotne_prager };

struct ModelTraits {
  const char* name;  // the value of fluid.model, and the model name in streams and checkpoints
  // The model moves fluid particles on a lattice in a periodic box (paper Sec. III): its
  // snapshot holds them, the stream may store them, the overlay shows the lattice spacing
  // and the box, and the fig2 view needs them.
  bool fluid_particles;
  // The dynamics the model always has ("inertial"), or nullptr when fluid.dynamics chooses.
  const char* fixed_dynamics;
  // Checks of the model's own keys, in the order validate() reports them: those of its
  // fluid and beads, then those of its lubrication cut-offs.
  void (*validate_keys)(const Params& p, std::vector<ParamError>& errors);
  void (*validate_lubrication)(const Params& p, std::vector<ParamError>& errors);
  // Checks of the resolved run (nullptr: none); throws ParamException naming the key.
  void (*check_setup)(const Params& p, const RunSetup& s);
  std::unique_ptr<Simulation> (*make)(const Params& p, const RunSetup& s, SimState initial);
  // The peak memory of a run, estimated before anything is allocated (nullptr: none, no
  // check); engine/memory_estimate.hpp.
  MemoryEstimate (*memory)(const Params& p) = nullptr;
  ImpliedFlow implied_flow = ImpliedFlow::stokeslets;  // (bead-level models)
};

// Every model, in the order `magchain keys` lists them.
const std::vector<ModelTraits>& model_table();
// nullptr for a name no model has.
const ModelTraits* find_model(std::string_view name);
// The row of p.fluid.model; throws ParamException("fluid.model") for an unknown name.
const ModelTraits& model_of(const Params& p);
std::vector<std::string> model_names();
// The implied flow of the model named `name` (stokeslets for a name no model has).
ImpliedFlow implied_flow_of(std::string_view name);

// The dynamics of a run ("overdamped", "inertial"): summary.json's "dynamics".
std::string run_dynamics(const Params& p);
// How the run's first line names the model: "stokes model (overdamped)", "sph model".
std::string model_heading(const Params& p);

// What the renderer needs of a particle model's fluid: its lattice spacing, smoothing
// length and periodic box; zero for models without fluid particles.
struct FluidLattice {
  double spacing = 0;
  double smoothing_length = 0;  // the kernel's h
  Vec3 box = Vec3::Zero();
};
FluidLattice fluid_lattice(const Params& p);

}  // namespace magchain
