#include "engine/model_traits.hpp"

#include <algorithm>

#include "engine/memory_estimate.hpp"
#include "engine/models/rpy_model.hpp"
#include "engine/models/sph_mach_check.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/models/stokes_model.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

template <class Model>
std::unique_ptr<Simulation> make_model(const Params& p, const RunSetup& s, SimState initial) {
  return std::make_unique<Model>(p, s, std::move(initial));
}

}  // namespace

const std::vector<ModelTraits>& model_table() {
  static const std::vector<ModelTraits> table = {
      {"stokes", false, nullptr, validate_stokes_keys, validate_stokes_lubrication, nullptr,
       make_model<StokesModel>, dense_bead_memory},
      {"rpy", false, "overdamped", validate_rpy_keys, validate_rpy_lubrication, nullptr,
       make_model<RpyModel>, dense_mobility_memory, ImpliedFlow::rotne_prager},
      {"sph", true, "inertial", validate_sph_keys, validate_sph_lubrication, check_mach_of_beads,
       make_model<SphModel>, lattice_particle_memory},
  };
  return table;
}

ImpliedFlow implied_flow_of(std::string_view name) {
  const ModelTraits* m = find_model(name);
  return m ? m->implied_flow : ImpliedFlow::stokeslets;
}

const ModelTraits* find_model(std::string_view name) {
  const auto& t = model_table();
  const auto it =
      std::find_if(t.begin(), t.end(), [&](const ModelTraits& m) { return name == m.name; });
  return it == t.end() ? nullptr : &*it;
}

const ModelTraits& model_of(const Params& p) {
  const ModelTraits* m = find_model(p.fluid.model);
  if (!m) throw ParamException("fluid.model", "unknown model \"" + p.fluid.model + "\"");
  return *m;
}

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const auto& m : model_table()) names.emplace_back(m.name);
  return names;
}

std::string run_dynamics(const Params& p) {
  const ModelTraits& m = model_of(p);
  return m.fixed_dynamics ? m.fixed_dynamics : p.fluid.dynamics;
}

std::string model_heading(const Params& p) {
  const ModelTraits& m = model_of(p);
  return std::string(m.name) + " model" + (m.fixed_dynamics ? "" : " (" + p.fluid.dynamics + ")");
}

FluidLattice fluid_lattice(const Params& p) {
  FluidLattice f;
  if (model_of(p).fluid_particles) {
    f.spacing = p.fluid.dx;
    f.smoothing_length = p.fluid.h_over_dx * p.fluid.dx;
    f.box = Vec3(p.box.lx, p.box.ly, p.box.lz);
  }
  return f;
}

}  // namespace magchain
