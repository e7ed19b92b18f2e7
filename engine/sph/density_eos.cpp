#include "engine/sph/density_eos.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace magchain::sph {

double EquationOfState::pressure(double rho) const {
  const double r = rho / rho0;
  return p0() * ((gamma == 1.0 ? r : std::pow(r, gamma)) - 1.0) + pb;
}

void compute_density(Particles& p, const NeighbourList& nl, const PeriodicBox& box,
                     const QuinticKernel& kernel, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const std::int32_t* nb = nl.neighbours().data();
  // Positions packed per particle (one 32-byte record a neighbour instead of three loads
  // from three arrays), and one record for the padding entries of the list rows: NaN,
  // so that the r < rcut test drops them.
  struct alignas(32) Pos {
    double x, y, z, pad;
  };
  std::vector<Pos> pos(static_cast<std::size_t>(n) + 1);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) pos[i] = {p.x[i], p.y[i], p.z[i], 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pos[nl.pad_index()] = {nan, nan, nan, 0.0};
  const double rc2 = kernel.rcut * kernel.rcut;
  const Pos* X = pos.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  const double ix = box.inv[0], iy = box.inv[1], iz = box.inv[2];
  const double inv_h = kernel.inv_h, sigma = kernel.sigma, w0 = kernel.w0();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    const double xi = X[i].x, yi = X[i].y, zi = X[i].z;
    double sum = 0;
    const std::int64_t kb = nl.begin(i), ke = nl.padded_end(i);
#pragma omp simd reduction(+ : sum)
    for (std::int64_t k = kb; k < ke; ++k) {
      const std::int32_t j = nb[k];
      const double dx = PeriodicBox::image(xi - X[j].x, Lx, ix);
      const double dy = PeriodicBox::image(yi - X[j].y, Ly, iy);
      const double dz = PeriodicBox::image(zi - X[j].z, Lz, iz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double q = std::sqrt(r2) * inv_h;
      // Branch-free quintic: each bracket clamped at zero.
      const double a = std::max(3 - q, 0.0), b = std::max(2 - q, 0.0), c = std::max(1 - q, 0.0);
      const double a2 = a * a, b2 = b * b, c2 = c * c;
      const double w = a2 * a2 * a - 6 * (b2 * b2 * b) + 15 * (c2 * c2 * c);
      sum += r2 < rc2 ? w : 0.0;
    }
    p.d[i] = w0 + sigma * sum;
  }
}

void compute_pressure(Particles& p, double mass, const EquationOfState& eos, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) p.p[i] = eos.pressure(mass * p.d[i]);
}

}  // namespace magchain::sph
