#include "engine/io/run_stream_header.hpp"

#include "engine/chain_run.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/param_schema.hpp"

namespace magchain::stream {

StreamHeader run_stream_header(const Simulation& sim, const std::string& scenario) {
  const Params& p = sim.params();
  const RunSetup& s = sim.setup();
  StreamHeader h;
  h.model = sim.model_name();
  h.scenario = scenario;
  h.bead_count = static_cast<std::int32_t>(sim.state().beads.size());
  const Snapshot snap = sim.snapshot();
  h.fluid_particles = snap.fluid ? static_cast<std::int64_t>(snap.fluid->x.size()) : 0;
  const std::string& mode = p.output.stream_fluid;
  if (!snap.fluid || mode == "none")
    h.fluid = FluidStorage::None;
  else if (mode == "all")
    h.fluid = FluidStorage::All;
  else
    h.fluid = FluidStorage::Slice;
  if (h.fluid == FluidStorage::Slice) {
    if (!(p.output.stream_slice > 0)) throw ParamException("output.stream_slice", "must be > 0");
    h.slice_thickness = p.output.stream_slice;
    h.slice_y0 = 0.5 * p.box.ly;
  }
  if (h.fluid != FluidStorage::None) {
    h.quantum_x = p.output.stream_quantum_x;
    h.quantum_v = p.output.stream_quantum_v;
  }
  h.setup = {{"omega", s.omega},
             {"omega_c_eq27", s.omega_c_eq27},
             {"equilibrium_gap", s.equilibrium_gap},
             {"breakup_gap", breakup_threshold(sim)},
             {"dt", s.dt},
             {"t_end", s.t_end},
             {"sample_every", static_cast<double>(s.sample_every)},
             {"stream_every", static_cast<double>(p.output.stream_every)}};
  if (const auto* sph = dynamic_cast<const SphModel*>(&sim)) {
    h.setup.insert(h.setup.end(), {{"box.lx", p.box.lx}, {"box.ly", p.box.ly}, {"box.lz", p.box.lz}, {"dx", p.fluid.dx},
                               {"h", p.fluid.h_over_dx * p.fluid.dx}});
    const auto& q = sph->particles();
    for (const auto& b : sph->beads()) {
      std::vector<Eigen::Vector3f> offsets;
      offsets.reserve(b.members.size());
      for (const auto i : b.members) {
        const auto k = static_cast<std::size_t>(i);
        const Vec3 r = Vec3(q.bx[k], q.by[k], q.bz[k]) - b.centre_body;
        offsets.push_back(r.cast<float>());
      }
      h.bead_particles.push_back(std::move(offsets));
    }
  }
  return h;
}

}  // namespace magchain::stream
