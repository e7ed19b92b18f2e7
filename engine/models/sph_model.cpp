#include "engine/models/sph_model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/bead_pairs.hpp"
#include "engine/core_loan.hpp"
#include "engine/pair_sweep.hpp"
#include "engine/param_schema.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "engine/sph/no_slip_forces.hpp"

namespace magchain {

namespace {

int thread_count(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

// Adds the wall time of its scope to a counter (the phase profile of timings()).
class PhaseTimer {
 public:
  explicit PhaseTimer(double& into) : into_(into), t0_(omp_get_wtime()) {}
  ~PhaseTimer() { into_ += omp_get_wtime() - t0_; }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& into_;
  double t0_;
};

// fluid.simd, refused (naming the CPU's targets) when this CPU cannot run it.
sph::SimdTarget simd_of(const Params& p) {
  try {
    return sph::simd_target_from_name(p.fluid.simd);
  } catch (const std::invalid_argument& e) {
    throw ParamException("fluid.simd", e.what());
  }
}

}  // namespace

SphModel::SphModel(const Params& p, const RunSetup& setup, SimState initial)
    : Simulation(p, setup, std::move(initial)),
      box_(Vec3(p.box.lx, p.box.ly, p.box.lz)),
      kernel_(p.fluid.dx * p.fluid.h_over_dx),
      eos_{p.fluid.density, p.fluid.sound_speed, p.fluid.gamma, p.fluid.background_pressure},
      mass_(p.fluid.density * p.fluid.dx * p.fluid.dx * p.fluid.dx),
      threads_(thread_count(p.fluid.threads)),
      simd_(simd_of(p)),
      viscous_(sph::viscous_operator_from_name(p.fluid.viscous_operator)),
      rep_{p.repulsion.F, p.repulsion.range, p.repulsion.cutoff_ranges, p.repulsion.shifted},
      lub_{p.fluid.viscosity, effective_sph_cutoff(p), p.lubrication.min_gap, true,
           p.lubrication.sph_cutoff_tangential} {
  const double dx = p.fluid.dx;
  no_slip_settings_.eta = p.fluid.viscosity;
  {
    const auto vc = sph::viscous_coefficients(viscous_, 1.0);
    no_slip_settings_.central = vc.central;
    no_slip_settings_.velocity = vc.velocity;
    no_slip_settings_.regulariser2 = vc.regulariser * kernel_.h * kernel_.h;
  }
  no_slip_settings_.mass = mass_;
  no_slip_settings_.simd = simd_;
  no_slip_settings_.beta_max = p.fluid.no_slip_beta_max;
  no_slip_settings_.min_distance = p.fluid.no_slip_min_distance * dx;
  no_slip_settings_.rigid_reference = p.fluid.no_slip_reference == "rigid";
  no_slip_settings_.curvature = p.fluid.no_slip_curvature;
  no_slip_settings_.stiffness_max = p.fluid.no_slip_stiffness_max;
  const int nx = static_cast<int>(std::lround(p.box.lx / dx));
  const int ny = static_cast<int>(std::lround(p.box.ly / dx));
  const int nz = static_cast<int>(std::lround(p.box.lz / dx));
  particles_.resize(static_cast<std::size_t>(nx) * ny * nz);
  const double U = p.flow.velocity;
  const double k_tg = p.flow.wavenumber > 0 ? p.flow.wavenumber : 2 * M_PI / p.box.lx;
  const Vec3 dir = p.flow.force_direction.normalized();
  std::size_t n = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k, ++n) {
        const double x = (i + 0.5) * dx, y = (j + 0.5) * dx, z = (k + 0.5) * dx;
        particles_.x[n] = x;
        particles_.y[n] = y;
        particles_.z[n] = z;
        if (p.flow.initial == "uniform") {
          particles_.vx[n] = U * dir.x();
          particles_.vy[n] = U * dir.y();
          particles_.vz[n] = U * dir.z();
        } else if (p.flow.initial == "taylor_green_2d") {
          particles_.vx[n] = U * std::sin(k_tg * x) * std::cos(k_tg * y);
          particles_.vy[n] = -U * std::cos(k_tg * x) * std::sin(k_tg * y);
        } else if (p.flow.initial == "kolmogorov") {  // U sin(k y) along x
          const double ky = p.flow.wavenumber > 0 ? p.flow.wavenumber : 2 * M_PI / p.box.ly;
          particles_.vx[n] = U * std::sin(ky * y);
        } else if (p.flow.initial == "taylor_green_3d") {
          particles_.vx[n] = U * std::sin(k_tg * x) * std::cos(k_tg * y) * std::cos(k_tg * z);
          particles_.vy[n] = -U * std::cos(k_tg * x) * std::sin(k_tg * y) * std::cos(k_tg * z);
        }
      }
  body_k_ = p.flow.wavenumber > 0 ? p.flow.wavenumber : 2 * M_PI / p.box.ly;

  // Time-step limits (docs/physics.md), h = dx.
  const double h = kernel_.h;
  // A background pressure pb stiffens the particles' arrangement as a sound speed of
  // sqrt(pb/rho0) would (measured with cs = 2, rho0 = 1: a fluid at rest with pb = 60
  // blew up after 94 steps of 0.25 h/cs, at half that step it did not); it enters the
  // acoustic limit so.
  const double pb = p.fluid.background_pressure;
  const double signal =
      pb > 0 ? std::sqrt(p.fluid.sound_speed * p.fluid.sound_speed + pb / p.fluid.density)
             : p.fluid.sound_speed;
  dt_acoustic_ = p.fluid.dt_acoustic * h / signal;
  dt_viscous_ = p.fluid.dt_viscous * p.fluid.density * h * h / p.fluid.viscosity;
  const double g = p.flow.body_force == "none" ? 0.0 : std::abs(p.flow.force);
  dt_force_ = g > 0 ? p.fluid.dt_force * std::sqrt(h / g) : std::numeric_limits<double>::infinity();
  dt_limit_ = std::min({dt_acoustic_, dt_viscous_, dt_force_});
  // The dt of the first step when the scenario gives it; else at most the limit.
  no_slip_settings_.dt = setup.dt_auto ? dt_limit_ : setup.dt;

  try {
    // Rows start with their entries beyond 2h, which take the kernel's outer bracket alone.
    const double inner = 2 * kernel_.h;
    list_ = std::make_unique<sph::NeighbourList>(box_, kernel_.rcut, p.fluid.skin * dx, threads_,
                                                 simd_, inner);
  } catch (const std::invalid_argument& e) {
    throw ParamException("fluid.dx", e.what());
  }
  const std::size_t np = particles_.size();
  dispx_.assign(np, 0.0);
  dispy_.assign(np, 0.0);
  dispz_.assign(np, 0.0);

  // Beads: the scenario's centres are relative to the box centre.
  if (!state_.beads.x.empty()) {
    const Vec3 mid = 0.5 * box_.L;
    Vec3s centres = state_.beads.x;
    for (auto& c : centres) c += mid;
    try {
      beads_ = sph::make_rigid_beads(
          particles_, box_, centres, state_.beads.radius, mass_,
          p.fluid.bead_particles == "shells"            ? sph::BeadParticles::Shells
          : p.fluid.bead_particles == "cell_pattern"    ? sph::BeadParticles::CellPattern
          : p.fluid.bead_particles == "quarter_pattern" ? sph::BeadParticles::QuarterPattern
                                                        : sph::BeadParticles::Lattice,
          dx);
    } catch (const std::invalid_argument& e) {
      throw ParamException("beads", e.what());
    }
    for (auto& B : beads_) B.update_omega();
    dispx_.assign(particles_.size(), 0.0);  // shells and patterns change the count
    dispy_.assign(particles_.size(), 0.0);
    dispz_.assign(particles_.size(), 0.0);
    // Fluid at the bead particles' sites is gone; whatever initial flow was there too.
    sph::place_bead_particles(particles_, box_, beads_, dispx_, dispy_, dispz_);
    state_.beads.mass = beads_[0].mass;
    state_.beads.inertia = beads_[0].inertia_body.trace() / 3;
    mirror_bead_state();
  }
  rebuild_list();
  compute_forces();
  bead_forces(psi(0));
}

void SphModel::prescribe_bead(int b, const Vec3& v, const Vec3& omega, bool hold_position) {
  auto& B = beads_.at(static_cast<std::size_t>(b));
  B.prescribed = true;
  B.hold_position = hold_position;
  B.v = v;
  B.omega = omega;
  B.L = B.q * (B.inertia_body * (B.q.conjugate() * omega));
  std::vector<double> dx(particles_.size()), dy(dx), dz(dx);
  sph::place_bead_particles(particles_, box_, beads_, dx, dy, dz);
  mirror_bead_state();
  compute_forces();
  bead_forces(psi(0));
}

Vec3 SphModel::total_momentum() const {
  const auto& q = particles_;
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.bead[i] < 0) m += mass_ * Vec3(q.vx[i], q.vy[i], q.vz[i]);
  for (const auto& B : beads_) m += B.mass * B.v;
  return m;
}

Vec3 SphModel::bead_separation(int a, int b) const {
  const Vec3 d = beads_.at(a).centre() - beads_.at(b).centre();
  return Vec3(sph::PeriodicBox::image(d.x(), box_.L[0], box_.inv[0]),
              sph::PeriodicBox::image(d.y(), box_.L[1], box_.inv[1]),
              sph::PeriodicBox::image(d.z(), box_.L[2], box_.inv[2]));
}

LubricationLaw::Resistance SphModel::lubrication_resistance(int a, int b) const {
  const double r = state_.beads.radius;
  return lub_.resistance(bead_separation(a, b).norm() - 2 * r, r, r);
}

void SphModel::bead_forces(double field_angle) {
  if (beads_.empty()) return;
  PhaseTimer timer(timings_.beads);
  sph::bead_hydrodynamic_loads(particles_, mass_, beads_);
  const std::size_t n = beads_.size();
  Vec3s f(n, Vec3::Zero());
  const double a = state_.beads.radius;
  const DipoleEvaluator dipole{field_direction(field_angle), params_.magnetic.F0, a};
  const RepulsionEvaluator repulsion{rep_, a, &pair_clamps_};
  const ImageSeparation sep{*this};
  const bool mag = params_.magnetic.enabled, rep = params_.repulsion.enabled;
  if (mag && rep)
    add_summed_pair_forces(n, sep, f, dipole, repulsion);
  else if (mag)
    add_summed_pair_forces(n, sep, f, dipole);
  else if (rep)
    add_summed_pair_forces(n, sep, f, repulsion);
  for (std::size_t b = 0; b < n; ++b) {
    auto& B = beads_[b];
    B.force = B.hydro_force + f[b];
    B.torque = B.hydro_torque + (B.q * B.centre_body).cross(f[b]);
  }
}

void SphModel::kick_beads(double half) {
  for (auto& B : beads_) {
    if (B.prescribed) continue;
    B.v += (half / B.mass) * B.force;
    B.L += half * B.torque;
    B.update_omega();
  }
}

// Backward Euler for the lubrication correction of every pair within its cut-off, by
// the Bian-Ellero pair sweep on the beads' centre velocities (no drag: the fluid
// particles give the resolved part). Pairs with a prescribed bead are left out.
void SphModel::lubricate_beads(double dt) {
  if (!params_.lubrication.enabled || beads_.size() < 2) return;
  PhaseTimer timer(timings_.beads);
  const double a = state_.beads.radius;
  std::vector<LubricatedPair> pairs;
  for_each_bead_pair(beads_.size(), ImageSeparation{*this},
                     [&](std::size_t i, std::size_t j, const Vec3& r, double R) {
                       if (beads_[i].prescribed || beads_[j].prescribed) return;
                       if (!LubricationEvaluator::in_range(lub_, a, R)) return;
                       const auto res = LubricationEvaluator::resistance(lub_, a, R, &pair_clamps_);
                       pairs.push_back({static_cast<int>(i), static_cast<int>(j), r / R, res.normal,
                                        res.tangential});
                     });
  if (pairs.empty()) return;
  std::vector<double> mass(beads_.size());
  Vec3s v(beads_.size());
  for (std::size_t b = 0; b < beads_.size(); ++b) {
    mass[b] = beads_[b].mass;
    v[b] = beads_[b].centre_velocity();
  }
  const Vec3s before = v;
  const SweepStats st = lubrication_pair_sweep(pairs, mass, 0.0, dt, params_.lubrication.max_sweeps,
                                               params_.lubrication.tolerance, v);
  stats_.sweeps += st.sweeps;
  if (!st.converged) ++stats_.unconverged;
  for (std::size_t b = 0; b < beads_.size(); ++b) {
    auto& B = beads_[b];
    if (B.prescribed) continue;
    const Vec3 J = B.mass * (v[b] - before[b]);  // impulse at the sphere centre
    B.v += J / B.mass;
    B.L += (B.q * B.centre_body).cross(J);
    B.update_omega();
  }
}

void SphModel::mirror_bead_state() {
  BeadState& s = state_.beads;
  for (std::size_t b = 0; b < beads_.size(); ++b) {
    const auto& B = beads_[b];
    s.x[b] = B.centre();
    s.v[b] = B.centre_velocity();
    s.w[b] = B.omega;
    s.q[b] = B.q;
  }
}

void SphModel::rebuild_list() {
  PhaseTimer timer(timings_.list);
  auto& q = particles_;
  if (builds_ % params_.fluid.reorder_every == 0) q.permute(list_->cell_order(q.x, q.y, q.z));
  list_->build(q.x, q.y, q.z);
  ++builds_;
  if (!beads_.empty()) {
    sph::index_bead_members(q, beads_);
    rows_ = sph::no_slip_rows(q, *list_, row_mask_, threads_);
  }
  const std::int64_t n = static_cast<std::int64_t>(q.size());
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads_))
  for (std::int64_t i = 0; i < n; ++i) dispx_[i] = dispy_[i] = dispz_[i] = 0.0;
}

void SphModel::compute_forces() {
  auto& q = particles_;
  {
    PhaseTimer timer(timings_.density);
    sph::compute_density(q, *list_, box_, kernel_, threads_, simd_, &buffers_);
    sph::compute_pressure(q, mass_, eos_, threads_);
  }
  const bool with_beads = !beads_.empty();
  {
    PhaseTimer timer(timings_.forces);
    sph::compute_accelerations(q, q.vx, q.vy, q.vz, *list_, box_, kernel_, params_.fluid.viscosity,
                               mass_, threads_, with_beads ? row_mask_.data() : nullptr, simd_,
                               viscous_, &buffers_);
  }
  if (with_beads) {
    PhaseTimer timer(timings_.no_slip);
    last_no_slip_limited_ = sph::compute_no_slip_accelerations(
        q, rows_, beads_, *list_, box_, kernel_, no_slip_settings_, threads_, &buffers_);
    no_slip_limited_ += last_no_slip_limited_;
  }
  // The body force drives the fluid only (a bead's particles carry its SPH load).
  const std::string& bf = params_.flow.body_force;
  const std::int64_t n = static_cast<std::int64_t>(q.size());
  const std::int32_t* bead = q.bead.data();
  if (bf == "kolmogorov") {
    const double F = params_.flow.force, k = body_k_;
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads_))
    for (std::int64_t i = 0; i < n; ++i)
      if (bead[i] < 0) q.ax[i] += F * std::sin(k * q.y[i]);
  } else if (bf == "constant") {
    const Vec3 g = params_.flow.force * params_.flow.force_direction.normalized();
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads_))
    for (std::int64_t i = 0; i < n; ++i) {
      if (bead[i] >= 0) continue;
      q.ax[i] += g.x();
      q.ay[i] += g.y();
      q.az[i] += g.z();
    }
  }
}

int SphModel::advance(double dt) {
  PhaseTimer timer(timings_.total);
  auto& q = particles_;
  const std::int64_t n = static_cast<std::int64_t>(q.size());
  const double half = 0.5 * dt;
  const std::int32_t* bead = q.bead.data();
  no_slip_settings_.dt = dt;
  // Beads: half kick, then the rigid drift; their particles follow.
  kick_beads(half);
  for (auto& B : beads_) {
    if (!B.hold_position) {
      B.com += dt * B.v;
      B.q = rotate(B.q, B.omega, dt);
    }
    if (!B.prescribed) B.update_omega();
  }
  if (!beads_.empty()) sph::place_bead_particles(q, box_, beads_, dispx_, dispy_, dispz_);
  double max_disp2 = 0;
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads_)) reduction(max : max_disp2)
  for (std::int64_t i = 0; i < n; ++i) {
    if (bead[i] >= 0) {
      max_disp2 = std::max(max_disp2,
                           dispx_[i] * dispx_[i] + dispy_[i] * dispy_[i] + dispz_[i] * dispz_[i]);
      continue;
    }
    q.vx[i] += half * q.ax[i];
    q.vy[i] += half * q.ay[i];
    q.vz[i] += half * q.az[i];
    q.x[i] = box_.wrap(q.x[i] + dt * q.vx[i], 0);
    q.y[i] = box_.wrap(q.y[i] + dt * q.vy[i], 1);
    q.z[i] = box_.wrap(q.z[i] + dt * q.vz[i], 2);
    dispx_[i] += dt * q.vx[i];
    dispy_[i] += dt * q.vy[i];
    dispz_[i] += dt * q.vz[i];
    max_disp2 =
        std::max(max_disp2, dispx_[i] * dispx_[i] + dispy_[i] * dispy_[i] + dispz_[i] * dispz_[i]);
  }
  const double half_skin = 0.5 * list_->skin();
  if (max_disp2 >= half_skin * half_skin) rebuild_list();
  // The viscous term takes the half-kicked velocity (Groot & Warren lambda = 1/2;
  // lambda = 1, v + dt a_old, halves the stable viscous step).
  compute_forces();
  bead_forces(psi(dt));
  bead = q.bead.data();  // the rebuild may have reordered the arrays
  // The finiteness check of every particle rides along: each thread reads its own rows,
  // which a serial scan would pull into one core's cache just before the other thread
  // writes them again.
  double vmax2 = 0;
  int nonfinite = 0;
#pragma omp parallel for schedule(static) num_threads(threads_for_pass(threads_)) \
    reduction(max : vmax2) reduction(| : nonfinite)
  for (std::int64_t i = 0; i < n; ++i) {
    if (bead[i] >= 0) {
      nonfinite |= !std::isfinite(q.d[i]);
      continue;
    }
    q.vx[i] += half * q.ax[i];
    q.vy[i] += half * q.ay[i];
    q.vz[i] += half * q.az[i];
    vmax2 = std::max(vmax2, q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i]);
    nonfinite |= !std::isfinite(q.vx[i] + q.vy[i] + q.vz[i] + q.d[i]);
  }
  kick_beads(half);
  lubricate_beads(dt);
  if (!beads_.empty()) {
    // The bead particles carry the velocity of the new rigid motion (what snapshots and
    // diagnostics read; the no-slip pairs use the bead kinematics directly).
    for (const auto& B : beads_) {
      const Mat3 R = B.q.toRotationMatrix();
      for (std::int32_t i : B.members) {
        const Vec3 v = B.velocity_at(R * Vec3(q.bx[i], q.by[i], q.bz[i]));
        nonfinite |= !v.allFinite();
        q.vx[i] = v.x();
        q.vy[i] = v.y();
        q.vz[i] = v.z();
      }
    }
    mirror_bead_state();
  }
  check_finite(nonfinite != 0);
  // Weak compressibility needs Mach << 1; a fluid speed of half the speed of sound means
  // the run has gone unstable (a silent wrong run otherwise).
  const double cs = params_.fluid.sound_speed;
  if (vmax2 > 0.25 * cs * cs) {
    std::ostringstream os;
    os << "step " << state_.step << " (t = " << state_.t << "): the fluid reached Mach "
       << std::sqrt(vmax2) / cs << " (max speed " << std::sqrt(vmax2)
       << "): the run is unstable; lower time.dt or fluid.dt_acoustic/dt_viscous, or raise "
          "fluid.sound_speed if the flow itself is this fast";
    throw SimulationError(os.str());
  }
  return 1;
}

void SphModel::check_finite(bool scan_particles) const {
  const auto& q = particles_;
  for (std::size_t i = 0; scan_particles && i < q.size(); ++i)
    if (!std::isfinite(q.vx[i] + q.vy[i] + q.vz[i] + q.d[i])) {
      std::ostringstream os;
      os << "step " << state_.step << " (t = " << state_.t << "): fluid particle " << q.id[i]
         << " has a non-finite velocity or density (unstable time step or Mach number?)";
      throw SimulationError(os.str());
    }
  for (std::size_t b = 0; b < beads_.size(); ++b)
    if (!beads_[b].com.allFinite() || !beads_[b].v.allFinite() || !beads_[b].L.allFinite()) {
      std::ostringstream os;
      os << "step " << state_.step << " (t = " << state_.t << "): bead " << b
         << " has a non-finite position or velocity";
      throw SimulationError(os.str());
    }
}

std::string SphModel::describe() const {
  std::ostringstream os;
  os << "SPH: " << particles_.size() << " particles, m = " << mass_ << ", p0 = " << eos_.p0()
     << ", dt limits: acoustic " << dt_acoustic_ << ", viscous " << dt_viscous_ << ", force "
     << dt_force_ << "; " << threads_ << " threads, cells " << list_->cells(0) << "x"
     << list_->cells(1) << "x" << list_->cells(2) << ", skin " << list_->skin() << ", simd "
     << sph::simd_target_name(simd_) << ", viscous operator " << params_.fluid.viscous_operator;
  if (!beads_.empty()) {
    // Where each centre sits on the lattice decides its particle count
    // (docs/decisions/bead-particles.md, "Beads from the lattice"), so the range is given when the
    // beads differ.
    auto [lo, hi] = std::minmax_element(beads_.begin(), beads_.end(),
                                        [](const sph::RigidBead& a, const sph::RigidBead& b) {
                                          return a.members.size() < b.members.size();
                                        });
    const bool differ = hi->members.size() != lo->members.size();
    os << "; " << beads_.size() << " beads of " << lo->members.size();
    if (differ) os << "-" << hi->members.size();
    os << " particles (mass " << lo->mass;
    if (differ) os << "-" << hi->mass;
    os << "), " << rows_.size() << " no-slip rows";
  }
  if (beads_.size() > 1 && params_.lubrication.enabled)
    os << "; lubrication correction below gaps of " << lub_.cutoff << " a (normal), "
       << lub_.tangential_reach() << " a (tangential)";
  return os.str();
}

std::optional<FluidSummary> SphModel::fluid_summary() const {
  // Serial sums in particle order: the same bits for any thread count.
  const auto& q = particles_;
  FluidSummary s;
  s.simd = sph::simd_target_name(simd_);
  double ke = 0, vmax2 = 0, emax = 0, e2 = 0;
  Vec3 mom = Vec3::Zero();
  const double rho0 = params_.fluid.density;
  std::int64_t count = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.bead[i] >= 0) continue;  // fluid particles only
    ++count;
    const double v2 = q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i];
    ke += 0.5 * mass_ * v2;
    vmax2 = std::max(vmax2, v2);
    mom += mass_ * Vec3(q.vx[i], q.vy[i], q.vz[i]);
    const double err = mass_ * q.d[i] / rho0 - 1;
    emax = std::max(emax, std::abs(err));
    e2 += err * err;
  }
  s.kinetic_energy = ke;
  s.max_speed = std::sqrt(vmax2);
  s.density_error_max = emax;
  s.particles = count;
  s.density_error_rms = count ? std::sqrt(e2 / static_cast<double>(count)) : 0.0;
  s.momentum = mom;
  return s;
}

Snapshot SphModel::snapshot() const {
  Snapshot s = Simulation::snapshot();
  auto fluid = std::make_shared<FluidState>();
  const auto& q = particles_;
  // Fluid particles only, in creation order (so frames of a stream line up).
  std::vector<std::int32_t> slot(q.size(), -1);
  std::int32_t count = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.bead[i] < 0) slot[static_cast<std::size_t>(q.id[i])] = 0;
  for (auto& k : slot)
    if (k == 0) k = count++;
  fluid->x.resize(static_cast<std::size_t>(count));
  fluid->v.resize(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.bead[i] >= 0) continue;
    const auto k = static_cast<std::size_t>(slot[static_cast<std::size_t>(q.id[i])]);
    fluid->x[k] = Eigen::Vector3f(static_cast<float>(q.x[i]), static_cast<float>(q.y[i]),
                                  static_cast<float>(q.z[i]));
    fluid->v[k] = Eigen::Vector3f(static_cast<float>(q.vx[i]), static_cast<float>(q.vy[i]),
                                  static_cast<float>(q.vz[i]));
  }
  s.fluid = fluid;
  return s;
}

}  // namespace magchain
