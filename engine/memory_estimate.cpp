#include "engine/memory_estimate.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/model_traits.hpp"
#include "engine/param_schema.hpp"

namespace magchain {

namespace {

// A bead's state and its per-bead work arrays (positions, velocities, forces, the pair
// lists of a few neighbours): far below the dense terms; counted generously.
constexpr double kBytesPerBead = 4096;
// The paper's box (docs/paper-box.md): 1,474 bytes per particle at the peak, 610 of them
// the neighbour list (rows of 152 entries of 4 bytes, neighbours within 3.1 dx: cut-off
// 3 h at h = dx plus the 0.1 dx skin).
constexpr double kParticleBytes = 1474;
constexpr double kParticleListBytes = 610;
constexpr double kMeasuredReachDx = 3.1;

void bound_by(MemoryBound& b, double bytes, const char* what) {
  if (bytes > 0 && bytes < b.bytes) {
    b.bytes = bytes;
    b.what = what;
  }
}

}  // namespace

MemoryBound memory_bound() {
  MemoryBound b;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  b.bytes = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 1e300;
  b.what = "the machine's physical memory";
  std::ifstream cg("/sys/fs/cgroup/memory.max");  // cgroup v2 ("max": none)
  std::string v;
  if (cg >> v && v != "max") {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end && *end == '\0') bound_by(b, x, "the control group's memory.max");
  }
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
    bound_by(b, static_cast<double>(r.rlim_cur), "the address-space limit (ulimit -v)");
  if (::getrlimit(RLIMIT_DATA, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
    bound_by(b, static_cast<double>(r.rlim_cur), "the data-segment limit (ulimit -d)");
  return b;
}

MemoryEstimate dense_bead_memory(const Params& p) {
  const double n = p.beads.count;
  const bool overdamped_dense = p.fluid.dynamics == "overdamped" && p.lubrication.enabled;
  const bool inertial_dense =
      p.fluid.dynamics == "inertial" && p.lubrication.enabled && p.lubrication.solver == "direct";
  if (!overdamped_dense && !inertial_dense)
    return {kBytesPerBead * n, "beads.count", "about 4 kB a bead"};
  // Two dense 3N x 3N matrices of doubles: 2 x 9 N^2 x 8 bytes.
  return {144 * n * n + kBytesPerBead * n, "beads.count",
          std::string("144 N^2 bytes: the dense 3N x 3N ") +
              (overdamped_dense ? "resistance matrix"
                                : "dissipation matrix (lubrication.solver = \"direct\")") +
              " and its Cholesky factor"};
}

MemoryEstimate dense_mobility_memory(const Params& p) {
  const double n = p.beads.count;  // 7 matrices of 36 N^2 doubles
  return {7 * 288 * n * n + kBytesPerBead * n, "beads.count",
          "2016 N^2 bytes: seven dense 6N x 6N matrices (grand mobility, resistance, factors)"};
}

MemoryEstimate lattice_particle_memory(const Params& p) {
  MemoryEstimate e;
  e.key = "fluid.dx";
  const double dx = p.fluid.dx;
  const double particles = p.box.lx * p.box.ly * p.box.lz / (dx * dx * dx);
  const double reach = (3 * p.fluid.h_over_dx + p.fluid.skin) / kMeasuredReachDx;
  const double per_particle =
      kParticleBytes - kParticleListBytes + kParticleListBytes * reach * reach * reach;
  e.bytes = particles * per_particle + kBytesPerBead * p.beads.count;
  std::ostringstream os;
  os.precision(3);
  os << particles << " particles (box.lx x box.ly x box.lz / fluid.dx^3) at "
     << std::lround(per_particle) << " bytes each";
  e.terms = os.str();
  return e;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

void check_memory(const Params& p, const MemoryBound& bound) {
  const ModelTraits* m = find_model(p.fluid.model);
  if (!m || !m->memory) return;
  const MemoryEstimate e = m->memory(p);
  if (!(e.bytes > bound.bytes)) return;
  throw ParamException(e.key, "the " + std::string(m->name) + " model would need about " +
                                  format_bytes(e.bytes) + " (" + e.terms + "), more than " +
                                  bound.what + " (" + format_bytes(bound.bytes) +
                                  "); refused before allocating it");
}

void check_memory(const Params& p) { check_memory(p, memory_bound()); }

}  // namespace magchain
