// Tests of the analytical chain theory (engine/theory) and the unit conversion (engine/units)
// against identities between the paper's equations and independently computed values
// (Vazquez-Quesada, Franke & Ellero, Phys. Fluids 29, 032006 (2017)).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/lubrication.hpp"
#include "engine/magnetic_dipole.hpp"
#include "engine/theory.hpp"
#include "engine/units.hpp"

namespace th = magchain::theory;
namespace un = magchain::units;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Relative difference, safe for equal zeros.
double rel(double x, double ref) {
  if (x == ref) return 0.0;
  return std::fabs(x - ref) / std::fmax(std::fabs(x), std::fabs(ref));
}

// The paper's simulation parameters (Sec. IV).
constexpr double kF0 = 1.63;
constexpr double kEta = 0.2;

// Time at which a monotonically growing lag first reaches `level`, by linear interpolation.
double crossing_time(const std::vector<th::ChainOdeSample>& s, double level) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i - 1].lag < level && s[i].lag >= level) {
      const double w = (level - s[i - 1].lag) / (s[i].lag - s[i - 1].lag);
      return s[i - 1].t + w * (s[i].t - s[i - 1].t);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double paper_gap() { return th::equilibrium_gap(kF0, 1.0, th::RepulsionLaw{}); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Critical frequencies
// ---------------------------------------------------------------------------------------------

// Eq. 21 at d = 2a is Eq. 36 once F0 = (4 pi / 3) mu0 M^2 a^2 (Sec. IV B).
TEST(Theory, Eq21TouchingEqualsEq36) {
  for (int N = 2; N <= 20; ++N) {
    for (double F0 : {1.63, 0.37, 7.2e-11}) {
      for (double a : {1.0, 0.5e-6, 3.0}) {
        for (double eta : {0.2, 1e-3}) {
          const double mu0M2 = 3.0 * F0 / (4.0 * kPi * a * a);
          const double w21 = th::omega_c_eq21(N, F0, eta, a, 2.0);
          const double w36 = th::omega_c_eq36(N, mu0M2 / eta);
          EXPECT_LT(rel(w21, w36), 1e-13) << "N = " << N << " F0 = " << F0 << " a = " << a;
        }
      }
    }
  }
}

// Dropping the lubrication logarithm from Eq. 27 gives Eq. 21.
TEST(Theory, Eq27WithoutLubricationEqualsEq21) {
  for (int N = 2; N <= 20; ++N) {
    for (double dbar : {2.0, 2.00465, 2.1, 2.5, 3.0, 4.0}) {
      const double w21 = th::omega_c_eq21(N, kF0, kEta, 1.0, dbar);
      const double w27 = th::omega_c_eq27(N, kF0, kEta, 1.0, dbar, /*with_lubrication=*/false);
      EXPECT_LT(rel(w27, w21), 1e-13) << "N = " << N << " dbar = " << dbar;
      const double x = 3.0 * kF0 / (4.0 * kPi) / kEta;
      EXPECT_LT(rel(th::omega_c_eq37(N, x, dbar, false), w21), 1e-13);
    }
  }
}

// Eq. 27 (F0 form) equals Eq. 37 (M form) through F0 = (4 pi / 3) mu0 M^2 a^2.
TEST(Theory, Eq27EqualsEq37) {
  for (int N : {2, 3, 4, 7, 11, 30}) {
    for (double F0 : {1.63, 0.05, 7.2e-11}) {
      for (double a : {1.0, 0.5e-6, 2.5}) {
        for (double dbar : {2.00465, 2.024, 2.3}) {
          const double eta = 0.2;
          const double mu0M2 = 3.0 * F0 / (4.0 * kPi * a * a);
          EXPECT_LT(
              rel(th::omega_c_eq27(N, F0, eta, a, dbar), th::omega_c_eq37(N, mu0M2 / eta, dbar)),
              1e-13);
          EXPECT_LT(rel(th::F0_from_mu0M2(th::mu0M2_from_F0(F0, a), a), F0), 1e-15);
        }
      }
    }
  }
}

// Eq. 26, omega_c = (N - 1) F0 a^4 / (d^3 C), with C of Eq. 25 gives Eq. 27; with the
// Eq. 16 friction it gives Eq. 21.
TEST(Theory, Eq26IdentityWithEq25) {
  for (int N : {2, 4, 7, 11}) {
    for (double a : {1.0, 0.5e-6}) {
      for (double dbar : {2.00465, 2.2}) {
        const double eta = 0.2, F0 = 1.63;
        const double d = dbar * a;
        const double Club = th::chain_friction_eq25(N, eta, a, dbar, true);
        const double Cdrag = th::chain_friction_eq25(N, eta, a, dbar, false);
        const double a4 = a * a * a * a;
        EXPECT_LT(
            rel((N - 1) * F0 * a4 / (d * d * d * Club), th::omega_c_eq27(N, F0, eta, a, dbar)),
            1e-13);
        EXPECT_LT(
            rel((N - 1) * F0 * a4 / (d * d * d * Cdrag), th::omega_c_eq21(N, F0, eta, a, dbar)),
            1e-13);
        EXPECT_LT(
            rel(th::omega_c_eq26(N, F0, a, dbar, Club), th::omega_c_eq27(N, F0, eta, a, dbar)),
            1e-13);
      }
    }
  }
}

// First line of Eq. 25 summed bead by bead: C = 6 pi eta a sum R^2 + 8 pi eta a^3 N
// + pi eta a d^2 (N - 1) ln(a / (d - 2a)), beads at R_alpha = (alpha - (N - 1)/2) d.
TEST(Theory, FrictionFromBeadSums) {
  for (int N : {2, 3, 5, 8, 13}) {
    for (double a : {1.0, 0.5e-6}) {
      const double eta = 0.2, dbar = 2.01, d = dbar * a;
      double sR2 = 0.0;
      for (int k = 0; k < N; ++k) {
        const double R = (k - 0.5 * (N - 1)) * d;
        sR2 += R * R;
      }
      EXPECT_LT(rel(th::sum_R2(N, d), sR2), 1e-13);
      const double drag = 6.0 * kPi * eta * a * sR2 + 8.0 * kPi * eta * a * a * a * N;
      const double lub = kPi * eta * a * d * d * (N - 1) * std::log(a / (d - 2.0 * a));
      EXPECT_LT(rel(th::chain_friction_eq25(N, eta, a, dbar, false), drag), 1e-13);
      EXPECT_LT(rel(th::chain_friction_eq25(N, eta, a, dbar, true), drag + lub), 1e-13);
      const double m = 4.0 * kPi / 3.0;
      EXPECT_LT(rel(th::chain_moment_of_inertia(N, a, dbar, m), m * (sR2 + 0.4 * a * a * N)),
                1e-13);
    }
  }
}

namespace {

// Bead centres of a straight chain at spacing d along the angle chi in the x-z plane.
magchain::Vec3s straight_chain(int N, double d, double chi) {
  magchain::Vec3s x;
  for (int k = 0; k < N; ++k)
    x.push_back((k - 0.5 * (N - 1)) * d * magchain::Vec3(std::cos(chi), 0, std::sin(chi)));
  return x;
}

// Torque about the chain's centre turning it from x towards z (about -y) of forces f.
double turning_torque(const magchain::Vec3s& x, const magchain::Vec3s& f) {
  double t = 0;
  for (std::size_t k = 0; k < x.size(); ++k) t -= x[k].cross(f[k]).y();
  return t;
}

}  // namespace

// Eqs. 8-12 against the pair forces of Eq. 4 (engine/magnetic_dipole) summed bead by bead:
// the nearest-neighbour bonds of a straight chain turn it with L F0/dbar^4 sin(2 lag), and
// all pairs with sum_k (N - k)/k^3 / (N - 1) times that (pairs k spacings apart pull with
// 1/k^4 on a lever k times longer).
TEST(Theory, MagneticTorqueOfEq12IsTheTorqueOfTheBondForces) {
  const double a = 0.7, F0 = 1.3;
  for (int N : {2, 3, 7}) {
    for (double lag : {0.1, 0.5, -0.3}) {
      const double dbar = 2.0046613, chi = 0.4;
      const magchain::Vec3 m(std::cos(chi + lag), 0, std::sin(chi + lag));
      const auto x = straight_chain(N, dbar * a, chi);
      magchain::Vec3s bonds(x.size(), magchain::Vec3::Zero());
      for (int k = 0; k + 1 < N; ++k) {
        const magchain::Vec3 f = magchain::dipole_pair_force(x[k] - x[k + 1], m, F0, a);
        bonds[k] += f;
        bonds[k + 1] -= f;
      }
      const double eq12 = th::magnetic_torque_eq12(N, F0, a, dbar, lag);
      EXPECT_LT(rel(turning_torque(x, bonds), eq12), 1e-12) << N << " " << lag;
      magchain::Vec3s all(x.size(), magchain::Vec3::Zero());
      magchain::add_dipole_forces(x, m, F0, a, all);
      double pairs = 0;
      for (int k = 1; k < N; ++k) pairs += (N - k) / std::pow(k, 3);
      EXPECT_LT(rel(turning_torque(x, all), eq12 * pairs / (N - 1)), 1e-12) << N << " " << lag;
    }
  }
}

// Eq. 25's lubrication term against Eq. 31's tangential pair forces (engine/lubrication):
// a chain turning rigidly at Omega slides each pair of neighbours past each other at
// Omega d, and the N - 1 pair forces resist that with pi eta a d^2 (N - 1) ln(a/s) Omega
// (translational relative velocity only, as in Eqs. 22-23 and the authors' code).
TEST(Theory, LubricationTermOfEq25IsTheTorqueOfThePairForces) {
  const double eta = 0.3, a = 1.0, omega = 0.02;
  for (int N : {2, 4, 7}) {
    for (double dbar : {2.0046613, 2.05, 2.4}) {
      const double d = dbar * a;
      const auto x = straight_chain(N, d, 0.3);
      magchain::Vec3s v;
      for (const auto& p : x) v.push_back(magchain::Vec3(0, -omega, 0).cross(p));  // x towards z
      const magchain::LubricationLaw law{eta, 10.0, 1e-12, false};
      magchain::Vec3s f(x.size(), magchain::Vec3::Zero());
      for (int k = 0; k + 1 < N; ++k) {
        const magchain::Vec3 r = x[k] - x[k + 1];
        const auto res = law.resistance(r.norm() - 2 * a, a, a);
        const magchain::Vec3 fk = magchain::lubrication_pair_force(res, r.normalized(), v[k] - v[k + 1]);
        f[k] += fk;
        f[k + 1] -= fk;
      }
      const double lub = th::chain_friction_eq25(N, eta, a, dbar, true) -
                         th::chain_friction_eq25(N, eta, a, dbar, false);
      EXPECT_LT(rel(-turning_torque(x, f), lub * omega), 1e-11) << N << " " << dbar;
    }
  }
}

// Hand-computed values, mu0 M^2 / eta = 1, N = 7 (python3, math.log):
//   Eq. 33: 1 / (9 * 49)                                  = 0.0022675736961451248
//   Eq. 34: 6 (ln 3.5 + 2.4/7) / (16 * 343)               = 0.001744482629029713
//   Eq. 35: 6 ln 3.5 / (16 * 343)                         = 0.0013696388139526618
//   Eq. 36: 6 / (12 * 7 * 52) = 1 / 728                   = 0.0013736263736263737
TEST(Theory, HandValuesMForm) {
  EXPECT_NEAR(th::omega_c_eq33(7, 1.0), 0.0022675736961451248, 1e-17);
  EXPECT_NEAR(th::omega_c_eq34(7, 1.0), 0.001744482629029713, 1e-17);
  EXPECT_NEAR(th::omega_c_eq35(7, 1.0), 0.0013696388139526618, 1e-17);
  EXPECT_NEAR(th::omega_c_eq36(7, 1.0), 0.0013736263736263737, 1e-17);
  // Linear in mu0 M^2 / eta.
  EXPECT_NEAR(th::omega_c_eq33(7, 2.5), 2.5 * 0.0022675736961451248, 1e-16);
  // ln(N/2) = 0 at N = 2.
  EXPECT_EQ(th::omega_c_eq35(2, 1.0), 0.0);
}

// Hand-computed Eq. 27 and Eq. 21 with F0 = eta = a = 1, N = 4, dbar = 2 + e^-1 so that
// ln(1/(dbar - 2)) = 1:
//   bracket = 0.5*4*15*dbar^2 + 32 + 3 dbar^2 = 217.02615058143863
//   Eq. 27  = 3 / (pi dbar^3 bracket)                     = 0.0003314214050696474
//   Eq. 21  = (3/4) / (2 pi dbar^3 (3.75 dbar^2 + 4))     = 0.00035926624849011673
TEST(Theory, HandValuesFForm) {
  const double dbar = 2.0 + std::exp(-1.0);
  EXPECT_LT(rel(th::friction_bracket_eq25(4, dbar, true), 217.02615058143863), 1e-14);
  EXPECT_LT(rel(th::omega_c_eq27(4, 1.0, 1.0, 1.0, dbar), 0.0003314214050696474), 1e-14);
  EXPECT_LT(rel(th::omega_c_eq21(4, 1.0, 1.0, 1.0, dbar), 0.00035926624849011673), 1e-14);
  // Lubrication adds friction for gaps below a (ln > 0): Eq. 27 < Eq. 21.
  for (int N = 2; N <= 11; ++N) {
    EXPECT_LT(th::omega_c_eq27(N, kF0, kEta, 1.0, 2.00465),
              th::omega_c_eq21(N, kF0, kEta, 1.0, 2.00465));
  }
}

TEST(Theory, AllCriticalFrequencies) {
  const double a = 1.0, dbar = 2.00465;
  const double x = 3.0 * kF0 / (4.0 * kPi * a * a) / kEta;
  for (int N = 4; N <= 11; ++N) {
    const th::CriticalFrequencies c = th::all_critical_frequencies(N, kF0, kEta, a, dbar);
    EXPECT_EQ(c.N, N);
    EXPECT_EQ(c.eq21, th::omega_c_eq21(N, kF0, kEta, a, dbar));
    EXPECT_EQ(c.eq27, th::omega_c_eq27(N, kF0, kEta, a, dbar));
    EXPECT_LT(rel(c.eq33, x / (9.0 * N * N)), 1e-14);
    EXPECT_LT(rel(c.eq34, th::omega_c_eq34(N, x)), 1e-14);
    EXPECT_LT(rel(c.eq35, th::omega_c_eq35(N, x)), 1e-14);
    EXPECT_LT(rel(c.eq36, th::omega_c_eq36(N, x)), 1e-14);
    EXPECT_LT(rel(c.eq37, c.eq27), 1e-13);
  }
}

TEST(Theory, InvalidArgumentsThrow) {
  EXPECT_THROW(th::omega_c_eq21(1, kF0, kEta, 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, kF0, kEta, 1.0, 1.9), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, kF0, 0.0, 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, kF0, -0.2, 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, -1.0, kEta, 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, kF0, kEta, 0.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq21(4, kF0, std::nan(""), 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq27(4, kF0, kEta, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq27(4, kF0, kEta, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq27(0, kF0, kEta, 1.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq37(4, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq37(4, 0.0, 2.1), std::invalid_argument);
  EXPECT_THROW(th::chain_friction_eq25(4, kEta, 1.0, 2.0, true), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq33(1, 1.0), std::invalid_argument);
  EXPECT_THROW(th::omega_c_eq34(4, -1.0), std::invalid_argument);
  EXPECT_THROW(th::all_critical_frequencies(4, kF0, kEta, 1.0, 2.0), std::invalid_argument);
  EXPECT_NO_THROW(th::omega_c_eq27(4, kF0, kEta, 1.0, 2.0, false));
  try {
    th::omega_c_eq27(4, kF0, kEta, 1.0, 2.0);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dbar"), std::string::npos) << e.what();
  }
}

// Beyond a gap of a the lubrication logarithm of Eq. 25 would turn negative and make the
// lubricated chain turn more easily than the drag-only one; it counts as zero there, so
// Eq. 27 equals Eq. 21 from dbar = 3 on (where the logarithm is exactly zero) and stays
// below it nearer contact.
TEST(Theory, Eq27MeetsEq21WhereTheLubricationGapEnds) {
  for (int N : {2, 4, 7}) {
    for (double dbar : {3.0, 3.5, 12.0, 200.0}) {
      const double eq21 = th::omega_c_eq21(N, kF0, kEta, 1.0, dbar);
      EXPECT_LT(rel(th::omega_c_eq27(N, kF0, kEta, 1.0, dbar), eq21), 1e-13) << N << " " << dbar;
      EXPECT_LT(rel(th::chain_friction_eq25(N, kEta, 1.0, dbar, true),
                    th::chain_friction_eq25(N, kEta, 1.0, dbar, false)), 1e-13);
    }
    EXPECT_LT(th::omega_c_eq27(N, kF0, kEta, 1.0, 2.9), th::omega_c_eq21(N, kF0, kEta, 1.0, 2.9));
  }
}

// ---------------------------------------------------------------------------------------------
// Repulsion and equilibrium gap
// ---------------------------------------------------------------------------------------------

TEST(Theory, RepulsionForm) {
  // Eq. 32 written literally at moderate tau s, where exp is accurate.
  for (double s : {0.0005, 0.001, 0.003, 0.01}) {
    const double tau = 1000.0;
    const double lit = 0.02115 * tau * std::exp(-tau * s) / (1.0 - std::exp(-tau * s));
    EXPECT_LT(rel(th::repulsion_force(s, 0.02115, 0.001), lit), 1e-12);
  }
  // Small-gap limit Frep / s.
  EXPECT_LT(rel(th::repulsion_force(1e-12, 0.02115, 0.001), 0.02115 / 1e-12), 1e-8);
  EXPECT_THROW(th::repulsion_force(0.0, 0.02115, 0.001), std::invalid_argument);
  EXPECT_THROW(th::repulsion_force(0.001, 0.02115, 0.0), std::invalid_argument);

  th::RepulsionLaw law;  // paper: F = 0.02115, range = 0.001, cut-off 40 ranges, unshifted
  EXPECT_EQ(law.force(0.04), 0.0);
  EXPECT_EQ(law.force(0.05), 0.0);
  EXPECT_EQ(law.force(0.002), th::repulsion_force(0.002, 0.02115, 0.001));
  th::RepulsionLaw shifted{0.02115, 0.01, 5.0, true};
  EXPECT_NEAR(shifted.force(0.05 * (1.0 - 1e-12)), 0.0, 1e-12);
  EXPECT_LT(rel(shifted.force(0.01), th::repulsion_force(0.01, 0.02115, 0.01) -
                                         th::repulsion_force(0.05, 0.02115, 0.01)),
            1e-14);
  EXPECT_LT(rel(th::aligned_pair_attraction(2.5, 1.63, 1.0), 2.0 * 1.63 / std::pow(2.5, 4)), 1e-15);
}

TEST(Theory, EquilibriumGapForceBalance) {
  const double a = 1.0;
  const th::RepulsionLaw law;
  const double s = th::equilibrium_gap(kF0, a, law);
  const double att = 2.0 * kF0 / std::pow((2.0 * a + s) / a, 4);
  EXPECT_LT(rel(law.force(s), att), 1e-10);
  // The paper's parameters give a gap of about 0.0047 a (Sec. III C: nearly hard spheres).
  EXPECT_GT(s, 0.0040);
  EXPECT_LT(s, 0.0050);
  // Stable: repulsion wins when compressed, attraction when stretched.
  EXPECT_GT(law.force(0.99 * s), 2.0 * kF0 / std::pow(2.0 + 0.99 * s, 4));
  EXPECT_LT(law.force(1.01 * s), 2.0 * kF0 / std::pow(2.0 + 1.01 * s, 4));

  // Stronger magnetic attraction -> smaller gap.
  double prev = s;
  for (double F0 : {2.0, 4.0, 10.0, 100.0}) {
    const double s2 = th::equilibrium_gap(F0, a, law);
    EXPECT_LT(s2, prev) << "F0 = " << F0;
    EXPECT_LT(rel(law.force(s2), 2.0 * F0 / std::pow(2.0 + s2, 4)), 1e-10);
    prev = s2;
  }
  // Physical units: gap scales with a when range and forces are scaled consistently.
  const double aphys = 0.5e-6;
  const th::RepulsionLaw lawp{0.02115, 0.001 * aphys, 40.0, false};
  const double sp = th::equilibrium_gap(kF0, aphys, lawp);
  EXPECT_LT(rel(lawp.force(sp), 2.0 * kF0 / std::pow((2.0 * aphys + sp) / aphys, 4)), 1e-10);

  // Shifted law of the authors' code (range 0.01 a, shifted to vanish at 5 ranges).
  const th::RepulsionLaw code{0.02115, 0.01, 5.0, true};
  const double sc = th::equilibrium_gap(kF0, a, code);
  EXPECT_LT(rel(code.force(sc), 2.0 * kF0 / std::pow(2.0 + sc, 4)), 1e-10);
  EXPECT_GT(sc, 0.02);
  EXPECT_LT(sc, 0.03);
}

TEST(Theory, EquilibriumGapNoRootThrows) {
  // Cut-off at 2 ranges = 0.002 a, below the 0.0047 a equilibrium: no root, must throw.
  const th::RepulsionLaw short_cut{0.02115, 0.001, 2.0, false};
  EXPECT_THROW(th::equilibrium_gap(kF0, 1.0, short_cut), std::invalid_argument);
  const th::RepulsionLaw no_force{0.0, 0.001, 40.0, false};
  EXPECT_THROW(th::equilibrium_gap(kF0, 1.0, no_force), std::invalid_argument);
  EXPECT_THROW(th::equilibrium_gap(0.0, 1.0, th::RepulsionLaw{}), std::invalid_argument);
  // A shifted law is continuous at its cut-off, so a root always exists below it.
  const th::RepulsionLaw short_shifted{0.02115, 0.001, 2.0, true};
  const double s = th::equilibrium_gap(kF0, 1.0, short_shifted);
  EXPECT_LT(s, 0.002);
  EXPECT_LT(rel(short_shifted.force(s), 2.0 * kF0 / std::pow(2.0 + s, 4)), 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Steady phase lag and the chain ODE
// ---------------------------------------------------------------------------------------------

TEST(Theory, SteadyPhaseLag) {
  const double wc = 0.0123;
  for (double r : {0.0, 0.1, 0.5, 0.9, 0.999, 1.0}) {
    const double phi = th::steady_phase_lag(r * wc, wc);
    EXPECT_NEAR(std::sin(2.0 * phi), r, 1e-15);
    EXPECT_GE(phi, 0.0);
    EXPECT_LE(phi, kPi / 4.0 + 1e-15);
  }
  EXPECT_NEAR(th::steady_phase_lag(wc, wc), kPi / 4.0, 1e-15);
  EXPECT_TRUE(std::isnan(th::steady_phase_lag(1.0001 * wc, wc)));
  EXPECT_TRUE(std::isnan(th::steady_phase_lag(3.0 * wc, wc)));
  EXPECT_THROW(th::steady_phase_lag(0.1, 0.0), std::invalid_argument);
}

namespace {

th::ChainOdeParams paper_chain(double omega_over_wc, double bead_mass, double* wc_out) {
  th::ChainOdeParams p;
  p.N = 7;
  p.F0 = kF0;
  p.eta = kEta;
  p.a = 1.0;
  p.dbar = 2.0 + paper_gap();
  p.lubrication = true;
  p.bead_mass = bead_mass;
  p.phase = 0.3;
  const double wc = th::omega_c_eq27(p.N, p.F0, p.eta, p.a, p.dbar);
  p.omega = omega_over_wc * wc;
  if (wc_out) *wc_out = wc;
  return p;
}

}  // namespace

TEST(Theory, ChainOdeSteadyLagOverdamped) {
  for (double r : {0.3, 0.7, 0.95}) {
    double wc = 0.0;
    const th::ChainOdeParams p = paper_chain(r, 0.0, &wc);
    const auto s = th::integrate_chain_ode(p, 40.0 / wc, 0.02 / wc, 100);
    ASSERT_FALSE(s.empty());
    EXPECT_EQ(s.front().t, 0.0);
    EXPECT_EQ(s.front().chi, p.phase);
    EXPECT_EQ(s.front().lag, 0.0);
    EXPECT_LT(rel(s.back().t, 40.0 / wc), 1e-14);
    const double expected = th::steady_phase_lag(p.omega, wc);
    EXPECT_NEAR(s.back().lag, expected, 1e-6) << "omega/omega_c = " << r;
    EXPECT_NEAR(std::sin(2.0 * s.back().lag), r, 2e-6);
    EXPECT_LT(rel(s.back().chi_dot, p.omega), 1e-6);
  }
}

TEST(Theory, ChainOdeSteadyLagWithInertia) {
  // Neutrally buoyant beads of the paper (rho0 = 1): m = 4 pi / 3; I / C ~ 1 << 1 / omega_c.
  const double m = 4.0 * kPi / 3.0;
  for (double r : {0.5, 0.9}) {
    double wc = 0.0;
    const th::ChainOdeParams p = paper_chain(r, m, &wc);
    const auto s = th::integrate_chain_ode(p, 40.0 / wc, 0.25, 1000);
    const double expected = th::steady_phase_lag(p.omega, wc);
    EXPECT_NEAR(s.back().lag, expected, 1e-6) << "omega/omega_c = " << r;
    EXPECT_LT(rel(s.back().chi_dot, p.omega), 1e-6);
  }
  // A step beyond the RK4 stability limit of the inertial relaxation is refused.
  double wc = 0.0;
  const th::ChainOdeParams p = paper_chain(0.5, m, &wc);
  EXPECT_THROW(th::integrate_chain_ode(p, 100.0, 10.0, 1), std::invalid_argument);
}

// Above omega_c the lag phi obeys phi' = omega - omega_c sin(2 phi) (Adler): it slips by pi
// every T = pi / sqrt(omega^2 - omega_c^2).
TEST(Theory, ChainOdeSlipPeriodAdler) {
  for (double r : {1.2, 2.0, 3.2}) {
    double wc = 0.0;
    const th::ChainOdeParams p = paper_chain(r, 0.0, &wc);
    const double T = kPi / std::sqrt(p.omega * p.omega - wc * wc);
    const auto s = th::integrate_chain_ode(p, 4.5 * T, T / 4000.0, 1);
    for (std::size_t i = 1; i < s.size(); ++i) ASSERT_GT(s[i].lag, s[i - 1].lag);
    EXPECT_GT(s.back().lag, 4.0 * kPi);  // grows without bound
    const double level0 = kPi / 4.0;
    for (int k = 0; k < 3; ++k) {
      const double t0 = crossing_time(s, level0 + k * kPi);
      const double t1 = crossing_time(s, level0 + (k + 1) * kPi);
      ASSERT_FALSE(std::isnan(t0));
      ASSERT_FALSE(std::isnan(t1));
      EXPECT_LT(rel(t1 - t0, T), 1e-3) << "omega/omega_c = " << r << " slip " << k;
    }
    EXPECT_TRUE(std::isnan(th::steady_phase_lag(p.omega, wc)));
  }
}

// Classical RK4: halving dt divides the global error by ~16.
TEST(Theory, ChainOdeRk4Convergence) {
  double wc = 0.0;
  {
    const th::ChainOdeParams p = paper_chain(2.0, 0.0, &wc);
    const double t_end = 3.0 / wc;
    auto end_chi = [&](double dt) {
      return th::integrate_chain_ode(p, t_end, dt, 1000000).back().chi;
    };
    const double c1 = end_chi(0.1 / wc), c2 = end_chi(0.05 / wc), c3 = end_chi(0.025 / wc);
    const double ratio = std::fabs(c1 - c2) / std::fabs(c2 - c3);
    EXPECT_GT(ratio, 12.0);
    EXPECT_LT(ratio, 20.0);
    EXPECT_LT(std::fabs(c2 - c3), 1e-3);
  }
  {
    // With inertia. Heavy beads (m = 100, I / C ~ 21) so that the inertial transient and the
    // slip dynamics both carry a truncation error well above round-off at these steps.
    const th::ChainOdeParams p = paper_chain(2.0, 100.0, &wc);
    const double t_end = 3.0 / wc;
    auto end_chi = [&](double dt) {
      return th::integrate_chain_ode(p, t_end, dt, 1000000).back().chi;
    };
    const double c1 = end_chi(1.6), c2 = end_chi(0.8), c3 = end_chi(0.4);
    const double ratio = std::fabs(c1 - c2) / std::fabs(c2 - c3);
    EXPECT_GT(ratio, 12.0);
    EXPECT_LT(ratio, 20.0);
  }
}

TEST(Theory, ChainOdeSampling) {
  double wc = 0.0;
  const th::ChainOdeParams p = paper_chain(0.5, 0.0, &wc);
  // dt = 0.3 does not divide 10: steps = ceil(10 / 0.3) = 34, h = 10 / 34.
  const auto s = th::integrate_chain_ode(p, 10.0, 0.3, 10);
  ASSERT_EQ(s.size(), 5u);  // steps 0, 10, 20, 30, 34
  EXPECT_NEAR(s[1].t, 100.0 / 34.0, 1e-13);
  EXPECT_NEAR(s.back().t, 10.0, 1e-13);
  for (const auto& x : s) {
    EXPECT_NEAR(x.psi, p.omega * x.t + p.phase, 1e-15);
    EXPECT_NEAR(x.lag, x.psi - x.chi, 1e-15);
  }
  EXPECT_THROW(th::integrate_chain_ode(p, 10.0, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(th::integrate_chain_ode(p, 10.0, 0.1, 0), std::invalid_argument);
  th::ChainOdeParams bad = p;
  bad.N = 1;
  EXPECT_THROW(th::integrate_chain_ode(bad, 10.0, 0.1, 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Units
// ---------------------------------------------------------------------------------------------

// Sec. V: B0 = 15 mT, a = 0.5 um, chi = 1.4 (chi_p = 1.4 / (1 + 1.4/3) = 21/22), f = 0.65.
// With mu0 = 4e-7 pi, 4 pi / (3 mu0) = 1 / 3e-7, so
//   F0 = (0.5e-6 * 0.65 * (21/22) * 0.015)^2 / 3e-7 = 7.2180720557851231e-11 N (python3).
TEST(Units, SecVForceScale) {
  const un::Physical p{0.015, 0.5e-6, 1.4, 0.65, 1e-3};
  EXPECT_NEAR(un::effective_susceptibility(1.4), 21.0 / 22.0, 1e-15);
  EXPECT_LT(rel(un::magnetic_force_scale(p), 7.2180720557851231e-11), 1e-13);
  const un::Conversion c = un::convert(p, kF0, kEta);
  EXPECT_LT(rel(c.F0_N, 7.2180720557851231e-11), 1e-13);
  // m0 = (4 pi a^3 f / 3) chi_p B0 / mu0 = a^3 f chi_p B0 / 3e-7 (same mu0 identity).
  const double m0 = 0.125e-18 * 0.65 * (21.0 / 22.0) * 0.015 / 3e-7;
  EXPECT_LT(rel(c.m0, m0), 1e-13);
  // F0 = 3 mu0 m0^2 / (4 pi a^4) (below Eq. 4).
  EXPECT_LT(rel(c.F0_N, 3.0 * un::kMu0 * m0 * m0 / (4.0 * kPi * std::pow(0.5e-6, 4))), 1e-13);
}

// Sec. IV B: F0 = (4 pi / 3) mu0 M^2 a^2 holds with M = m0 / (bead volume 4 pi a^3 / 3).
TEST(Units, MagnetizationRelation) {
  for (double f : {0.65, 1.0, 0.2}) {
    for (double a : {0.5e-6, 1.4e-6}) {
      const un::Physical p{0.015, a, 1.4, f, 1e-3};
      const un::Conversion c = un::convert(p, kF0, kEta);
      EXPECT_LT(rel(c.M, c.m0 / (4.0 * kPi * a * a * a / 3.0)), 1e-14);
      EXPECT_LT(rel(4.0 * kPi / 3.0 * un::kMu0 * c.M * c.M * a * a, c.F0_N), 1e-13);
      EXPECT_LT(rel(th::F0_from_mu0M2(un::kMu0 * c.M * c.M, a), c.F0_N), 1e-13);
      // M = f chi_p B0 / mu0.
      EXPECT_LT(rel(c.M, f * (21.0 / 22.0) * 0.015 / un::kMu0), 1e-13);
    }
  }
}

// A critical frequency computed in simulation units and converted equals the same formula
// evaluated directly with SI inputs.
TEST(Units, TwoRoutesToRadPerSecond) {
  const un::Physical p{0.015, 0.5e-6, 1.4, 0.65, 1e-3};
  const un::Conversion c = un::convert(p, kF0, kEta);
  EXPECT_LT(rel(c.time_unit_s, (kF0 / kEta) * (1e-3 * 0.25e-12 / 7.2180720557851231e-11)), 1e-13);
  const double dbar = 2.00465;
  for (int N = 2; N <= 15; ++N) {
    const double w27 = un::to_rad_per_s(th::omega_c_eq27(N, kF0, kEta, 1.0, dbar), c);
    EXPECT_LT(rel(w27, th::omega_c_eq27(N, c.F0_N, p.eta_Pa_s, p.a_m, dbar)), 1e-12);
    const double w21 = un::to_rad_per_s(th::omega_c_eq21(N, kF0, kEta, 1.0, dbar), c);
    EXPECT_LT(rel(w21, th::omega_c_eq21(N, c.F0_N, p.eta_Pa_s, p.a_m, dbar)), 1e-12);
    // M form with SI mu0 M^2 / eta.
    const double x_si = un::kMu0 * c.M * c.M / p.eta_Pa_s;
    const double x_dl = th::mu0M2_from_F0(kF0, 1.0) / kEta;
    EXPECT_LT(rel(un::to_rad_per_s(th::omega_c_eq33(N, x_dl), c), th::omega_c_eq33(N, x_si)),
              1e-12);
    EXPECT_LT(rel(un::to_hz(th::omega_c_eq33(N, x_dl), c), th::omega_c_eq33(N, x_si) / (2.0 * kPi)),
              1e-12);
  }
  EXPECT_LT(rel(un::to_seconds(2.0, c), 2.0 * c.time_unit_s), 1e-15);
}

TEST(Units, InvalidInputsThrow) {
  EXPECT_THROW(un::convert(un::Physical{0.0, 0.5e-6, 1.4, 0.65, 1e-3}, kF0, kEta),
               std::invalid_argument);
  EXPECT_THROW(un::convert(un::Physical{0.015, -1.0, 1.4, 0.65, 1e-3}, kF0, kEta),
               std::invalid_argument);
  EXPECT_THROW(un::convert(un::Physical{0.015, 0.5e-6, 1.4, 1.5, 1e-3}, kF0, kEta),
               std::invalid_argument);
  EXPECT_THROW(un::convert(un::Physical{0.015, 0.5e-6, 1.4, 0.65, 0.0}, kF0, kEta),
               std::invalid_argument);
  EXPECT_THROW(un::convert(un::Physical{}, 0.0, kEta), std::invalid_argument);
  EXPECT_THROW(un::convert(un::Physical{}, kF0, -1.0), std::invalid_argument);
}
