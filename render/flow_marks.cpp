#include "render/flow_marks.hpp"

#include <algorithm>
#include <cmath>

namespace magchain {

namespace {

// (u'_x, u'_z) at (x, z): the in-plane velocity in the frame rotating at omega about c.
bool frame_velocity(const PlaneVelocity& u, const FlowView& v, double x, double z, double& ux,
                    double& uz) {
  Vec3 w;
  if (!u(x, z, w)) return false;
  ux = w.x() + v.omega * (z - v.cz);
  uz = w.z() - v.omega * (x - v.cx);
  return std::isfinite(ux) && std::isfinite(uz);
}

bool in_view(const FlowView& v, double x, double z) {
  return x >= v.x0 && x <= v.x1 && z >= v.z0 && z <= v.z1;
}

}  // namespace

std::vector<Segment> velocity_arrows(const PlaneVelocity& u, const FlowView& v, double spacing,
                                     double vmax) {
  struct Sample {
    double x, z, ux, uz;
  };
  std::vector<Sample> samples;
  double largest = 0;
  for (double z = v.z0 + 0.5 * spacing; z < v.z1; z += spacing)
    for (double x = v.x0 + 0.5 * spacing; x < v.x1; x += spacing) {
      Vec3 w;
      if (!u(x, z, w) || !std::isfinite(w.x()) || !std::isfinite(w.z())) continue;
      samples.push_back({x, z, w.x(), w.z()});
      largest = std::max(largest, std::hypot(w.x(), w.z()));
    }
  const double scale = vmax > 0 ? vmax : largest;
  std::vector<Segment> out;
  if (!(scale > 0)) return out;
  for (const Sample& s : samples) {
    const double speed = std::hypot(s.ux, s.uz);
    const double len = spacing * std::min(1.0, speed / scale);
    if (len < 0.05 * spacing) continue;  // too short to show a direction
    const double ex = s.ux / speed, ez = s.uz / speed;
    const double bx = s.x - 0.5 * len * ex, bz = s.z - 0.5 * len * ez;
    const double tx = s.x + 0.5 * len * ex, tz = s.z + 0.5 * len * ez;
    out.push_back({bx, bz, tx, tz});
    const double head = 0.3 * len;  // strokes at +-25 degrees off the shaft
    const double c = std::cos(0.436), sn = std::sin(0.436);
    out.push_back({tx, tz, tx - head * (c * ex - sn * ez), tz - head * (sn * ex + c * ez)});
    out.push_back({tx, tz, tx - head * (c * ex + sn * ez), tz - head * (-sn * ex + c * ez)});
  }
  return out;
}

std::vector<std::vector<Vec3>> flow_lines(const PlaneVelocity& u, const FlowView& v, double spacing,
                                          double step, double max_length) {
  std::vector<std::vector<Vec3>> lines;
  const int nx = std::max(1, static_cast<int>((v.x1 - v.x0) / spacing));
  const int nz = std::max(1, static_cast<int>((v.z1 - v.z0) / spacing));
  // Cells a line has passed through: no new seed there, so the lines do not pile up.
  std::vector<unsigned char> visited(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz),
                                     0);
  auto cell_of = [&](double x, double z) -> long {
    const int i = static_cast<int>((x - v.x0) / spacing),
              k = static_cast<int>((z - v.z0) / spacing);
    if (i < 0 || k < 0 || i >= nx || k >= nz) return -1;
    return static_cast<long>(k) * nx + i;
  };
  // The scale of "slow": the largest in-plane speed at the seeds in the lab frame (in the
  // chain's frame a liquid turning with the chain is at rest, to round-off).
  double largest = 0;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      Vec3 w;
      if (u(v.x0 + (i + 0.5) * spacing, v.z0 + (k + 0.5) * spacing, w) && std::isfinite(w.x()) &&
          std::isfinite(w.z()))
        largest = std::max(largest, std::hypot(w.x(), w.z()));
    }
  if (!(largest > 0)) return lines;
  const double slow = 1e-3 * largest;
  // One direction of a line from (x, z): the points after the seed.
  auto trace = [&](double x, double z, double sign) {
    std::vector<Vec3> pts;
    const double sx = x, sz = z;
    for (double walked = 0; walked < max_length; walked += step) {
      double ax = 0, az = 0, bx = 0, bz = 0;
      if (!frame_velocity(u, v, x, z, ax, az)) break;
      const double sa = std::hypot(ax, az);
      if (sa < slow) break;
      const double mx = x + 0.5 * sign * step * ax / sa, mz = z + 0.5 * sign * step * az / sa;
      if (!frame_velocity(u, v, mx, mz, bx, bz)) break;
      const double sb = std::hypot(bx, bz);
      if (sb < slow) break;
      const double nx_ = x + sign * step * bx / sb, nz_ = z + sign * step * bz / sb;
      double cx = 0, cz = 0;  // the new point must have a velocity too
      if (!in_view(v, nx_, nz_) || !frame_velocity(u, v, nx_, nz_, cx, cz)) break;
      x = nx_;
      z = nz_;
      // A closed line (a vortex) ends where it started.
      if (walked > 2 * step && std::hypot(x - sx, z - sz) < step) {
        pts.emplace_back(sx, 0.0, sz);
        break;
      }
      pts.emplace_back(x, 0.0, z);
      const long c = cell_of(x, z);
      if (c >= 0) visited[static_cast<std::size_t>(c)] = 1;
    }
    return pts;
  };
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c =
          static_cast<std::size_t>(k) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
      if (visited[c]) continue;
      const double x = v.x0 + (i + 0.5) * spacing, z = v.z0 + (k + 0.5) * spacing;
      double ux = 0, uz = 0;
      if (!frame_velocity(u, v, x, z, ux, uz) || std::hypot(ux, uz) < slow) continue;
      visited[c] = 1;
      std::vector<Vec3> back = trace(x, z, -1.0), ahead = trace(x, z, 1.0);
      std::vector<Vec3> line(back.rbegin(), back.rend());
      line.emplace_back(x, 0.0, z);
      line.insert(line.end(), ahead.begin(), ahead.end());
      if (line.size() >= 3) lines.push_back(std::move(line));
    }
  return lines;
}

}  // namespace magchain
