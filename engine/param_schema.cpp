#include "engine/param_schema.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/model_traits.hpp"
#include "engine/sph/simd_target.hpp"

namespace magchain {

const char* kind_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::Bool: return "boolean";
    case ParamKind::Int: return "integer";
    case ParamKind::Real: return "number";
    case ParamKind::String: return "string";
    case ParamKind::Vec3List: return "list of [x, y, z]";
  }
  return "?";
}

namespace {

template <class Access>
ParamSpec real(std::string key, std::string unit, std::string doc, double min, bool min_open,
               double max, Access access) {
  ParamSpec s{std::move(key), ParamKind::Real, std::move(unit), std::move(doc), min, max,
              min_open, {}, nullptr, nullptr};
  s.set = [access](Params& p, const ParamValue& v) { access(p) = std::get<double>(v); };
  s.get = [access](const Params& p) { return ParamValue(access(const_cast<Params&>(p))); };
  return s;
}

template <class Access>
ParamSpec integer(std::string key, std::string doc, double min, double max, Access access) {
  ParamSpec s{std::move(key), ParamKind::Int, "", std::move(doc), min, max, false, {},
              nullptr, nullptr};
  s.set = [access](Params& p, const ParamValue& v) {
    access(p) = static_cast<int>(std::get<std::int64_t>(v));
  };
  s.get = [access](const Params& p) {
    return ParamValue(static_cast<std::int64_t>(access(const_cast<Params&>(p))));
  };
  return s;
}

template <class Access>
ParamSpec boolean(std::string key, std::string doc, Access access) {
  ParamSpec s{std::move(key), ParamKind::Bool, "", std::move(doc), 0, 0, false, {},
              nullptr, nullptr};
  s.set = [access](Params& p, const ParamValue& v) { access(p) = std::get<bool>(v); };
  s.get = [access](const Params& p) { return ParamValue(access(const_cast<Params&>(p))); };
  return s;
}

template <class Access>
ParamSpec text(std::string key, std::string doc, std::vector<std::string> choices,
               Access access) {
  ParamSpec s{std::move(key), ParamKind::String, "", std::move(doc), 0, 0, false,
              std::move(choices), nullptr, nullptr};
  s.set = [access](Params& p, const ParamValue& v) { access(p) = std::get<std::string>(v); };
  s.get = [access](const Params& p) { return ParamValue(access(const_cast<Params&>(p))); };
  return s;
}

// Wraps a setter so that it also runs `after` (used for keys that select a mode).
ParamSpec then(ParamSpec s, std::function<void(Params&)> after) {
  auto set = s.set;
  s.set = [set, after](Params& p, const ParamValue& v) {
    set(p, v);
    after(p);
  };
  return s;
}

std::vector<ParamSpec> make_schema() {
  const double big = 1e12;
  auto units_given = [](Params& p) { p.units.given = true; };
  std::vector<ParamSpec> t;
  t.push_back(text("name", "short name of the scenario (names the default output folder)", {},
                   [](Params& p) -> std::string& { return p.name; }));
  t.push_back(text("description", "free text", {},
                   [](Params& p) -> std::string& { return p.description; }));

  t.push_back(integer("beads.count", "number of beads N (0: fluid only, sph)", 0, 10000,
                      [](Params& p) -> int& { return p.beads.count; }));
  t.push_back(real("beads.radius", "a", "bead radius (the length unit; keep 1 for the paper)",
                   0, true, 100, [](Params& p) -> double& { return p.beads.radius; }));
  t.push_back(real("beads.density", "rho0", "bead mass density (inertial dynamics)", 0, true,
                   big, [](Params& p) -> double& { return p.beads.density; }));
  t.push_back(text("beads.layout", "initial layout", {"straight", "positions"},
                   [](Params& p) -> std::string& { return p.beads.layout; }));
  t.push_back(real("beads.gap", "a",
                   "surface gap of the initial straight chain; 0 = equilibrium gap (theory)", 0,
                   false, 10, [](Params& p) -> double& { return p.beads.gap; }));
  {
    ParamSpec s{"beads.positions", ParamKind::Vec3List, "a",
                "bead centres when beads.layout = \"positions\"", 0, 0, false, {}, nullptr,
                nullptr};
    s.set = [](Params& p, const ParamValue& v) { p.beads.positions = std::get<Vec3s>(v); };
    s.get = [](const Params& p) { return ParamValue(p.beads.positions); };
    t.push_back(std::move(s));
  }

  t.push_back(text("fluid.model", "fluid model", model_names(),
                   [](Params& p) -> std::string& { return p.fluid.model; }));
  t.push_back(real("fluid.dx", "a", "SPH lattice spacing (kernel h = fluid.h_over_dx * dx, cut-off 3h)", 0, true,
                   10, [](Params& p) -> double& { return p.fluid.dx; }));
  t.push_back(real("fluid.h_over_dx", "",
                   "SPH kernel h in lattice spacings (paper: 1; cut-off 3h). Eq. 28's central "
                   "viscous term needs h/dx > 1 for accurate shear (docs/validation.md). Below 0.75 the "
                   "kernel's sum over the lattice is more than 1 % off, so a fluid at rest "
                   "starts off its density (0.7: 2.4 %, 0.5: 53 %)",
                   0.75, false, 4, [](Params& p) -> double& { return p.fluid.h_over_dx; }));
  t.push_back(real("fluid.sound_speed", "", "SPH speed of sound cs", 0, true, big,
                   [](Params& p) -> double& { return p.fluid.sound_speed; }));
  t.push_back(real("fluid.gamma", "", "SPH equation of state exponent", 1, false, 20,
                   [](Params& p) -> double& { return p.fluid.gamma; }));
  t.push_back(real("fluid.background_pressure", "", "SPH background pressure pb", 0, false, big,
                   [](Params& p) -> double& { return p.fluid.background_pressure; }));
  t.push_back(real("fluid.skin", "dx", "SPH neighbour-list skin", 0, false, 3,
                   [](Params& p) -> double& { return p.fluid.skin; }));
  t.push_back(integer("fluid.reorder_every", "SPH: reorder particles every this many rebuilds",
                      1, 1 << 20, [](Params& p) -> int& { return p.fluid.reorder_every; }));
  t.push_back(integer("fluid.threads", "SPH OpenMP threads; 0 = all cores", 0, 1024,
                      [](Params& p) -> int& { return p.fluid.threads; }));
  t.push_back(text("fluid.simd",
                   "SPH pair passes' SIMD instruction set: auto = the best this CPU runs "
                   "(`magchain --version` lists them); a set the CPU lacks is refused",
                   sph::simd_key_choices(),
                   [](Params& p) -> std::string& { return p.fluid.simd; }));
  t.push_back(text("fluid.viscous_operator",
                   "SPH viscous term: Eq. 28 as printed (central, bulk viscosity 5/3 eta0), "
                   "Espanol-Revenga with zero bulk viscosity (central + along v_ij), or "
                   "Morris et al. 1997 (along v_ij only); only \"paper\" is central and "
                   "conserves angular momentum",
                   {"paper", "espanol_revenga", "morris"},
                   [](Params& p) -> std::string& { return p.fluid.viscous_operator; }));
  t.push_back(real("fluid.dt_acoustic", "", "SPH: dt <= this * h/cs (h/sqrt(cs^2 + pb/rho0) with a background pressure pb)", 0, true, 1,
                   [](Params& p) -> double& { return p.fluid.dt_acoustic; }));
  t.push_back(real("fluid.dt_viscous", "", "SPH: dt <= this * rho0 h^2/eta0", 0, true, 1,
                   [](Params& p) -> double& { return p.fluid.dt_viscous; }));
  t.push_back(real("fluid.dt_force", "", "SPH: dt <= this * sqrt(h/|g|)", 0, true, 1,
                   [](Params& p) -> double& { return p.fluid.dt_force; }));
  t.push_back(real("fluid.no_slip_beta_max", "",
                   "SPH no-slip: cap of the extrapolation factor 1 + d_c/d_f (Bian et al. 2012)",
                   1, false, 10, [](Params& p) -> double& { return p.fluid.no_slip_beta_max; }));
  t.push_back(real("fluid.no_slip_stiffness_max", "",
                   "SPH no-slip: a fluid particle's extrapolation is scaled down where its "
                   "drag rate times dt would pass this (stable below 2); 0 = no limit",
                   0, false, 2, [](Params& p) -> double& { return p.fluid.no_slip_stiffness_max; }));
  t.push_back(real("fluid.no_slip_min_distance", "dx",
                   "SPH no-slip: lower bound of d_f in the factor 1 + d_c/d_f; 0 = none",
                   0, false, 1, [](Params& p) -> double& { return p.fluid.no_slip_min_distance; }));
  t.push_back(boolean("fluid.no_slip_curvature",
                      "SPH no-slip: extrapolate the tangential relative velocity with the "
                      "sphere's curvature, (1 + d_f/a)(1 + d_c/a) times the linear factor "
                      "(needs fluid.no_slip_reference = \"rigid\")",
                      [](Params& p) -> bool& { return p.fluid.no_slip_curvature; }));
  t.push_back(text("fluid.no_slip_reference",
                   "SPH no-slip: extrapolate the fluid velocity relative to the bead's rigid "
                   "motion at each point, or relative to the surface point's velocity "
                   "(the authors' rule)",
                   {"rigid", "surface"},
                   [](Params& p) -> std::string& { return p.fluid.no_slip_reference; }));
  t.push_back(text("fluid.bead_particles",
                   "SPH bead particles: the lattice sites inside the sphere, concentric "
                   "shells at radii a - (k - 1/2) dx, or the sites of a lattice offset from "
                   "the centre by (1/2, 1/2, 1/2) or (1/4, 1/4, 1/4) dx (the same particles "
                   "in every bead)",
                   {"lattice", "shells", "cell_pattern", "quarter_pattern"},
                   [](Params& p) -> std::string& { return p.fluid.bead_particles; }));
  t.push_back(text("fluid.rpy_box",
                   "rpy: unbounded fluid, or the periodic box box.lx x box.ly x box.lz (the RPY "
                   "mobility Ewald-summed over the images, as in an SPH box of that size; bead "
                   "pairs at their nearest image)",
                   {"free", "periodic"}, [](Params& p) -> std::string& { return p.fluid.rpy_box; }));
  t.push_back(text("fluid.dynamics", "bead dynamics of the stokes model",
                   {"overdamped", "inertial"},
                   [](Params& p) -> std::string& { return p.fluid.dynamics; }));
  t.push_back(real("fluid.viscosity", "", "dynamic viscosity eta0", 0, true, big,
                   [](Params& p) -> double& { return p.fluid.viscosity; }));
  t.push_back(real("fluid.density", "", "fluid density rho0", 0, true, big,
                   [](Params& p) -> double& { return p.fluid.density; }));
  t.push_back(real("box.lx", "a", "periodic box length in x (sph)", 0, true, 1e4,
                   [](Params& p) -> double& { return p.box.lx; }));
  t.push_back(real("box.ly", "a", "periodic box length in y (sph)", 0, true, 1e4,
                   [](Params& p) -> double& { return p.box.ly; }));
  t.push_back(real("box.lz", "a", "periodic box length in z (sph)", 0, true, 1e4,
                   [](Params& p) -> double& { return p.box.lz; }));
  t.push_back(text("flow.initial", "initial fluid velocity (sph)",
                   {"rest", "uniform", "taylor_green_2d", "taylor_green_3d", "kolmogorov"},
                   [](Params& p) -> std::string& { return p.flow.initial; }));
  t.push_back(real("flow.velocity", "", "amplitude U of the initial velocity field", 0, false,
                   big, [](Params& p) -> double& { return p.flow.velocity; }));
  t.push_back(real("flow.wavenumber", "1/a",
                   "wavenumber k of the flow; 0 = 2 pi/box length (x for Taylor-Green, y for "
                   "Kolmogorov)",
                   0, false, big, [](Params& p) -> double& { return p.flow.wavenumber; }));
  t.push_back(text("flow.body_force", "body force per unit mass (sph)",
                   {"none", "constant", "kolmogorov"},
                   [](Params& p) -> std::string& { return p.flow.body_force; }));
  t.push_back(real("flow.force", "", "body force per unit mass: g, or F of F sin(k y) x", 0,
                   false, big, [](Params& p) -> double& { return p.flow.force; }));

  t.push_back(boolean("magnetic.enabled", "induced dipole forces (Eq. 4)",
                      [](Params& p) -> bool& { return p.magnetic.enabled; }));
  t.push_back(real("magnetic.F0", "", "dipole force scale F0 of Eq. 4", 0, false, big,
                   [](Params& p) -> double& { return p.magnetic.F0; }));

  t.push_back(then(real("field.omega", "1/time", "field angular frequency", 0, false, big,
                        [](Params& p) -> double& { return p.field.omega; }),
                   [](Params& p) { p.field.omega_is_ratio = false; }));
  t.push_back(then(real("field.omega_ratio", "w_c(Eq. 27)",
                        "field angular frequency as a multiple of Eq. 27's critical frequency",
                        0, false, 1e6, [](Params& p) -> double& { return p.field.omega_ratio; }),
                   [](Params& p) { p.field.omega_is_ratio = true; }));
  t.push_back(real("field.phase", "rad", "initial field angle phi", -1e3, false, 1e3,
                   [](Params& p) -> double& { return p.field.phase; }));

  t.push_back(boolean("repulsion.enabled", "short-range repulsion (Eq. 32)",
                      [](Params& p) -> bool& { return p.repulsion.enabled; }));
  t.push_back(real("repulsion.F", "", "magnitude F^rep of Eq. 32", 0, false, big,
                   [](Params& p) -> double& { return p.repulsion.F; }));
  t.push_back(real("repulsion.range", "a", "range 1/tau of Eq. 32", 0, true, 10,
                   [](Params& p) -> double& { return p.repulsion.range; }));
  t.push_back(real("repulsion.cutoff_ranges", "1/tau", "force is zero beyond this gap", 1,
                   false, 1e4, [](Params& p) -> double& { return p.repulsion.cutoff_ranges; }));
  t.push_back(boolean("repulsion.shifted", "shift the force to vanish at its cut-off",
                      [](Params& p) -> bool& { return p.repulsion.shifted; }));

  t.push_back(boolean("lubrication.enabled", "lubrication (Eqs. 30-31)",
                      [](Params& p) -> bool& { return p.lubrication.enabled; }));
  t.push_back(real("lubrication.cutoff", "a", "lubrication acts below this surface gap", 0,
                   true, 10, [](Params& p) -> double& { return p.lubrication.cutoff; }));
  t.push_back(real("lubrication.min_gap", "a", "gap at which f and g are clamped", 0, true, 1,
                   [](Params& p) -> double& { return p.lubrication.min_gap; }));
  t.push_back(real("lubrication.sph_cutoff", "a",
                   "sph: the correction's normal part acts below this gap (always shifted); "
                   "0 = 0.625 dx, capped at a",
                   0, false, 10, [](Params& p) -> double& { return p.lubrication.sph_cutoff; }));
  t.push_back(real("lubrication.sph_cutoff_tangential", "a",
                   "sph: the correction's tangential part acts below this gap (always shifted)",
                   0, true, 10,
                   [](Params& p) -> double& { return p.lubrication.sph_cutoff_tangential; }));
  t.push_back(boolean("lubrication.shifted", "stokes, rpy: shift f, g to vanish at the cut-off",
                      [](Params& p) -> bool& { return p.lubrication.shifted; }));
  t.push_back(text("lubrication.near_field",
                   "rpy: near field added to the RPY far field: the exact two-sphere squeeze "
                   "minus its RPY part (and Eq. 31's g on the surfaces' sliding), or Eqs. "
                   "30-31's f and g on the relative translation",
                   {"exact", "eq31"},
                   [](Params& p) -> std::string& { return p.lubrication.near_field; }));
  t.push_back(text("lubrication.solver",
                   "inertial dynamics: backward-Euler step by pair sweeps or a direct solve",
                   {"sweep", "direct"},
                   [](Params& p) -> std::string& { return p.lubrication.solver; }));
  t.push_back(integer("lubrication.max_sweeps", "most pair sweeps per step (solver = sweep)", 1,
                      1 << 20, [](Params& p) -> int& { return p.lubrication.max_sweeps; }));
  t.push_back(real("lubrication.tolerance", "",
                   "relative change of the pair velocities at which sweeping stops", 0, true, 1,
                   [](Params& p) -> double& { return p.lubrication.tolerance; }));

  t.push_back(real("time.dt", "time", "base time step; 0 = from the stability limit", 0, false,
                   big, [](Params& p) -> double& { return p.time.dt; }));
  t.push_back(real("time.rotations", "turns", "run length in field rotations", 0, true, 1e6,
                   [](Params& p) -> double& { return p.time.rotations; }));
  t.push_back(real("time.duration", "time", "run length in time units", 0, true, big,
                   [](Params& p) -> double& { return p.time.duration; }));
  t.push_back(real("time.samples_per_rotation", "1/turn", "rows of series.csv per rotation", 0,
                   true, 1e6,
                   [](Params& p) -> double& { return p.time.samples_per_rotation; }));
  t.push_back(integer("time.max_substeps", "most substeps one step may be split into", 1,
                      1 << 20, [](Params& p) -> int& { return p.time.max_substeps; }));

  t.push_back(real("diagnostics.breakup_factor", "",
                   "a bond is broken when its gap reaches this multiple of the equilibrium gap",
                   1, true, 1e3,
                   [](Params& p) -> double& { return p.diagnostics.breakup_factor; }));

  t.push_back(boolean("output.stream", "write the state stream DIR/run.mcs",
                      [](Params& p) -> bool& { return p.output.stream; }));
  t.push_back(integer("output.stream_every", "samples of the series between stream frames", 1,
                      1 << 30, [](Params& p) -> int& { return p.output.stream_every; }));
  t.push_back(text("output.stream_fluid", "sph: fluid particles stored per stream frame",
                   {"slice", "all", "none"},
                   [](Params& p) -> std::string& { return p.output.stream_fluid; }));
  t.push_back(real("output.stream_slice", "a",
                   "stream_fluid = \"slice\": thickness of the slab around y = box.ly/2 stored", 0,
                   true, big, [](Params& p) -> double& { return p.output.stream_slice; }));
  t.push_back(real("output.stream_quantum_x", "a",
                   "lossy fluid positions: rounded to multiples of this (0 = float32, lossless)",
                   0, false, 1, [](Params& p) -> double& { return p.output.stream_quantum_x; }));
  t.push_back(real("output.stream_quantum_v", "",
                   "lossy fluid velocities: rounded to multiples of this (0 = float32, lossless)",
                   0, false, 1, [](Params& p) -> double& { return p.output.stream_quantum_v; }));
  t.push_back(integer("output.stream_level", "zstd compression level of the stream", 1, 19,
                      [](Params& p) -> int& { return p.output.stream_level; }));
  t.push_back(integer("output.checkpoint_every",
                      "stream frames between checkpoints stored in the stream; 0 = none", 0,
                      1 << 30, [](Params& p) -> int& { return p.output.checkpoint_every; }));

  t.push_back(then(real("units.B0", "T", "field strength", 0, true, 100,
                        [](Params& p) -> double& { return p.units.B0; }),
                   units_given));
  t.push_back(then(real("units.a", "m", "bead radius", 0, true, 1,
                        [](Params& p) -> double& { return p.units.a; }),
                   units_given));
  t.push_back(then(real("units.chi", "", "susceptibility chi (chi_p = chi/(1+chi/3) is used)",
                        0, true, 1e4, [](Params& p) -> double& { return p.units.chi; }),
                   units_given));
  t.push_back(then(real("units.f", "", "paramagnetic volume fraction of a bead", 0, true, 1,
                        [](Params& p) -> double& { return p.units.f; }),
                   units_given));
  t.push_back(then(real("units.eta", "Pa s", "viscosity", 0, true, 1e6,
                        [](Params& p) -> double& { return p.units.eta; }),
                   units_given));
  return t;
}

}  // namespace

const std::vector<ParamSpec>& param_schema() {
  static const std::vector<ParamSpec> schema = make_schema();
  return schema;
}

const ParamSpec* find_param(std::string_view key) {
  for (const auto& s : param_schema())
    if (s.key == key) return &s;
  return nullptr;
}

const std::vector<ExclusiveGroup>& exclusive_groups() {
  static const std::vector<ExclusiveGroup> groups = {
      {{"field.omega", "field.omega_ratio"}, true},
      {{"time.rotations", "time.duration"}, true},
  };
  return groups;
}

namespace {
// The shortest decimal form that reads back as the same double.
std::string shortest(double x) {
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << x;
    if (std::stod(os.str()) == x) return os.str();
  }
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}
}  // namespace

std::string format_value(const ParamValue& value) {
  std::ostringstream os;
  os.precision(12);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          os << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          os << '"' << v << '"';
        } else if constexpr (std::is_same_v<T, Vec3s>) {
          os << '[';
          for (std::size_t i = 0; i < v.size(); ++i)
            os << (i ? ", " : "") << '[' << v[i].x() << ", " << v[i].y() << ", " << v[i].z()
               << ']';
          os << ']';
        } else if constexpr (std::is_same_v<T, double>) {
          os << shortest(v);
        } else {
          os << v;
        }
      },
      value);
  return os.str();
}

std::string format_range(const ParamSpec& spec) {
  std::ostringstream os;
  os.precision(12);
  switch (spec.kind) {
    case ParamKind::Int:
    case ParamKind::Real:
      os << (spec.min_open ? "(" : "[") << spec.min << ", " << spec.max << "]";
      break;
    case ParamKind::String:
      for (std::size_t i = 0; i < spec.choices.size(); ++i)
        os << (i ? " | " : "") << '"' << spec.choices[i] << '"';
      break;
    default:
      break;
  }
  return os.str();
}

std::string check_value(const ParamSpec& spec, const ParamValue& value) {
  auto out_of_range = [&](double x) {
    if (!std::isfinite(x)) return true;
    if (spec.min_open ? !(x > spec.min) : !(x >= spec.min)) return true;
    return !(x <= spec.max);
  };
  switch (spec.kind) {
    case ParamKind::Bool:
      if (!std::holds_alternative<bool>(value)) return "expected a boolean";
      return "";
    case ParamKind::Int: {
      if (!std::holds_alternative<std::int64_t>(value)) return "expected an integer";
      auto x = static_cast<double>(std::get<std::int64_t>(value));
      if (out_of_range(x)) return "must be in " + format_range(spec) + ", got " + format_value(value);
      return "";
    }
    case ParamKind::Real: {
      if (!std::holds_alternative<double>(value)) return "expected a number";
      double x = std::get<double>(value);
      if (out_of_range(x)) return "must be in " + format_range(spec) + ", got " + format_value(value);
      return "";
    }
    case ParamKind::String: {
      if (!std::holds_alternative<std::string>(value)) return "expected a string";
      const auto& s = std::get<std::string>(value);
      if (s.size() > kMaxStringBytes)
        return "is " + std::to_string(s.size()) + " bytes long, more than a string key may have (" +
               std::to_string(kMaxStringBytes) + ")";
      if (spec.choices.empty()) return "";
      for (const auto& c : spec.choices)
        if (c == s) return "";
      return "must be one of " + format_range(spec) + ", got \"" + s + "\"";
    }
    case ParamKind::Vec3List: {
      if (!std::holds_alternative<Vec3s>(value)) return "expected a list of [x, y, z]";
      for (const auto& v : std::get<Vec3s>(value))
        if (!v.allFinite()) return "coordinates must be finite";
      return "";
    }
  }
  return "";
}

namespace {

// SPH beads (paper Sec. III A): a few lattice spacings across each, and room for the
// chain in the box.
template <class Err>
void validate_sph_beads(const Params& p, Err&& err) {
  const double dx = p.fluid.dx, rcut = 3 * dx * p.fluid.h_over_dx;
  if (p.beads.count > 0) {
    // A bead is a rigid set of lattice particles: it needs a few lattice spacings across.
    if (p.beads.radius < 1.5 * dx) {
      std::ostringstream os;
      os << "a bead of radius " << p.beads.radius << " holds too few lattice particles at "
         << "fluid.dx = " << dx << " (need radius >= 1.5 dx; the paper uses dx = a/3)";
      err("fluid.dx", os.str());
    }
    // The chain (centred in the box) must fit with a margin of one cut-off plus a radius.
    const double span = 2 * p.beads.radius * p.beads.count + p.beads.gap * p.beads.count;
    const double margin = 2 * (p.beads.radius + rcut);
    const double across = std::min(p.box.lx, p.box.lz);
    if (p.beads.layout == "straight" && span + margin > across) {
      // It turns in the x-z plane: both sides must hold it.
      std::ostringstream os;
      os << "the chain of " << p.beads.count << " beads (length " << span << "), with a radius and a cut-off ("
         << p.beads.radius + rcut << ") to spare at each end, needs box.lx and box.lz of at least "
         << span + margin << "; the box has lx = " << p.box.lx << ", lz = " << p.box.lz;
      err(p.box.lx <= p.box.lz ? "box.lx" : "box.lz", os.str());
    }
  }
}

// The SPH lattice: a whole number of spacings along each side, three cells across.
template <class Err>
void validate_sph_lattice(const Params& p, Err&& err) {
  const double dx = p.fluid.dx, rcut = 3 * dx * p.fluid.h_over_dx;
  const std::pair<const char*, double> sides[] = {
      {"box.lx", p.box.lx}, {"box.ly", p.box.ly}, {"box.lz", p.box.lz}};
  double particles = 1;
  for (const auto& [key, L] : sides) {
    const double n = L / dx;
    if (std::abs(n - std::round(n)) > 1e-6 * n) {
      std::ostringstream os;
      os << "must be a whole number of lattice spacings fluid.dx = " << dx << " (got " << n
         << ")";
      err(key, os.str());
    }
    if (L < 3 * rcut) {
      std::ostringstream os;
      os << "gives fewer than 3 cells across " << key << " = " << L
         << " (a cell is at least the cut-off 3 h = " << rcut << ")";
      err("fluid.dx", os.str());
    }
    particles *= std::round(n);
  }
  if (particles > 2e8) err("fluid.dx", "more than 2e8 particles");
}

// Lossy stream quanta of the fluid.
template <class Err>
void validate_sph_stream_quanta(const Params& p, Err&& err) {
  // Lossy stream quanta: every stored value must fit 2^31 quanta. Positions lie in the
  // box; speeds stay below cs / 2 (beyond, the run stops as unstable). Checked here, not
  // only when a frame is written, so that a run is not refused after it has started.
  if (p.output.stream_fluid != "none") {
    const double most = 2147483647.0;
    const double longest = std::max({p.box.lx, p.box.ly, p.box.lz});
    auto too_fine = [&](const char* key, double quantum, double largest, const char* what) {
      if (quantum > 0 && largest / quantum > most) {
        std::ostringstream os;
        os << "stores " << what << " up to " << largest << " in more than 2^31 quanta of "
           << quantum << "; use at least " << largest / most << " (or 0 for float32)";
        err(key, os.str());
      }
    };
    too_fine("output.stream_quantum_x", p.output.stream_quantum_x, longest, "positions");
    too_fine("output.stream_quantum_v", p.output.stream_quantum_v, p.fluid.sound_speed,
             "velocities (below the speed of sound)");
  }
}

// The SPH flows: periodic in the box, and slow against the speed of sound.
template <class Err>
void validate_sph_flow(const Params& p, Err&& err) {
  // Flows must be periodic in the box: whole wavelengths across every side they vary along.
  const double k = p.flow.wavenumber;
  auto whole_waves = [&](const char* key, double L) {
    const double waves = k * L / (2 * M_PI);
    if (std::abs(waves - std::round(waves)) > 1e-6 * std::max(1.0, waves) || waves < 0.5) {
      std::ostringstream os;
      os << "flow.wavenumber " << k << " gives " << waves << " wavelengths across " << key
         << "; the flow must be periodic in the box (a whole number)";
      err("flow.wavenumber", os.str());
    }
  };
  const bool tg = p.flow.initial == "taylor_green_2d" || p.flow.initial == "taylor_green_3d";
  if (tg) {
    // Without flow.wavenumber, k = 2 pi / box.lx, used along y (and z) too.
    if (k > 0) whole_waves("box.lx", p.box.lx);
    const double kk = k > 0 ? k : 2 * M_PI / p.box.lx;
    for (const auto& [key, L] : {std::pair<const char*, double>{"box.ly", p.box.ly},
                                 {"box.lz", p.box.lz}}) {
      if (std::string(key) == "box.lz" && p.flow.initial != "taylor_green_3d") continue;
      const double waves = kk * L / (2 * M_PI);
      if (std::abs(waves - std::round(waves)) > 1e-6 * std::max(1.0, waves)) {
        std::ostringstream os;
        os << "the Taylor-Green field (k = " << kk << ") has " << waves << " wavelengths across "
           << key << "; it must be a whole number (set flow.wavenumber or the box)";
        err(key, os.str());
      }
    }
  }
  if ((p.flow.body_force == "kolmogorov" || p.flow.initial == "kolmogorov") && k > 0)
    whole_waves("box.ly", p.box.ly);
  // The largest speed the set-up implies must stay below 0.1 cs (weak compressibility).
  const double nu = p.fluid.viscosity / p.fluid.density;
  double speed = p.flow.initial == "rest" ? 0.0 : p.flow.velocity;
  if (p.flow.body_force == "kolmogorov") {
    const double ky = k > 0 ? k : 2 * M_PI / p.box.ly;
    speed = std::max(speed, p.flow.force / (nu * ky * ky));
  } else if (p.flow.body_force == "constant") {
    const double omega = p.field.omega_is_ratio ? 0.0 : p.field.omega;
    const double t_end = p.time.duration > 0 ? p.time.duration
                         : omega > 0         ? p.time.rotations * 2 * M_PI / omega
                                             : 0.0;
    speed += p.flow.force * t_end;
  }
  if (speed > 0.1 * p.fluid.sound_speed) {
    std::ostringstream os;
    os << "too low for this flow: its largest speed " << speed << " gives a Mach number "
       << speed / p.fluid.sound_speed << " above 0.1";
    err("fluid.sound_speed", os.str());
  }
}

// The SPH fluid (paper Sec. III A): lattice, box, Mach number.
template <class Err>
void validate_sph(const Params& p, Err&& err) {
  try {
    sph::simd_target_from_name(p.fluid.simd);
  } catch (const std::invalid_argument& e) {
    err("fluid.simd", e.what());
  }
  if (p.fluid.no_slip_curvature && p.fluid.no_slip_reference != "rigid")
    err("fluid.no_slip_curvature",
        "the curvature term extrapolates the velocity relative to the rigid motion: it needs "
        "fluid.no_slip_reference = \"rigid\" (got \"" +
            p.fluid.no_slip_reference +
            "\"; the authors' rule has no curvature term: set fluid.no_slip_curvature = false "
            "with it)");
  validate_sph_beads(p, err);
  validate_sph_lattice(p, err);
  validate_sph_stream_quanta(p, err);
  // (The memory the particles need is checked before the model is made, against this
  // machine's bound: engine/memory_estimate.hpp.)
  validate_sph_flow(p, err);
}

}  // namespace

double default_sph_cutoff(double dx, double radius) {
  // 0.625 dx (param_schema.hpp), rounded to 1e-4 a (the fit is not finer than that), so
  // that dx = a/3 gives the double nearest 0.2083 a; at least 1e-4 a (a/dx above 12 500
  // would round to 0, and min_gap's check then names the number); at most a and the key's
  // maximum, 10.
  const double h = dx / radius;
  const double fitted = std::round(0.625 * h * 1e4) / 1e4 * radius;
  return std::min({std::max(fitted, 1e-4 * radius), radius, 10.0});
}

double effective_sph_cutoff(const Params& p) {
  return p.lubrication.sph_cutoff > 0 ? p.lubrication.sph_cutoff
                                      : default_sph_cutoff(p.fluid.dx, p.beads.radius);
}

void validate_stokes_keys(const Params& p, std::vector<ParamError>& errors) {
  if (p.beads.count < 1)
    errors.push_back({"beads.count", "the stokes model needs at least one bead"});
}

void validate_rpy_keys(const Params& p, std::vector<ParamError>& errors) {
  if (p.beads.count < 1) errors.push_back({"beads.count", "the rpy model needs at least one bead"});
  // The dense 6N x 6N mobility at every velocity evaluation (docs/physics.md): beyond a
  // few hundred beads a step takes seconds.
  if (p.beads.count > 400)
    errors.push_back({"beads.count",
                      "the rpy model builds a dense 6N x 6N mobility per step: "
                      "at most 400 beads (got " +
                          std::to_string(p.beads.count) + ")"});
  if (p.fluid.rpy_box == "periodic") {
    // The Ewald sums need sides of at least 4 radii (a pair closer than 2a is then its own
    // nearest image); the straight chain must fit across the box in x and z as it turns.
    const double a = p.beads.radius;
    const std::pair<const char*, double> sides[] = {
        {"box.lx", p.box.lx}, {"box.ly", p.box.ly}, {"box.lz", p.box.lz}};
    for (const auto& [key, L] : sides)
      if (!(L >= 4 * a))
        errors.push_back({key, "the periodic rpy box needs sides of at least 4 bead radii (got " +
                                   std::to_string(L) + ")"});
    const double span = (2 * a + p.beads.gap) * p.beads.count;
    if (p.beads.layout == "straight" && span + 2 * a > std::min(p.box.lx, p.box.lz))
      errors.push_back({p.box.lx <= p.box.lz ? "box.lx" : "box.lz",
                        "the chain of " + std::to_string(p.beads.count) + " beads (length " +
                            std::to_string(span) + ") and a radius at each end must fit across the "
                            "periodic rpy box in x and z"});
  }
}

void validate_rpy_lubrication(const Params& p, std::vector<ParamError>& errors) {
  validate_stokes_lubrication(p, errors);
  if (p.lubrication.near_field != "exact") return;
  // The exact squeeze is tabulated over gaps 1e-4 a .. 4 a (engine/hydro/near_field.hpp).
  const double a = p.beads.radius;
  if (p.lubrication.min_gap < 1e-4 * a)
    errors.push_back({"lubrication.min_gap",
                      "the rpy model's exact near field is tabulated from a gap of 1e-4 a: at "
                      "least " +
                          shortest(1e-4 * a) + " (got " + shortest(p.lubrication.min_gap) + ")"});
  if (p.lubrication.cutoff > 4 * a)
    errors.push_back({"lubrication.cutoff",
                      "the rpy model's exact near field is tabulated up to a gap of 4 a: at most " +
                          shortest(4 * a) + " (got " + shortest(p.lubrication.cutoff) + ")"});
}

void validate_sph_keys(const Params& p, std::vector<ParamError>& errors) {
  validate_sph(p, [&](const char* key, std::string msg) {
    errors.push_back({key, std::move(msg)});
  });
}

void validate_stokes_lubrication(const Params& p, std::vector<ParamError>& errors) {
  if (p.lubrication.min_gap >= p.lubrication.cutoff)
    errors.push_back({"lubrication.min_gap", "must be below lubrication.cutoff"});
}

void validate_sph_lubrication(const Params& p, std::vector<ParamError>& errors) {
  if (p.lubrication.min_gap >= effective_sph_cutoff(p))
    errors.push_back({"lubrication.min_gap", "must be below lubrication.sph_cutoff (" +
                                                 shortest(effective_sph_cutoff(p)) + " a)"});
  if (p.lubrication.min_gap >= p.lubrication.sph_cutoff_tangential)
    errors.push_back({"lubrication.min_gap", "must be below lubrication.sph_cutoff_tangential"});
}

std::vector<ParamError> validate(const Params& p) {
  std::vector<ParamError> errors;
  auto err = [&](const char* key, std::string msg) { errors.push_back({key, std::move(msg)}); };
  const double a = p.beads.radius;

  // The name is the default output folder, out/<name>: one path component.
  const bool control = std::any_of(p.name.begin(), p.name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (p.name.empty() || p.name == "." || p.name == ".." || p.name.find('/') != std::string::npos || control)
    err("name", "\"" + (control ? std::string("(control characters)") : p.name) +
                    "\" cannot name the folder out/<name>: give a non-empty name, not . or .., "
                    "without '/' or control characters");
  const ModelTraits* model = find_model(p.fluid.model);
  if (model) model->validate_keys(p, errors);

  if (p.beads.layout == "positions") {
    if (p.beads.positions.size() != static_cast<std::size_t>(p.beads.count))
      err("beads.positions", "has " + std::to_string(p.beads.positions.size()) +
                                 " entries but beads.count is " + std::to_string(p.beads.count));
    // Far beyond any chain, and where the squared distances of the diagnostics overflow.
    const double reach = 1e6 * a;
    for (std::size_t i = 0; i < p.beads.positions.size(); ++i)
      if (!(p.beads.positions[i].cwiseAbs().maxCoeff() <= reach)) {
        std::ostringstream os;
        const Vec3& c = p.beads.positions[i];
        os << "bead " << i << " at (" << c.x() << ", " << c.y() << ", " << c.z()
           << ") is beyond +-1e6 a of the origin";
        err("beads.positions", os.str());
      }
    for (std::size_t i = 0; i < p.beads.positions.size(); ++i)
      for (std::size_t j = i + 1; j < p.beads.positions.size(); ++j) {
        double r = (p.beads.positions[i] - p.beads.positions[j]).norm();
        if (r < 2 * a * (1 - 1e-12)) {
          std::ostringstream os;
          os << "beads " << i << " and " << j << " overlap (centre distance " << r << " < 2a = "
             << 2 * a << ")";
          err("beads.positions", os.str());
        }
      }
  } else if (!p.beads.positions.empty()) {
    err("beads.positions", "given, but beads.layout is \"" + p.beads.layout + "\"");
  }

  const bool can_bind = p.magnetic.enabled && p.magnetic.F0 > 0 && p.repulsion.enabled &&
                        p.repulsion.F > 0;
  if (p.beads.layout == "straight" && p.beads.count > 1 && p.beads.gap == 0 && !can_bind)
    err("beads.gap",
        "0 asks for the equilibrium gap, which needs magnetic attraction and repulsion "
        "(both enabled, F0 > 0 and repulsion.F > 0); give a gap > 0");
  if (p.field.omega_is_ratio && p.beads.count < 2)
    err("field.omega_ratio", "needs at least 2 beads (w_c of Eq. 27 is defined for N >= 2)");
  if (p.field.omega_is_ratio && !can_bind)
    err("field.omega_ratio",
        "Eq. 27's w_c needs F0 > 0 and repulsion (for the equilibrium gap); give field.omega");

  const bool rotates = p.field.omega_is_ratio ? p.field.omega_ratio > 0 : p.field.omega > 0;
  if (p.time.rotations > 0 && !rotates)
    err("time.rotations", "the field does not rotate (omega = 0); give time.duration");

  if (model && p.lubrication.enabled) model->validate_lubrication(p, errors);
  if (p.repulsion.enabled && p.repulsion.shifted && p.repulsion.cutoff_ranges < 2)
    err("repulsion.cutoff_ranges", "a shifted force needs a cut-off of at least 2 ranges");
  return errors;
}

}  // namespace magchain
