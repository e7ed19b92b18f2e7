#include "engine/models/sph_mach_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

namespace magchain {

namespace {

// %.6g, as the other messages of the parameter checks print numbers.
std::string num(double x) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 6).ptr;
  return std::string(buf, end);
}

}  // namespace

// sph: the beads' speed scale against the speed of sound, up front (weak
// compressibility needs Mach << 1; beyond Mach 0.5 the run stops at its first steps as
// unstable). A chain turning with the field moves its ends at omega R, R its half
// length; its magnetic and viscous torques balance at w_c (Eq. 27), so the beads move
// at about max(omega, w_c) R whether or not the chain follows.
void check_mach_of_beads(const Params& p, const RunSetup& s) {
  if (p.beads.count <= 0) return;
  const double a = p.beads.radius;
  double half_length = 0.5 * p.beads.count * (2 * a + p.beads.gap);
  if (p.beads.layout == "positions" && !p.beads.positions.empty()) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& x : p.beads.positions) centre += x;
    centre /= static_cast<double>(p.beads.positions.size());
    half_length = 0;
    for (const Vec3& x : p.beads.positions)
      half_length = std::max(half_length, (x - centre).norm() + a);
  }
  const double rate = std::max(s.omega, std::isfinite(s.omega_c_eq27) ? s.omega_c_eq27 : 0.0);
  const double speed = rate * half_length, cs = p.fluid.sound_speed;
  if (speed > 0.1 * cs)
    throw ParamException("fluid.sound_speed",
                         "too low for this chain: its beads move at about " + num(speed) +
                             " (max(omega, w_c of Eq. 27) x its half length " + num(half_length) +
                             "), Mach " + num(speed / cs) + ", above 0.1");
}

}  // namespace magchain
