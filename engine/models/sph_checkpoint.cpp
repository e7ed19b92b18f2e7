// The sph model's part of an exact checkpoint (engine/checkpoint.hpp), after the
// common state. Layout (counts are u64, arrays u64 count + elements):
//   u64 particle count n
//   16 particle arrays of n, in the current order: x y z vx vy vz ax ay az d p (f64),
//      id bead (i32), bx by bz (f64)
//   disp x y z (f64, n each): displacement since the last list build
//   build x y z (f64, n each): the positions of the last list build
//   i64 list builds so far (reordering happens every fluid.reorder_every-th build)
//   u64 bead count, then per bead: radius mass (f64), inertia_body, inertia_body_inv
//      (9 f64 each, column-major), com centre_body (3 f64), q (x y z w), v L omega force
//      torque hydro_force hydro_torque (3 f64 each), prescribed hold_position (u8)
// Everything is read and checked (counts, ids a permutation, bead indices in range, every
// particle number finite, positions near the box) before the model changes.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/checkpoint_codec.hpp"
#include "engine/models/sph_model.hpp"
#include "engine/sph/no_slip_forces.hpp"

namespace magchain {

namespace {

// The particle arrays in checkpoint order.
template <class P>
auto double_arrays(P& q) {
  return std::array{&q.x, &q.y, &q.z, &q.vx, &q.vy, &q.vz, &q.ax, &q.ay, &q.az, &q.d, &q.p};
}
constexpr const char* kDoubleNames[] = {"sph.x",  "sph.y",  "sph.z",  "sph.vx", "sph.vy", "sph.vz",
                                        "sph.ax", "sph.ay", "sph.az", "sph.d",  "sph.p"};

}  // namespace

void SphModel::write_state(CheckpointWriter& w) const {
  write_common(w);
  const auto& q = particles_;
  w.put<std::uint64_t>(q.size());
  for (const auto* a : double_arrays(q)) w.put_array(*a);
  w.put_array(q.id);
  w.put_array(q.bead);
  w.put_array(q.bx);
  w.put_array(q.by);
  w.put_array(q.bz);
  w.put_array(dispx_);
  w.put_array(dispy_);
  w.put_array(dispz_);
  std::vector<double> lx, ly, lz;
  list_->build_positions(lx, ly, lz);
  w.put_array(lx);
  w.put_array(ly);
  w.put_array(lz);
  w.put(builds_);
  w.put<std::uint64_t>(beads_.size());
  for (const auto& B : beads_) {
    w.put(B.radius);
    w.put(B.mass);
    w.put_mat3(B.inertia_body);
    w.put_mat3(B.inertia_body_inv);
    w.put_vec3(B.com);
    w.put_vec3(B.centre_body);
    w.put_quat(B.q);
    for (const Vec3* v : {&B.v, &B.L, &B.omega, &B.force, &B.torque, &B.hydro_force, &B.hydro_torque})
      w.put_vec3(*v);
    w.put<std::uint8_t>(B.prescribed ? 1 : 0);
    w.put<std::uint8_t>(B.hold_position ? 1 : 0);
  }
}

void SphModel::read_state(CheckpointReader& r) {
  CommonState common = read_common(r);
  const std::uint64_t n = particles_.size();
  r.get_count("sph.particles", n, 0);
  // Values no run writes (a crafted file; the containers' checksums hold) are refused before
  // they reach the list's cell arithmetic: every number finite, positions within one box
  // length of the periodic box [0, L) (a run keeps them wrapped into it).
  auto read_doubles = [&](const char* what, int axis) {
    const std::size_t at = r.offset() + 8;
    std::vector<double> a = r.get_array<double>(what, n);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double v = a[i];
      const bool outside = axis >= 0 && !(v >= -box_.L[axis] && v < 2 * box_.L[axis]);
      if (!std::isfinite(v) || outside) {
        char value[32];
        std::snprintf(value, sizeof value, "%.6g", v);
        r.fail(at + 8 * i, std::string(what) + ": particle " + std::to_string(i) + ": " + value +
                               (outside ? " is outside the periodic box" : " is not finite"));
      }
    }
    return a;
  };
  sph::Particles q;
  {
    auto arrays = double_arrays(q);
    for (std::size_t k = 0; k < arrays.size(); ++k)
      *arrays[k] = read_doubles(kDoubleNames[k], k < 3 ? static_cast<int>(k) : -1);
  }
  const std::size_t id_at = r.offset() + 8;
  q.id = r.get_array<std::int32_t>("sph.id", n);
  {
    std::vector<std::uint8_t> seen(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = q.id[i];
      if (id < 0 || static_cast<std::uint64_t>(id) >= n || seen[id])
        r.fail(id_at + 4 * i, "sph.id: particle ids are not a permutation of 0.." +
                                  std::to_string(n - 1) + " (id " + std::to_string(id) + ")");
      seen[id] = 1;
    }
  }
  const std::size_t bead_at = r.offset() + 8;
  q.bead = r.get_array<std::int32_t>("sph.bead", n);
  const auto nbeads = static_cast<std::int32_t>(beads_.size());
  for (std::size_t i = 0; i < n; ++i)
    if (q.bead[i] < -1 || q.bead[i] >= nbeads)
      r.fail(bead_at + 4 * i, "sph.bead: bead index " + std::to_string(q.bead[i]) +
                                  " out of range (this simulation has " + std::to_string(nbeads) +
                                  " beads)");
  q.bx = read_doubles("sph.bx", -1);
  q.by = read_doubles("sph.by", -1);
  q.bz = read_doubles("sph.bz", -1);
  auto dx = read_doubles("sph.disp_x", -1);
  auto dy = read_doubles("sph.disp_y", -1);
  auto dz = read_doubles("sph.disp_z", -1);
  const auto lx = read_doubles("sph.build_x", 0);
  const auto ly = read_doubles("sph.build_y", 1);
  const auto lz = read_doubles("sph.build_z", 2);
  const std::size_t builds_at = r.offset();
  const auto builds = r.get<std::int64_t>("sph.list_builds");
  if (builds < 1) r.fail(builds_at, "sph.list_builds: " + std::to_string(builds) + ", at least 1");
  r.get_count("sph.beads", beads_.size(), 0);
  std::vector<sph::RigidBead> beads = beads_;
  for (auto& B : beads) {
    B.radius = r.get<double>("sph.bead.radius");
    B.mass = r.get<double>("sph.bead.mass");
    B.inertia_body = r.get_mat3("sph.bead.inertia_body");
    B.inertia_body_inv = r.get_mat3("sph.bead.inertia_body_inv");
    const std::size_t com_at = r.offset();
    B.com = r.get_vec3("sph.bead.com");
    if (!B.com.allFinite() || B.com.cwiseAbs().maxCoeff() > 1e6 * box_.L.maxCoeff())
      r.fail(com_at, "sph.bead.com: a bead centre that is not finite or far beyond the box");
    B.centre_body = r.get_vec3("sph.bead.centre_body");
    B.q = r.get_quat("sph.bead.q");
    for (Vec3* v : {&B.v, &B.L, &B.omega, &B.force, &B.torque, &B.hydro_force, &B.hydro_torque})
      *v = r.get_vec3("sph.bead.motion");
    B.prescribed = r.get<std::uint8_t>("sph.bead.prescribed") != 0;
    B.hold_position = r.get<std::uint8_t>("sph.bead.hold_position") != 0;
  }
  r.expect_end();

  // Everything fits: apply.
  apply_common(std::move(common));
  particles_ = std::move(q);
  dispx_ = std::move(dx);
  dispy_ = std::move(dy);
  dispz_ = std::move(dz);
  builds_ = builds;
  beads_ = std::move(beads);
  // The list as it was built (no reordering since: particles are reordered only at a
  // build), then what the build step derives from it.
  list_->build(lx, ly, lz);
  if (!beads_.empty()) {
    sph::index_bead_members(particles_, beads_);
    rows_ = sph::no_slip_rows(particles_, *list_, row_mask_, threads_);
  }
}

}  // namespace magchain
