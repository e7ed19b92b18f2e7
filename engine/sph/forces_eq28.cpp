#include "engine/sph/forces_eq28.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace magchain::sph {

void compute_accelerations(Particles& p, const std::vector<double>& vxs,
                           const std::vector<double>& vys, const std::vector<double>& vzs,
                           const NeighbourList& nl, const PeriodicBox& box,
                           const QuinticKernel& kernel, double eta, double mass, int threads,
                           const std::uint8_t* skip) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  // Everything a neighbour contributes, packed in one 64-byte record per particle (one
  // cache line per neighbour): position, velocity, P/d^2, 1/d^2.
  struct alignas(64) Rec {
    double x, y, z, vx, vy, vz, pd2, id2;
  };
  // Record n is the one of the padding entries of the list rows: NaN, so that the
  // r < rcut test drops them.
  std::vector<Rec> rec(static_cast<std::size_t>(n) + 1);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    const double id2 = 1.0 / (p.d[i] * p.d[i]);
    rec[i] = {p.x[i], p.y[i], p.z[i], vxs[i], vys[i], vzs[i], p.p[i] * id2, id2};
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rec[nl.pad_index()] = {nan, nan, nan, nan, nan, nan, nan, nan};
  const std::int32_t* nb = nl.neighbours().data();
  const Rec* R = rec.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  const double ix = box.inv[0], iy = box.inv[1], iz = box.inv[2];
  const double rc2 = kernel.rcut * kernel.rcut;
  const double inv_h = kernel.inv_h;
  const double dw_scale = kernel.sigma * kernel.inv_h;  // W'(r) = dw_scale * s(q)
  const double visc = (3 + 2) * eta;                    // (D + 2) eta0
  const double inv_m = 1.0 / mass;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    if (skip && skip[i]) continue;
    const double xi = R[i].x, yi = R[i].y, zi = R[i].z;
    const double vxi = R[i].vx, vyi = R[i].vy, vzi = R[i].vz;
    const double Pi = R[i].pd2, Ii = R[i].id2;
    double fx = 0, fy = 0, fz = 0;
    // SIMD reduction: the lanes' order is fixed by the binary, so each particle's sum is
    // the same for any thread count.
    const std::int64_t kb = nl.begin(i), ke = nl.padded_end(i);
#pragma omp simd reduction(+ : fx, fy, fz)
    for (std::int64_t k = kb; k < ke; ++k) {
      const std::int32_t j = nb[k];
      const Rec& nj = R[j];
      const double dx = PeriodicBox::image(xi - nj.x, Lx, ix);
      const double dy = PeriodicBox::image(yi - nj.y, Ly, iy);
      const double dz = PeriodicBox::image(zi - nj.z, Lz, iz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      // Pairs in the skin (rcut <= r) and padding entries contribute exactly zero.
      // (Coincident particles, r2 = 0, contribute zero instead of a NaN.)
      const double inv_r = inv_sqrt(r2);
      const double q = r2 * inv_r * inv_h;
      const double a = std::max(3 - q, 0.0), b = std::max(2 - q, 0.0), c = std::max(1 - q, 0.0);
      const double a2 = a * a, b2 = b * b, c2 = c * c;
      const double dw = dw_scale * (-5 * (a2 * a2) + 30 * (b2 * b2) - 75 * (c2 * c2));  // W'(r)
      const double dvx = vxi - nj.vx, dvy = vyi - nj.vy, dvz = vzi - nj.vz;
      const double ev_over_r = (dx * dvx + dy * dvy + dz * dvz) * (inv_r * inv_r);  // (e.v)/r
      // Force along e_ij = (dx, dy, dz)/r; divide by r once for both terms.
      const double coef = (-(Pi + nj.pd2) + visc * (Ii + nj.id2) * ev_over_r) * (dw * inv_r);
      const bool in = r2 < rc2;
      fx += in ? coef * dx : 0.0;
      fy += in ? coef * dy : 0.0;
      fz += in ? coef * dz : 0.0;
    }
    p.ax[i] = fx * inv_m;
    p.ay[i] = fy * inv_m;
    p.az[i] = fz * inv_m;
  }
}

}  // namespace magchain::sph
