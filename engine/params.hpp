// Parameters of a magchain run: plain structs with defaults. All quantities are
// dimensionless with the bead radius a as the length unit (paper Sec. IV), unless
// stated. The valid range, unit and meaning of every field live in one table,
// param_schema.cpp, which the scenario loader and `magchain keys` both read.
#pragma once
#include <string>
#include <vector>

#include "engine/vec.hpp"

namespace magchain {

struct BeadParams {
  int count = 7;                    // N, number of beads
  double radius = 1.0;              // a (length unit)
  double density = 1.0;             // bead mass density; 1 = neutrally buoyant in rho0 = 1
  std::string layout = "straight";  // "straight" (along the field at t = 0) or "positions"
  double gap = 0.0;  // initial surface gap of the straight chain; 0 = equilibrium gap
  Vec3s positions;   // used when layout = "positions"
};

struct FluidParams {
  // "stokes" (bead-level, free-draining), "rpy" (bead-level with hydrodynamic
  // interactions) or "sph" (paper Sec. III)
  std::string model = "stokes";
  // rpy: unbounded fluid ("free") or the periodic box box.lx x box.ly x box.lz
  // ("periodic": the Ewald-summed RPY mobility, bead pairs at their nearest image).
  std::string rpy_box = "free";
  std::string dynamics = "overdamped";  // "overdamped" or "inertial" (stokes; rpy: overdamped)
  double viscosity = 0.2;               // eta0
  double density = 1.0;                 // rho0
  // SPH (fluid.model = "sph"):
  double dx = 1.0 / 3.0;             // lattice spacing
  double h_over_dx = 1.0;            // kernel h / dx (paper: 1, cut-off 3h = 3 dx)
  double sound_speed = 2.0;          // cs = sqrt(gamma p0 / rho0)
  double gamma = 7.0;                // exponent of the equation of state
  double background_pressure = 0.0;  // pb
  double skin = 0.1;             // neighbour-list skin, in units of dx (docs/decisions/neighbour-skin.md)
  int reorder_every = 10;        // reorder particles every this many list rebuilds
  int threads = 0;               // OpenMP threads; 0 = all cores
  // SIMD instruction set of the pair passes: "auto" (the CPU's best), "scalar", "sse4",
  // "avx2", "avx512" (engine/sph/simd_target.hpp, docs/simd.md).
  std::string simd = "auto";
  // Viscous term of the pair forces: "paper" (Eq. 28), "espanol_revenga", "morris"
  // (engine/sph/forces_eq28.hpp, docs/viscous-operators.md).
  std::string viscous_operator = "paper";
  double dt_acoustic = 0.25;     // dt <= dt_acoustic h / cs
  double dt_viscous = 0.125;     // dt <= dt_viscous rho0 h^2 / eta0 (the authors' rule)
  double dt_force = 0.25;        // dt <= dt_force sqrt(h / |g|max), g the body force
  // No-slip extrapolation (engine/sph/no_slip_forces.hpp;
  // docs/decisions/no-slip-reference-and-curvature.md). The authors' rule (docs/physics.md) is
  // reference "surface", min_distance 0, beta_max 1.5.
  std::string no_slip_reference = "rigid";  // "rigid" or "surface" (the authors')
  double no_slip_min_distance = 0.25;       // d_f >= this * dx in the factor 1 + d_c/d_f; 0 = none
  double no_slip_beta_max = 10;         // cap of the extrapolation factor (Bian et al. 2012: 1.5)
  double no_slip_stiffness_max = 1.75;  // limiter: dt lambda_max/m of a fluid particle; 0 = off
  bool no_slip_curvature = true;  // second-order (sphere-curvature) extrapolation; "rigid" only
  // Particles of a bead: "lattice" (the lattice sites inside the sphere), "shells"
  // (concentric shells at radii a - (k - 1/2) dx, as the authors' code, docs/physics.md) or
  // "cell_pattern" / "quarter_pattern" (the sites inside the sphere of a lattice offset
  // from its centre by (1/2, 1/2, 1/2) or (1/4, 1/4, 1/4) dx: the same in every bead).
  // The default, with no_slip_curvature, is the pair that holds torque, drag and squeeze
  // force at every placement measured, and differs from "the lattice particles inside the
  // sphere" on purpose (engine/sph/rigid_beads.hpp, docs/decisions/bead-particles.md).
  std::string bead_particles = "quarter_pattern";
};

struct BoxParams {  // periodic box [0, Lx) x [0, Ly) x [0, Lz) (sph)
  double lx = 6.0, ly = 6.0, lz = 6.0;
};

// Initial velocity and body force of the fluid (sph), for validation flows.
struct FlowParams {
  // "rest", "uniform" (U along force_direction, x in scenarios), "taylor_green_2d",
  // "taylor_green_3d", "kolmogorov"
  std::string initial = "rest";
  double velocity = 0.0;                 // U of the initial field
  double wavenumber = 0.0;               // k; 0 = 2 pi / box length (x for TGV, y for Kolmogorov)
  std::string body_force = "none";       // "none", "constant", "kolmogorov"
  double force = 0.0;                    // body force per unit mass: g, or F of F sin(k y) x
  Vec3 force_direction = Vec3(1, 0, 0);  // for "constant"
};

struct MagneticParams {
  bool enabled = true;
  double F0 = 1.63;  // force scale of Eq. 4
};

struct FieldParams {
  // Exactly one of omega / omega_ratio is given; omega_ratio is a multiple of
  // Eq. 27's critical frequency at the run's N and equilibrium gap.
  double omega = 0.0;
  double omega_ratio = 0.0;
  bool omega_is_ratio = true;
  double phase = 0.0;  // phi: B = B0 (cos(wt+phi), 0, sin(wt+phi))
};

struct RepulsionParams {
  bool enabled = true;
  double F = 0.02115;         // F^rep of Eq. 32
  double range = 0.001;       // 1/tau of Eq. 32
  double cutoff_ranges = 40;  // force is zero beyond cutoff_ranges/tau
  bool shifted = false;       // subtract the value at the cut-off (authors' code)
};

struct LubricationParams {
  bool enabled = true;
  double cutoff = 1.0;    // active below this surface gap (g of Eq. 31 vanishes at s = a)
  double min_gap = 1e-3;  // the gap is clamped here so the force stays finite
  bool shifted = false;   // subtract f, g at the cut-off so they vanish there (stokes, rpy)
  // rpy: the normal near field on top of the RPY far field: "exact" (the exact two-sphere
  // squeeze minus its RPY part) or "eq31" (Eq. 31's f, as the stokes model)
  // (engine/hydro/near_field.hpp).
  std::string near_field = "exact";
  // sph: the correction for what the fluid particles do not resolve: its normal part acts
  // below sph_cutoff (0: by the resolution, default_sph_cutoff in param_schema.hpp), its
  // tangential part below sph_cutoff_tangential, each shifted to vanish there (see
  // docs/decisions/lubrication-cutoffs.md for how they were chosen).
  double sph_cutoff = 0;
  double sph_cutoff_tangential = 0.125;
  // Inertial dynamics: how the backward-Euler dissipative step is solved.
  std::string solver = "sweep";  // "sweep" (Bian-Ellero pairwise) or "direct" (reference)
  int max_sweeps = 1024;         // sweep: most Gauss-Seidel sweeps per step
  double tolerance = 1e-9;       // sweep: relative change of the pair velocities to stop at
};

struct TimeParams {
  double dt = 0.0;                    // base step; 0 = chosen from the stability limit
  double rotations = 0.0;             // run length in field rotations (or duration)
  double duration = 0.0;              // run length in time units
  double samples_per_rotation = 100;  // rows of series.csv per field rotation
  int max_substeps = 4096;            // a step is split when the local stability limit needs it
};

struct DiagnosticsParams {
  double breakup_factor = 2.0;  // a bond is broken when its gap >= factor * equilibrium gap
};

// The state stream `run` writes (DIR/run.mcs, docs/formats.md).
struct OutputParams {
  bool stream = true;                  // write DIR/run.mcs
  int stream_every = 1;                // samples of the series between stream frames
  std::string stream_fluid = "slice";  // sph particles per frame: "all", "slice", "none"
  double stream_slice = 4.0;           // slice: thickness [a] of the slab |y - ly/2| <= slice/2
  double stream_quantum_x = 0.0;       // > 0: lossy fluid positions, rounded to this [a]
  double stream_quantum_v = 0.0;       // > 0: lossy fluid velocities, rounded to this
  int stream_level = 1;                // zstd level
  int checkpoint_every = 10;  // stream frames between checkpoint blobs (run --resume); 0 = none
};

struct UnitsParams {  // optional physical inputs (paper Sec. V)
  bool given = false;
  double B0 = 0.015;  // T
  double a = 0.5e-6;  // m
  double chi = 1.4;   // susceptibility (chi_p = chi/(1+chi/3) is used)
  double f = 0.65;    // paramagnetic volume fraction
  double eta = 1e-3;  // Pa s
};

struct Params {
  std::string name = "unnamed";
  std::string description;
  BeadParams beads;
  FluidParams fluid;
  BoxParams box;
  FlowParams flow;
  MagneticParams magnetic;
  FieldParams field;
  RepulsionParams repulsion;
  LubricationParams lubrication;
  TimeParams time;
  DiagnosticsParams diagnostics;
  OutputParams output;
  UnitsParams units;
};

}  // namespace magchain
