#include "engine/sph/rigid_beads.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace magchain::sph {

void RigidBead::update_omega() {
  const Mat3 R = q.toRotationMatrix();
  omega = R * (inertia_body_inv * (R.transpose() * L));
}

namespace {

// Points spread evenly over a sphere of radius r about the origin (a Fibonacci spiral):
// count = round(4 pi r^2 / dx^2), one particle per dx^2 of shell surface, at least one.
std::vector<Vec3> shell_points(double r, double dx) {
  const int count = std::max(1, static_cast<int>(std::lround(4 * M_PI * r * r / (dx * dx))));
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(count));
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int m = 0; m < count; ++m) {
    const double z = count == 1 ? 0.0 : 1 - (2.0 * m + 1) / count;
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = golden * m;
    pts.emplace_back(r * rho * std::cos(phi), r * rho * std::sin(phi), r * z);
  }
  return pts;
}

// The sites of a cubic lattice of spacing dx offset by (o, o, o) dx from the origin
// (points at (i + o, j + o, k + o) dx) strictly inside a sphere of radius r about it.
// For o = 1/2 and 1/4 and a whole r/dx no such point lies on the sphere (in units of
// dx/2 or dx/4 the coordinates are odd and a sum of three odd squares is 3 mod 8, while
// (2 r/dx)^2 and (4 r/dx)^2 are 0 or 4 mod 8), so the set does not depend on round-off.
std::vector<Vec3> pattern_points(double r, double dx, double o) {
  std::vector<Vec3> pts;
  const int n = static_cast<int>(std::ceil(r / dx)) + 1;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const Vec3 s = dx * Vec3(i + o, j + o, k + o);
        if (s.squaredNorm() < r * r) pts.push_back(s);
      }
  return pts;
}

// A bead's own points (offsets from its centre) for the constructions that replace the
// lattice sites inside the sphere.
std::vector<Vec3> bead_points(BeadParticles kind, double radius, double dx) {
  if (kind == BeadParticles::CellPattern) return pattern_points(radius, dx, 0.5);
  if (kind == BeadParticles::QuarterPattern) return pattern_points(radius, dx, 0.25);
  std::vector<Vec3> points;  // Shells
  for (double r = radius - 0.5 * dx; r > 0; r -= dx)
    for (const Vec3& s : shell_points(r, dx)) points.push_back(s);
  return points;
}

// Replaces the lattice particles inside each sphere by the bead's own points (offsets
// from its centre): shells of particles at radii a - (k - 1/2) dx, k = 1, 2, ... (docs/physics.md:
// the authors' construction, 119 per bead at dx = a/3 there, 110 here with one
// particle per dx^2 of shell), or a lattice pattern. The fluid particles
// keep their order; the beads' points follow, bead by bead, and the ids are renumbered
// (creation order).
void replace_by_points(Particles& p, const PeriodicBox& box, const Vec3s& centres,
                       const std::vector<Vec3>& points) {
  if (points.empty())
    throw std::invalid_argument("the beads hold no particle of their shells or pattern at this dx");
  std::vector<std::int32_t> keep;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.bead[i] < 0) keep.push_back(static_cast<std::int32_t>(i));
  p.permute(keep);
  for (std::size_t b = 0; b < centres.size(); ++b)
    for (const Vec3& s : points) {
      const Vec3 x = centres[b] + s;
      p.x.push_back(box.wrap(x.x(), 0));
      p.y.push_back(box.wrap(x.y(), 1));
      p.z.push_back(box.wrap(x.z(), 2));
      for (auto* v : {&p.vx, &p.vy, &p.vz, &p.ax, &p.ay, &p.az, &p.d, &p.p, &p.bx, &p.by, &p.bz})
        v->push_back(0.0);
      p.bead.push_back(static_cast<std::int32_t>(b));
      p.id.push_back(0);
    }
  for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<std::int32_t>(i);
}

}  // namespace

std::vector<RigidBead> make_rigid_beads(Particles& p, const PeriodicBox& box, const Vec3s& centres,
                                        double radius, double particle_mass, BeadParticles kind,
                                        double dx) {
  if (kind != BeadParticles::Lattice && !(dx > 0))
    throw std::invalid_argument("shell and pattern beads need the lattice spacing dx > 0");
  std::vector<RigidBead> beads(centres.size());
  // The lattice particles strictly inside each sphere, in particle (creation) order.
  for (std::size_t b = 0; b < centres.size(); ++b) {
    const Vec3 X = centres[b];
    bool any = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 r(PeriodicBox::image(p.x[i] - X.x(), box.L[0], box.inv[0]),
                   PeriodicBox::image(p.y[i] - X.y(), box.L[1], box.inv[1]),
                   PeriodicBox::image(p.z[i] - X.z(), box.L[2], box.inv[2]));
      if (r.squaredNorm() >= radius * radius) continue;
      if (p.bead[i] >= 0)
        throw std::invalid_argument("beads " + std::to_string(p.bead[i]) + " and " +
                                    std::to_string(b) + " overlap");
      p.bead[i] = static_cast<std::int32_t>(b);
      any = true;
    }
    if (!any)
      throw std::invalid_argument("bead " + std::to_string(b) + " holds no lattice particle");
  }
  if (kind != BeadParticles::Lattice)
    replace_by_points(p, box, centres, bead_points(kind, radius, dx));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.bead[i] >= 0) beads[p.bead[i]].members.push_back(static_cast<std::int32_t>(i));

  for (std::size_t b = 0; b < centres.size(); ++b) {
    RigidBead& B = beads[b];
    B.radius = radius;
    const Vec3 X = centres[b];
    auto offset = [&](std::int32_t i) {
      return Vec3(PeriodicBox::image(p.x[i] - X.x(), box.L[0], box.inv[0]),
                  PeriodicBox::image(p.y[i] - X.y(), box.L[1], box.inv[1]),
                  PeriodicBox::image(p.z[i] - X.z(), box.L[2], box.inv[2]));
    };
    Vec3 sum = Vec3::Zero();
    for (std::int32_t i : B.members) sum += offset(i);
    const double count = static_cast<double>(B.members.size());
    const Vec3 com_offset = sum / count;  // com - X
    B.com = X + com_offset;
    B.centre_body = -com_offset;
    B.mass = count * particle_mass;
    Mat3 I = Mat3::Zero();
    for (std::int32_t i : B.members) {
      const Vec3 rb = offset(i) - com_offset;  // body frame = world frame at t = 0
      p.bx[i] = rb.x();
      p.by[i] = rb.y();
      p.bz[i] = rb.z();
      p.vx[i] = p.vy[i] = p.vz[i] = 0;
      I += particle_mass * (rb.squaredNorm() * Mat3::Identity() - rb * rb.transpose());
    }
    B.inertia_body = I;
    B.inertia_body_inv = I.inverse();
  }
  return beads;
}

void index_bead_members(const Particles& p, std::vector<RigidBead>& beads) {
  for (auto& B : beads) B.members.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.bead[i] >= 0) beads[p.bead[i]].members.push_back(static_cast<std::int32_t>(i));
  // Creation order, so sums over a bead's particles do not depend on the reordering.
  for (auto& B : beads)
    std::sort(B.members.begin(), B.members.end(),
              [&](std::int32_t a, std::int32_t b) { return p.id[a] < p.id[b]; });
}

void place_bead_particles(Particles& p, const PeriodicBox& box, const std::vector<RigidBead>& beads,
                          std::vector<double>& dispx, std::vector<double>& dispy,
                          std::vector<double>& dispz) {
  for (const auto& B : beads) {
    const Mat3 R = B.q.toRotationMatrix();
    for (std::int32_t i : B.members) {
      const Vec3 r = R * Vec3(p.bx[i], p.by[i], p.bz[i]);
      const Vec3 x = B.com + r;
      const Vec3 v = B.velocity_at(r);
      const double nx = box.wrap(x.x(), 0), ny = box.wrap(x.y(), 1), nz = box.wrap(x.z(), 2);
      dispx[i] += PeriodicBox::image(nx - p.x[i], box.L[0], box.inv[0]);
      dispy[i] += PeriodicBox::image(ny - p.y[i], box.L[1], box.inv[1]);
      dispz[i] += PeriodicBox::image(nz - p.z[i], box.L[2], box.inv[2]);
      p.x[i] = nx;
      p.y[i] = ny;
      p.z[i] = nz;
      p.vx[i] = v.x();
      p.vy[i] = v.y();
      p.vz[i] = v.z();
    }
  }
}

}  // namespace magchain::sph
