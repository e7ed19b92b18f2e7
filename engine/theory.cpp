// Analytical theory of a straight magnetic bead chain; see theory.hpp. Equation numbers refer
// to Vazquez-Quesada, Franke & Ellero, Phys. Fluids 29, 032006 (2017).
#include "engine/theory.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace magchain::theory {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("magchain::theory::" + where + ": " + what);
}

std::string str(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void check_N(const char* where, int N) {
  if (N < 2) fail(where, "a chain needs N >= 2 beads (got N = " + std::to_string(N) + ")");
}

// Requires v > 0 and finite (also rejects NaN).
void check_positive(const char* where, const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    fail(where, std::string(name) + " must be positive and finite (got " + str(v) + ")");
  }
}

// dbar >= 2 always (beads may touch but not overlap); dbar > 2 if the lubrication logarithm
// ln(1/(dbar - 2)) is needed.
void check_dbar(const char* where, double dbar, bool needs_gap) {
  if (!std::isfinite(dbar)) fail(where, "dbar = d/a must be finite (got " + str(dbar) + ")");
  if (needs_gap) {
    if (!(dbar > 2.0)) {
      fail(where, "dbar = d/a must be > 2 for the lubrication term ln(1/(dbar - 2)) (got " +
                      str(dbar) + ")");
    }
  } else if (!(dbar >= 2.0)) {
    fail(where, "dbar = d/a must be >= 2, beads cannot overlap (got " + str(dbar) + ")");
  }
}

}  // namespace

// Below Eq. 20: sum_alpha R_alpha^2 = N (N^2 - 1) d^2 / 12 about the chain centre.
double sum_R2(int N, double d) {
  check_N("sum_R2", N);
  const double n = N;
  return n * (n * n - 1.0) * d * d / 12.0;
}

// Eq. 25 bracket (2 / a^2 times Eq. 16's bracket without lubrication).
double friction_bracket_eq25(int N, double dbar, bool with_lubrication) {
  const char* where = "friction_bracket_eq25";
  check_N(where, N);
  check_dbar(where, dbar, with_lubrication);
  const double n = N;
  const double d2 = dbar * dbar;
  double b = 0.5 * n * (n * n - 1.0) * d2 + 8.0 * n;
  // The ln term is the neighbours' tangential lubrication (Eqs. 22-23, Eq. 31's g). Beyond
  // a gap of a (dbar > 3) the logarithm turns negative and would take friction away, while
  // the lubrication it stands for has gone (the engine's resistances are clamped at zero
  // there, engine/lubrication.hpp): it counts as zero, so Eq. 27 meets Eq. 21 at dbar = 3.
  if (with_lubrication) b += d2 * (n - 1.0) * std::max(0.0, std::log(1.0 / (dbar - 2.0)));
  return b;
}

// Eq. 25 (with lubrication) or Eq. 16 (without): rotational friction coefficient of the chain.
double chain_friction_eq25(int N, double eta, double a, double dbar, bool with_lubrication) {
  const char* where = "chain_friction_eq25";
  check_N(where, N);
  check_positive(where, "eta", eta);
  check_positive(where, "a", a);
  check_dbar(where, dbar, with_lubrication);
  const double a3 = a * a * a;
  if (with_lubrication) return kPi * eta * a3 * friction_bracket_eq25(N, dbar, true);
  // Eq. 16: 2 pi eta a (3 sum R^2 + 4 a^2 N) = 2 pi eta a^3 (3 sum R^2 / a^2 + 4 N).
  const double sR2_over_a2 = sum_R2(N, dbar);  // sum R^2 / a^2 with d/a = dbar
  return 2.0 * kPi * eta * a3 * (3.0 * sR2_over_a2 + 4.0 * static_cast<double>(N));
}

// Moment of inertia of the chain entering Eqs. 17, 18 and 24 (point masses on the axis plus
// each bead's own 0.4 m a^2).
double chain_moment_of_inertia(int N, double a, double dbar, double bead_mass) {
  const char* where = "chain_moment_of_inertia";
  check_N(where, N);
  check_positive(where, "a", a);
  check_dbar(where, dbar, false);
  if (!(bead_mass >= 0.0) || !std::isfinite(bead_mass)) {
    fail(where, "bead_mass must be >= 0 and finite (got " + str(bead_mass) + ")");
  }
  return bead_mass * (sum_R2(N, dbar * a) + 0.4 * a * a * static_cast<double>(N));
}

// Eqs. 8-13: |tau^B| = 2 L F0/dbar^4 cos(lag) sin(lag) = L F0/dbar^4 sin(2 lag), L = (N-1) d.
double magnetic_torque_eq12(int N, double F0, double a, double dbar, double lag) {
  const char* where = "magnetic_torque_eq12";
  check_N(where, N);
  check_positive(where, "a", a);
  check_dbar(where, dbar, false);
  const double L = static_cast<double>(N - 1) * dbar * a;  // Eq. 9
  const double d2 = dbar * dbar;
  return L * F0 / (d2 * d2) * std::sin(2.0 * lag);
}

// Eq. 21.
double omega_c_eq21(int N, double F0, double eta, double a, double dbar) {
  const char* where = "omega_c_eq21";
  check_N(where, N);
  check_positive(where, "F0", F0);
  check_positive(where, "eta", eta);
  check_positive(where, "a", a);
  check_dbar(where, dbar, false);
  const double n = N;
  const double d3 = dbar * dbar * dbar;
  return F0 / (2.0 * kPi * eta * a * a) * ((n - 1.0) / n) / d3 /
         (0.25 * (n * n - 1.0) * dbar * dbar + 4.0);
}

// Eq. 26.
double omega_c_eq26(int N, double F0, double a, double dbar, double C) {
  const char* where = "omega_c_eq26";
  check_N(where, N);
  check_positive(where, "F0", F0);
  check_positive(where, "a", a);
  check_positive(where, "C", C);
  check_dbar(where, dbar, false);
  const double d = dbar * a;
  const double a2 = a * a;
  return static_cast<double>(N - 1) * F0 * a2 * a2 / (d * d * d * C);
}

// Eq. 27.
double omega_c_eq27(int N, double F0, double eta, double a, double dbar, bool with_lubrication) {
  const char* where = "omega_c_eq27";
  check_N(where, N);
  check_positive(where, "F0", F0);
  check_positive(where, "eta", eta);
  check_positive(where, "a", a);
  check_dbar(where, dbar, with_lubrication);
  const double d3 = dbar * dbar * dbar;
  return F0 / (kPi * eta * a * a) * static_cast<double>(N - 1) / d3 /
         friction_bracket_eq25(N, dbar, with_lubrication);
}

// Sec. IV B: F0 = (4 pi / 3) mu0 M^2 a^2.
double mu0M2_from_F0(double F0, double a) {
  check_positive("mu0M2_from_F0", "a", a);
  return 3.0 * F0 / (4.0 * kPi * a * a);
}

// Sec. IV B: F0 = (4 pi / 3) mu0 M^2 a^2.
double F0_from_mu0M2(double mu0M2, double a) {
  check_positive("F0_from_mu0M2", "a", a);
  return 4.0 * kPi / 3.0 * mu0M2 * a * a;
}

// Eq. 33.
double omega_c_eq33(int N, double mu0M2_over_eta) {
  check_N("omega_c_eq33", N);
  check_positive("omega_c_eq33", "mu0 M^2 / eta", mu0M2_over_eta);
  const double n = N;
  return mu0M2_over_eta / (9.0 * n * n);
}

// Eq. 34.
double omega_c_eq34(int N, double mu0M2_over_eta) {
  check_N("omega_c_eq34", N);
  check_positive("omega_c_eq34", "mu0 M^2 / eta", mu0M2_over_eta);
  const double n = N;
  return mu0M2_over_eta / 16.0 * (n - 1.0) * (std::log(n / 2.0) + 2.4 / n) / (n * n * n);
}

// Eq. 35.
double omega_c_eq35(int N, double mu0M2_over_eta) {
  check_N("omega_c_eq35", N);
  check_positive("omega_c_eq35", "mu0 M^2 / eta", mu0M2_over_eta);
  const double n = N;
  return mu0M2_over_eta / 16.0 * (n - 1.0) * std::log(n / 2.0) / (n * n * n);
}

// Eq. 36.
double omega_c_eq36(int N, double mu0M2_over_eta) {
  check_N("omega_c_eq36", N);
  check_positive("omega_c_eq36", "mu0 M^2 / eta", mu0M2_over_eta);
  const double n = N;
  return mu0M2_over_eta / 12.0 * (n - 1.0) / (n * (n * n + 3.0));
}

// Eq. 37.
double omega_c_eq37(int N, double mu0M2_over_eta, double dbar, bool with_lubrication) {
  const char* where = "omega_c_eq37";
  check_N(where, N);
  check_positive(where, "mu0 M^2 / eta", mu0M2_over_eta);
  check_dbar(where, dbar, with_lubrication);
  const double d3 = dbar * dbar * dbar;
  return 4.0 / 3.0 * mu0M2_over_eta * static_cast<double>(N - 1) / d3 /
         friction_bracket_eq25(N, dbar, with_lubrication);
}

// Eqs. 21, 27, 33-37 for one chain.
CriticalFrequencies all_critical_frequencies(int N, double F0, double eta, double a, double dbar) {
  const char* where = "all_critical_frequencies";
  check_N(where, N);
  check_positive(where, "F0", F0);
  check_positive(where, "eta", eta);
  check_positive(where, "a", a);
  check_dbar(where, dbar, true);
  const double x = mu0M2_from_F0(F0, a) / eta;
  CriticalFrequencies c{};
  c.N = N;
  c.eq21 = omega_c_eq21(N, F0, eta, a, dbar);
  c.eq27 = omega_c_eq27(N, F0, eta, a, dbar);
  c.eq33 = omega_c_eq33(N, x);
  c.eq34 = omega_c_eq34(N, x);
  c.eq35 = omega_c_eq35(N, x);
  c.eq36 = omega_c_eq36(N, x);
  c.eq37 = omega_c_eq37(N, x, dbar);
  return c;
}

// Eq. 6 at theta = 0: F0 / Rbar^4 (1 - 3 cos^2 0) = -2 F0 / Rbar^4; returns the magnitude.
double aligned_pair_attraction(double R, double F0, double a) {
  check_positive("aligned_pair_attraction", "a", a);
  check_positive("aligned_pair_attraction", "R", R);
  const double r2 = (R / a) * (R / a);
  return 2.0 * F0 / (r2 * r2);
}

// Balance of Eq. 32 against Eq. 6 (theta = 0) along an aligned pair.
double equilibrium_gap(double F0, double a, const RepulsionLaw& rep) {
  const char* where = "equilibrium_gap";
  check_positive(where, "F0", F0);
  check_positive(where, "a", a);
  check_positive(where, "repulsion range", rep.range);
  if (!(rep.cutoff_ranges > 0.0)) {
    fail(where, "repulsion cutoff_ranges must be > 0 (got " + str(rep.cutoff_ranges) + ")");
  }
  if (!(rep.F > 0.0) || !std::isfinite(rep.F)) {
    fail(where, "repulsion strength F must be positive and finite (got " + str(rep.F) + ")");
  }
  const double sc = rep.cutoff();
  // g(s) = repulsion - attraction on (0, sc). For the unshifted law the formula is used up to
  // sc itself (the limit from below), so that a discontinuity at the cut-off is not mistaken
  // for a root.
  const double shift =
      (rep.shifted && std::isfinite(sc)) ? repulsion_force(sc, rep.F, rep.range) : 0.0;
  auto g = [&](double s) {
    return repulsion_force(s, rep.F, rep.range) - shift -
           aligned_pair_attraction(2.0 * a + s, F0, a);
  };
  // Scan geometrically from far inside the repulsive core (g ~ F/s > 0 there) outwards.
  const double growth = 1.05;
  double lo = 1e-12 * rep.range;
  if (!(g(lo) > 0.0)) {
    fail(where, "repulsion does not exceed the magnetic attraction even at s = " + str(lo) +
                    "; no equilibrium gap");
  }
  double hi = lo;
  bool bracketed = false;
  // Upper end of the scan: the cut-off, or (without one) where Eq. 32 has decayed to nothing.
  const double s_end = std::isfinite(sc) ? sc : 800.0 * rep.range + 10.0 * a;
  while (lo < s_end) {
    hi = std::fmin(lo * growth, s_end);
    if (g(hi) <= 0.0) {
      bracketed = true;
      break;
    }
    lo = hi;
  }
  if (!bracketed) {
    fail(where,
         "repulsion still exceeds the aligned-pair attraction at the cut-off s = " + str(sc) +
             " (cut-off too short for F0 = " + str(F0) + "); no equilibrium gap below the cut-off");
  }
  // Bisection on [lo, hi] with g(lo) > 0 >= g(hi).
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (g(mid) > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Eq. 20: sin(2 phi0) = omega / omega_c.
double steady_phase_lag(double omega, double omega_c) {
  check_positive("steady_phase_lag", "omega_c", omega_c);
  if (!std::isfinite(omega))
    fail("steady_phase_lag", "omega must be finite (got " + str(omega) + ")");
  const double r = omega / omega_c;
  if (std::fabs(r) > 1.0) return std::numeric_limits<double>::quiet_NaN();
  return 0.5 * std::asin(r);
}

// Eq. 18 (friction of Eq. 16) / Eq. 24 (friction of Eq. 25), straight chain, RK4.
std::vector<ChainOdeSample> integrate_chain_ode(const ChainOdeParams& p, double t_end, double dt,
                                                int sample_every) {
  const char* where = "integrate_chain_ode";
  check_N(where, p.N);
  check_positive(where, "F0", p.F0);
  check_positive(where, "eta", p.eta);
  check_positive(where, "a", p.a);
  check_dbar(where, p.dbar, p.lubrication);
  check_positive(where, "t_end", t_end);
  check_positive(where, "dt", dt);
  if (!std::isfinite(p.omega) || !std::isfinite(p.phase)) {
    fail(where, "omega and phase must be finite");
  }
  if (sample_every < 1) {
    fail(where, "sample_every must be >= 1 (got " + std::to_string(sample_every) + ")");
  }
  const double steps_real = std::ceil(t_end / dt * (1.0 - 1e-12));
  if (!(steps_real <= 1e10)) fail(where, "t_end / dt is too large (" + str(steps_real) + ")");
  const long long steps = std::max(1LL, static_cast<long long>(steps_real));
  const double h = t_end / static_cast<double>(steps);

  const double C = chain_friction_eq25(p.N, p.eta, p.a, p.dbar, p.lubrication);
  const double I = chain_moment_of_inertia(p.N, p.a, p.dbar, p.bead_mass);
  const double L = static_cast<double>(p.N - 1) * p.dbar * p.a;  // Eq. 9
  const double d2 = p.dbar * p.dbar;
  const double K = L * p.F0 / (d2 * d2);  // maximum torque, Eqs. 12-13
  const bool overdamped = (I == 0.0);
  // RK4 is stable for y' = -lambda y when lambda h < 2.785; here lambda = C / I.
  if (!overdamped && h * C / I > 2.78) {
    fail(where, "dt = " + str(h) + " exceeds the RK4 stability limit 2.78 I/C = " +
                    str(2.78 * I / C) + " of the inertial relaxation");
  }

  auto psi_at = [&](double t) { return p.omega * t + p.phase; };
  auto torque = [&](double t, double chi) { return K * std::sin(2.0 * (psi_at(t) - chi)); };

  std::vector<ChainOdeSample> out;
  out.reserve(static_cast<std::size_t>(steps / sample_every) + 2);
  double chi = p.phase;  // chain aligned with the field at t = 0
  double w = 0.0;        // chi' (inertial case; derived from chi in the overdamped case)
  auto record = [&](double t) {
    const double psi = psi_at(t);
    const double chi_dot = overdamped ? torque(t, chi) / C : w;
    out.push_back({t, psi, chi, chi_dot, psi - chi});
  };
  record(0.0);
  for (long long k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k - 1) * h;
    if (overdamped) {
      auto f = [&](double tt, double c) { return torque(tt, c) / C; };
      const double k1 = f(t, chi);
      const double k2 = f(t + 0.5 * h, chi + 0.5 * h * k1);
      const double k3 = f(t + 0.5 * h, chi + 0.5 * h * k2);
      const double k4 = f(t + h, chi + h * k3);
      chi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    } else {
      auto acc = [&](double tt, double c, double ww) { return (torque(tt, c) - C * ww) / I; };
      const double c1 = w, a1 = acc(t, chi, w);
      const double c2 = w + 0.5 * h * a1, a2 = acc(t + 0.5 * h, chi + 0.5 * h * c1, c2);
      const double c3 = w + 0.5 * h * a2, a3 = acc(t + 0.5 * h, chi + 0.5 * h * c2, c3);
      const double c4 = w + h * a3, a4 = acc(t + h, chi + h * c3, c4);
      chi += h / 6.0 * (c1 + 2.0 * c2 + 2.0 * c3 + c4);
      w += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    }
    if (k % sample_every == 0 || k == steps) record(static_cast<double>(k) * h);
  }
  return out;
}

}  // namespace magchain::theory
