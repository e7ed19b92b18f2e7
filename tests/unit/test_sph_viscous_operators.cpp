// fluid.viscous_operator (engine/sph/forces_eq28.hpp, docs/viscous-operators.md): the
// three viscous terms against an independent lattice sum of their shear response (axis
// and face-diagonal shear waves), the Kolmogorov flow and the Taylor-Green decay against
// their analytic solutions as dx falls, and the conservation of linear momentum (all
// three) and angular momentum (the central Eq. 28; the other two, whose v_ij term is not
// central, are measured).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/models/sph_model.hpp"
#include "engine/sph/density_eos.hpp"
#include "engine/sph/forces_eq28.hpp"
#include "tests/support/sph_checks.hpp"
#include "tests/support/sph_scenes.hpp"

using namespace magchain;
using namespace magchain::sph;

namespace {

struct Op {
  const char* name;
  ViscousOperator op;
  double axis, diagonal;  // long-wave shear response / (nu k^2), h = dx (the figures)
};
constexpr Op kOps[] = {{"paper", ViscousOperator::Paper, 0.8822, 1.1792},
                       {"espanol_revenga", ViscousOperator::EspanolRevenga, 0.9812, 1.0307},
                       {"morris", ViscousOperator::Morris, 0.9954, 0.9954}};

// Oracle: the shear response of operator (A, B) (units of eta) on the simple cubic lattice
// of spacing dx, h = dx, for the shear wave u = uhat sin(k . r), k normal to uhat
// (Morris's B term with its regulariser r^2/(r^2 + 0.01 h^2)): each pair +-r gives
// v_ij . uhat = sin(k . r_i) (1 - cos(k . r)), so with m = dx^3 and 1/d^2 = dx^6,
//   c = -2 dx^3 sum_r W'(r)/r (A (e . uhat)^2 + B) (1 - cos(k . r)) / |k|^2.
double lattice_response(ViscousOperator op, double dx, const Vec3& k, const Vec3& uhat) {
  const ViscousCoefficients vc = viscous_coefficients(op, 1.0);
  const QuinticKernel w(dx);
  double c = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int l = -3; l <= 3; ++l) {
        const Vec3 r = dx * Vec3(i, j, l);
        const double rn = r.norm();
        if (rn == 0 || rn >= w.rcut) continue;
        const double eu = r.dot(uhat) / rn;
        const double reg = rn * rn / (rn * rn + vc.regulariser * dx * dx);  // h = dx
        c += -2 * dx * dx * dx * w.dw(rn) / rn * (vc.central * eu * eu + vc.velocity * reg) *
             (1 - std::cos(k.dot(r))) / k.squaredNorm();
      }
  return c;
}

// The model's force pass on the lattice of a box L (dx = 1/3, h = dx) with
// u = uhat sin(k . r), fitted as a . uhat = -c nu k^2 u . uhat.
double model_response(ViscousOperator op, const Vec3& k, const Vec3& uhat, const Vec3& L) {
  const double dx = 1.0 / 3.0, eta = 0.2;
  const PeriodicBox box(L);
  int m[3];
  for (int a = 0; a < 3; ++a) m[a] = static_cast<int>(std::lround(L[a] / dx));
  Particles q;
  q.resize(static_cast<std::size_t>(m[0]) * m[1] * m[2]);
  std::size_t n = 0;
  for (int a = 0; a < m[0]; ++a)
    for (int b = 0; b < m[1]; ++b)
      for (int c = 0; c < m[2]; ++c, ++n) {
        const Vec3 r = dx * Vec3(a + 0.5, b + 0.5, c + 0.5);
        const Vec3 v = 1e-3 * std::sin(k.dot(r)) * uhat;
        q.x[n] = r.x();
        q.y[n] = r.y();
        q.z[n] = r.z();
        q.vx[n] = v.x();
        q.vy[n] = v.y();
        q.vz[n] = v.z();
        q.bead[n] = -1;
      }
  const QuinticKernel kernel(dx);
  NeighbourList nl(box, kernel.rcut, 0.0, 2);
  nl.build(q.x, q.y, q.z);
  compute_density(q, nl, box, kernel, 2);
  const double mass = dx * dx * dx;
  compute_pressure(q, mass, EquationOfState{1.0, 2.0, 7.0, 0.0}, 2);
  compute_accelerations(q, q.vx, q.vy, q.vz, nl, box, kernel, eta, mass, 2, nullptr, kSimdAuto, op);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double ua = Vec3(q.vx[i], q.vy[i], q.vz[i]).dot(uhat);
    num += Vec3(q.ax[i], q.ay[i], q.az[i]).dot(uhat) * ua;
    den += ua * ua;
  }
  return -num / den / (eta * k.squaredNorm());
}

}  // namespace

TEST(SphViscousOperators, ShearResponsesMatchTheLatticeSumAlongAnAxisAndAFaceDiagonal) {
  const double dx = 1.0 / 3.0, L = 12, kk = 2 * M_PI / L, s = std::sqrt(0.5);
  struct Wave {
    const char* name;
    Vec3 k, uhat, box;
  };
  // Axis: u along x varying along y. Face diagonal: u along (1, 1, 0) varying along
  // (1, -1, 0). Thin sides of 3 (the smallest box the cut-off allows).
  const Wave waves[] = {{"axis", Vec3(0, kk, 0), Vec3(1, 0, 0), Vec3(3, L, 3)},
                        {"face diagonal", Vec3(kk, -kk, 0), Vec3(s, s, 0), Vec3(L, L, 3)}};
  for (const Op& o : kOps) {
    // Long-wave limit of the oracle against the independent figures.
    const double tiny = 1e-4;
    EXPECT_NEAR(lattice_response(o.op, dx, Vec3(0, tiny, 0), Vec3(1, 0, 0)), o.axis, 1e-3)
        << o.name;
    EXPECT_NEAR(lattice_response(o.op, dx, Vec3(tiny, -tiny, 0), Vec3(s, s, 0)), o.diagonal, 1e-3)
        << o.name;
    // The model's pass against the oracle at the box's own wave numbers.
    for (const Wave& w : waves) {
      const double model = model_response(o.op, w.k, w.uhat, w.box);
      const double oracle = lattice_response(o.op, dx, w.k, w.uhat);
      std::printf("%-16s %-13s: shear response / nu k^2 = %.4f (model), %.4f (lattice sum)\n",
                  o.name, w.name, model, oracle);
      EXPECT_NEAR(model, oracle, 2e-3 * oracle) << o.name << ", " << w.name;
    }
  }
}

// Errors against the analytic solutions at dx = a/2 and a/3 (a = 1, one wavelength of
// 12 a): Morris's operator within 1 % at a/3, and no worse than at a/2; Espanol-Revenga's
// within 3 % at a/3 (its lattice deficit, 0.981). Eq. 28's errors at h = dx are the
// SphFlow tests' (test_sph.cpp); bench/sph_validation --viscous-operator prints the
// table of all three (docs/viscous-operators.md).
TEST(SphViscousOperators, MorrisMatchesKolmogorovAndTaylorGreenWithinOnePercentAtAThird) {
  for (const Op& o : kOps) {
    if (o.op == ViscousOperator::Paper) continue;
    const double k2 = test::kolmogorov_error(0.5, 1.0, 12, o.name),
                 k3 = test::kolmogorov_error(1.0 / 3.0, 1.0, 12, o.name);
    const double t2 = test::taylor_green_error(0.5, 1.0, 12, o.name),
                 t3 = test::taylor_green_error(1.0 / 3.0, 1.0, 12, o.name);
    std::printf(
        "%-16s Kolmogorov error dx = a/2: %+.3f%%, a/3: %+.3f%%; Taylor-Green a/2: "
        "%+.3f%%, a/3: %+.3f%%\n",
        o.name, 100 * k2, 100 * k3, 100 * t2, 100 * t3);
    if (o.op == ViscousOperator::Morris) {
      EXPECT_LT(std::abs(k3), 0.01);
      EXPECT_LT(std::abs(t3), 0.01);
      EXPECT_LE(std::abs(k3), std::abs(k2) + 1e-4);
      EXPECT_LE(std::abs(t3), std::abs(t2) + 1e-4);
    }
    if (o.op == ViscousOperator::EspanolRevenga) {
      EXPECT_LT(std::abs(k3), 0.03);
      EXPECT_LT(std::abs(t3), 0.03);
    }
  }
}

TEST(SphViscousOperators, LinearMomentumIsConservedAndAngularMomentumByTheCentralForm) {
  // A blob with random velocities far from the periodic faces, one force pass: the sums
  // of m a and of r x m a against the sums of their magnitudes.
  const PeriodicBox box(Vec3(12, 12, 12));
  const QuinticKernel kernel(1.0 / 3.0);
  const Particles base = test::random_blob(11);
  for (const Op& o : kOps) {
    Particles q = base;
    NeighbourList nl(box, kernel.rcut, 0.0);
    nl.build(q.x, q.y, q.z);
    compute_density(q, nl, box, kernel, 2);
    // No pressure: the viscous term alone.
    std::fill(q.p.begin(), q.p.end(), 0.0);
    compute_accelerations(q, q.vx, q.vy, q.vz, nl, box, kernel, 0.2, 1.0 / 27.0, 2, nullptr,
                          kSimdAuto, o.op);
    const test::MomentumSums m = test::momentum_sums(q);
    const Vec3 &f = m.force, &t = m.torque;
    const double fs = m.force_scale, ts = m.torque_scale;
    std::printf("%-16s |sum m a| / sum |m a| = %.2e, |sum r x m a| / sum |r x m a| = %.2e\n",
                o.name, f.norm() / fs, t.norm() / ts);
    EXPECT_GT(fs, 0);
    EXPECT_LT(f.norm(), 1e-13 * fs) << o.name;
    // Only Eq. 28 is central; the v_ij term of the other two turns the pair's line of
    // action, and the torque they leave is measured (printed, docs/viscous-operators.md).
    if (o.op == ViscousOperator::Paper)
      EXPECT_LT(t.norm(), 1e-13 * ts) << o.name;
    else
      EXPECT_GT(t.norm(), 1e-4 * ts) << o.name << ": the v_ij term is not central";
  }
}
