// The SPH passes' kept arrays (engine/sph/pass_buffers.hpp): passes that reuse one
// PassBuffers from call to call give the bits of passes that make fresh arrays, and the
// no-slip pass leaves its limiter factors at 1 between calls. The sequence binds the
// stability limiter (bound 0.25), then runs with the default bound (1.75), under which no
// particle is limited at dx = a/2, then binds it again: a factor left over from the first
// pass would change the bead rows of the second.
#include <gtest/gtest.h>

#include <vector>

#include "engine/models/sph_model.hpp"
#include "engine/sph/density_eos.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "engine/sph/no_slip_forces.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
using namespace magchain::sph;

namespace {

struct PassResult {
  std::vector<double> d, ax, ay, az;
  std::int64_t limited = 0;
};

}  // namespace

TEST(SphPassBuffers, KeptBuffersGiveTheBitsOfFreshOnesCallAfterCall) {
  Params p = scenes::sph_beads(6, 6, 6, 0.5, 1.0, {Vec3(-1.2, 0, 0), Vec3(1.25, 0.1, 0)});
  p.flow.initial = "taylor_green_3d";
  p.flow.velocity = 0.05;
  auto sim = make_simulation(p);
  SphModel& m = dynamic_cast<SphModel&>(*sim);
  m.prescribe_bead(0, Vec3(0.01, -0.02, 0.005), Vec3(0.03, 0.01, -0.02), false);
  m.prescribe_bead(1, Vec3(-0.01, 0.0, 0.02), Vec3(0.0, -0.04, 0.01), false);
  const Particles start = m.particles();
  const NeighbourList& nl = m.neighbour_list();
  const PeriodicBox box(Vec3(6, 6, 6));
  const QuinticKernel kernel(0.5);
  const EquationOfState eos{1.0, 2.0, 7.0, 0.0};
  const double mass = m.particle_mass();
  std::vector<std::uint8_t> mask;
  const std::vector<std::int32_t> rows = no_slip_rows(start, nl, mask);
  NoSlipSettings s;
  s.eta = 0.2;
  s.mass = mass;
  s.beta_max = p.fluid.no_slip_beta_max;
  s.min_distance = p.fluid.no_slip_min_distance * 0.5;
  s.rigid_reference = true;
  s.curvature = p.fluid.no_slip_curvature;
  s.dt = 0.05;

  auto passes = [&](PassBuffers* buffers) {
    Particles q = start;
    compute_density(q, nl, box, kernel, 2, kSimdAuto, buffers);
    compute_pressure(q, mass, eos, 2);
    compute_accelerations(q, q.vx, q.vy, q.vz, nl, box, kernel, s.eta, mass, 2, mask.data(),
                          kSimdAuto, ViscousOperator::Paper, buffers);
    PassResult r;
    r.limited = compute_no_slip_accelerations(q, rows, m.beads(), nl, box, kernel, s, 2, buffers);
    r.d = q.d;
    r.ax = q.ax;
    r.ay = q.ay;
    r.az = q.az;
    return r;
  };

  PassBuffers kept;
  std::int64_t limited[3] = {};
  const double bounds[3] = {0.25, 1.75, 0.25};
  for (int call = 0; call < 3; ++call) {
    SCOPED_TRACE("call " + std::to_string(call) + ", bound " + std::to_string(bounds[call]));
    s.stiffness_max = bounds[call];
    const PassResult fresh = passes(nullptr);
    const PassResult reused = passes(&kept);
    EXPECT_EQ(reused.limited, fresh.limited);
    EXPECT_EQ(reused.d, fresh.d);
    EXPECT_EQ(reused.ax, fresh.ax);
    EXPECT_EQ(reused.ay, fresh.ay);
    EXPECT_EQ(reused.az, fresh.az);
    ASSERT_EQ(kept.gamma.size(), start.size());
    for (const double g : kept.gamma) ASSERT_EQ(g, 1.0);
    limited[call] = fresh.limited;
  }
  EXPECT_GT(limited[0], 10);  // the low bound binds
  EXPECT_EQ(limited[1], 0);   // the default does not, at dx = a/2
  EXPECT_EQ(limited[2], limited[0]);
}
