// Analytical theory of a straight chain of superparamagnetic beads in a rotating field
// (Vazquez-Quesada, Franke & Ellero, Phys. Fluids 29, 032006 (2017), Sec. II and IV B).
//
// Everything here is unit-agnostic: the formulas are dimensionally consistent, so they can be
// fed either the simulation's dimensionless values (a = 1, F0 = 1.63, eta = 0.2, ...) or SI
// values (F0 [N], eta [Pa s], a [m]; frequencies then come out in rad/s). Distances between
// bead centres enter as dbar = d / a (> 2 for a gap, == 2 for touching beads).
//
// Invalid arguments (N < 2, non-positive F0, eta or a, overlapping beads, dbar <= 2 where the
// lubrication logarithm ln(1/(dbar - 2)) is undefined, ...) throw std::invalid_argument.
#pragma once
#include "engine/repulsion.hpp"

#include <vector>

namespace magchain::theory {

// ---------------------------------------------------------------------------------------------
// Chain geometry and friction
// ---------------------------------------------------------------------------------------------

// Sum over the beads of R_alpha^2 about the chain centre for N beads at spacing d:
// N (N^2 - 1) d^2 / 12 (used below Eq. 20 and in Eqs. 16 and 25).
double sum_R2(int N, double d);

// Dimensionless bracket of Eq. 25: 0.5 N (N^2 - 1) dbar^2 + 8 N [+ dbar^2 (N - 1) ln(1/(dbar-2))],
// the lubrication term only if with_lubrication (then dbar > 2 is required; otherwise
// dbar >= 2; the logarithm counts as zero beyond dbar = 3, where it would turn negative).
// Without lubrication it equals 2 / a^2 times the bracket of Eq. 16.
double friction_bracket_eq25(int N, double dbar, bool with_lubrication);

// Rotational friction coefficient C of the chain (torque = -C omega').
// with_lubrication: Eq. 25,
//   C = pi eta a^3 (0.5 N (N^2-1) dbar^2 + 8N + dbar^2 (N-1) ln(1/(dbar-2))).
// without: the bracket of Eq. 16,
//   C = 2 pi eta a^3 (3 sum R^2 / a^2 + 4 N), sum R^2 = N (N^2-1) d^2 / 12.
double chain_friction_eq25(int N, double eta, double a, double dbar, bool with_lubrication);

// Moment of inertia of a straight chain of N beads of mass m_bead and radius a at spacing
// d = dbar a about the axis through its centre normal to the chain (the I of Eqs. 17, 18, 24):
// m_bead (N (N^2 - 1) d^2 / 12 + 0.4 a^2 N).
double chain_moment_of_inertia(int N, double a, double dbar, double bead_mass);

// Magnitude of the aligning magnetic torque of the two end beads, Eqs. 8-13:
// |tau^B| = L F0 / dbar^4 sin(2 lag), L = (N - 1) d (Eq. 9), lag = field angle - chain angle.
double magnetic_torque_eq12(int N, double F0, double a, double dbar, double lag);

// ---------------------------------------------------------------------------------------------
// Critical frequencies, F0 form
// ---------------------------------------------------------------------------------------------

// Eq. 21 (0th-order drag): F0 / (2 pi eta a^2) ((N-1)/N) dbar^-3 (0.25 (N^2-1) dbar^2 + 4)^-1.
// dbar >= 2 (dbar == 2 is the touching-bead case of Eq. 36).
double omega_c_eq21(int N, double F0, double eta, double a, double dbar);

// Eq. 26: omega_c = (N - 1) F0 a^4 / (d^3 C) for any friction coefficient C (e.g. Eq. 25).
double omega_c_eq26(int N, double F0, double a, double dbar, double C);

// Eq. 27 (high-order lubrication):
// F0 / (pi eta a^2) (N-1) / dbar^3 (0.5 N (N^2-1) dbar^2 + 8N + dbar^2 (N-1) ln(1/(dbar-2)))^-1.
// with_lubrication = false drops the ln term (which must then reduce to Eq. 21); dbar > 2 is
// required only when the ln term is kept. Beyond dbar = 3 the ln term is zero (see Eq. 25).
double omega_c_eq27(int N, double F0, double eta, double a, double dbar,
                    bool with_lubrication = true);

// ---------------------------------------------------------------------------------------------
// Critical frequencies, magnetization form; x = mu0 M^2 / eta (units 1/time)
// ---------------------------------------------------------------------------------------------

// Link between the two forms (Sec. IV B): F0 = (4 pi / 3) mu0 M^2 a^2.
double mu0M2_from_F0(double F0, double a);
double F0_from_mu0M2(double mu0M2, double a);

// Eq. 33 (Franke et al.): x / (9 N^2).
double omega_c_eq33(int N, double mu0M2_over_eta);
// Eq. 34 (Gao et al.): x (N - 1) (ln(N/2) + 2.4/N) / (16 N^3).
double omega_c_eq34(int N, double mu0M2_over_eta);
// Eq. 35 (Petousis et al.): x (N - 1) ln(N/2) / (16 N^3). Natural log; zero at N = 2.
double omega_c_eq35(int N, double mu0M2_over_eta);
// Eq. 36 (Eq. 21 for touching beads, dbar = 2): x (N - 1) / (12 N (N^2 + 3)).
double omega_c_eq36(int N, double mu0M2_over_eta);
// Eq. 37 (Eq. 27 in M form): (4/3) x (N - 1) / dbar^3 (same bracket as Eq. 27)^-1.
double omega_c_eq37(int N, double mu0M2_over_eta, double dbar, bool with_lubrication = true);

struct CriticalFrequencies {
  int N;
  double eq21, eq27, eq33, eq34, eq35, eq36, eq37;
};

// All of the above for one chain; eq33..eq37 use mu0 M^2 / eta = mu0M2_from_F0(F0, a) / eta.
// eq21, eq27 and eq37 use dbar (> 2); eq36 is by definition the touching case dbar = 2.
CriticalFrequencies all_critical_frequencies(int N, double F0, double eta, double a, double dbar);

// ---------------------------------------------------------------------------------------------
// Short-range repulsion and the equilibrium gap of a chain
// ---------------------------------------------------------------------------------------------

// Eq. 32 and its cut-off/shift live in engine/repulsion.hpp (one definition for the
// engine and the theory).
using magchain::repulsion_force;
using magchain::RepulsionLaw;

// Attraction between two aligned beads at centre distance R (Eq. 6 at theta = 0):
// magnitude |F0 / Rbar^4 (1 - 3)| = 2 F0 / (R/a)^4.
double aligned_pair_attraction(double R, double F0, double a);

// Surface gap s > 0 where rep.force(s) balances aligned_pair_attraction(2a + s) (Eqs. 6, 32):
// the first crossing from repulsion- to attraction-dominated as s grows, which is the stable
// equilibrium. Bracketed by a geometric scan of (0, cutoff) and refined by bisection to
// ~1e-15 relative. Throws std::invalid_argument if there is no root below the cut-off.
double equilibrium_gap(double F0, double a, const RepulsionLaw& rep);

// ---------------------------------------------------------------------------------------------
// Steady phase lag and the straight-chain rotation ODE
// ---------------------------------------------------------------------------------------------

// Eq. 20: steady lag phi0 = 0.5 asin(omega / omega_c) for |omega| <= omega_c; quiet NaN above
// (no steady state). omega_c > 0.
double steady_phase_lag(double omega, double omega_c);

struct ChainOdeParams {
  int N = 0;
  double F0 = 0.0;
  double eta = 0.0;
  double a = 0.0;
  double dbar = 0.0;
  double omega = 0.0;       // field angular velocity
  double phase = 0.0;       // field angle at t = 0 (psi = omega t + phase)
  bool lubrication = true;  // C from Eq. 25 with (true) or without (Eq. 16) the ln term
  double bead_mass = 0.0;   // 0 = overdamped
};

struct ChainOdeSample {
  double t, psi, chi, chi_dot, lag;  // lag = psi - chi (not wrapped)
};

// Eq. 18 / Eq. 24 for a straight chain: I chi'' = (L F0 / dbar^4) sin(2 (psi - chi)) - C chi',
// I from chain_moment_of_inertia, C from chain_friction_eq25; with bead_mass == 0,
// chi' = (L F0 / dbar^4) sin(2 (psi - chi)) / C. Classical RK4 from chi = phase, chi' = 0.
// The step is t_end / ceil(t_end / dt) (dt rounded down to divide t_end). Samples are taken at
// t = 0, every sample_every steps, and at t_end. With inertia, a step beyond the RK4 stability
// limit of the friction term (dt C / I > 2.78) throws.
std::vector<ChainOdeSample> integrate_chain_ode(const ChainOdeParams& p, double t_end, double dt,
                                                int sample_every);

}  // namespace magchain::theory
