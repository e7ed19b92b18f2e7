#include "app/record/run_output.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/io/output_file.hpp"
#include "engine/model_traits.hpp"
#include "engine/theory.hpp"
#include "engine/units.hpp"

namespace magchain {

namespace {
// The path, once it names a regular file (created or truncated; refused by name when a
// FIFO, socket, device or folder stands there), for the std::ofstream that opens it next.
const std::string& checked_output(const std::string& path, bool append) {
  prepare_output_file(path, append ? OutputMode::Append : OutputMode::Truncate);
  return path;
}
}  // namespace

void flush_or_throw(std::ofstream& out, const std::string& path) {
  errno = 0;
  out.flush();
  if (!out)
    throw std::runtime_error(path + ": cannot write" +
                             (errno ? std::string(": ") + std::strerror(errno) : ""));
}

const char* series_header() {
  return "t,step,field_angle,central_angle,chain_lag,end_lag,max_gap,min_gap,fragments,"
         "breakups,reattachments,substeps";
}

CsvFile::CsvFile(const std::string& path, bool append, const std::string& header)
    : path_(path), out_(checked_output(path, append), append ? std::ios::app : std::ios::trunc) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  if (!append) out_ << header << '\n';
}

SeriesWriter::SeriesWriter(const std::string& path, bool append)
    : CsvFile(path, append, series_header()) {}

namespace {
// NaN (undefined, e.g. the central angle of a broken chain) is an empty field.
// The shortest text that reads back as the same double: a resumed run's theta(t) plot, read
// back from here, is then the uninterrupted run's to the bit.
std::string cell(double x) { return std::isfinite(x) ? fmt::format("{}", x) : ""; }

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}
}  // namespace

void SeriesWriter::write(const ChainSample& s, std::int64_t substeps) {
  const auto& g = s.geometry;
  out_ << cell(s.t) << ',' << s.step << ',' << cell(s.field_angle) << ',' << cell(g.central_angle)
       << ',' << cell(g.chain_lag) << ',' << cell(g.end_lag) << ',' << cell(g.max_gap) << ','
       << cell(g.min_gap) << ',' << g.fragments << ',' << s.breakups << ',' << s.reattachments
       << ',' << substeps << '\n';
}

const char* fluid_series_header() {
  return "t,step,kinetic_energy,max_speed,density_error_max,density_error_rms,momentum_x,"
         "momentum_y,momentum_z";
}

FluidSeriesWriter::FluidSeriesWriter(const std::string& path, bool append)
    : CsvFile(path, append, fluid_series_header()) {}

void FluidSeriesWriter::write(double t, std::int64_t step, const FluidSummary& f) {
  out_ << cell(t) << ',' << step << ',' << cell(f.kinetic_energy) << ',' << cell(f.max_speed) << ','
       << cell(f.density_error_max) << ',' << cell(f.density_error_rms) << ','
       << cell(f.momentum.x()) << ',' << cell(f.momentum.y()) << ',' << cell(f.momentum.z())
       << '\n';
}

namespace {
// bonds.csv's header: t, then lag_k and gap_k of each of the chain's bonds.
std::string bond_header(int bonds) {
  std::string h = "t";
  for (int k = 1; k <= bonds; ++k) h += ",lag_" + std::to_string(k);
  for (int k = 1; k <= bonds; ++k) h += ",gap_" + std::to_string(k);
  return h;
}
}  // namespace

BondWriter::BondWriter(const std::string& path, int beads, bool append)
    : CsvFile(path, append, bond_header(std::max(0, beads - 1))), bonds_(std::max(0, beads - 1)) {}

void BondWriter::write(const ChainSample& s) {
  const auto& g = s.geometry;
  const bool intact = static_cast<int>(g.bond_lags.size()) == bonds_;
  out_ << cell(s.t);
  for (int k = 0; k < bonds_; ++k) out_ << ',' << (intact ? cell(g.bond_lags[k]) : "");
  for (int k = 0; k < bonds_; ++k) out_ << ',' << (intact ? cell(g.bond_gaps[k]) : "");
  out_ << '\n';
}

nlohmann::json warnings_json(const StepStats& s) {
  return {{"overlap_steps", s.overlap_steps},
          {"repulsion_clamp_steps", s.clamp_steps},
          {"min_gap_steps", s.min_gap_steps},
          {"no_slip_limiter_steps", s.limiter_steps},
          {"no_slip_limited_particles", s.limited_rows},
          {"split_steps", s.split_steps},
          {"forced_substeps", s.forced_substeps}};
}

std::string warnings_line(const StepStats& s) {
  std::string parts;
  auto add = [&](std::int64_t n, const std::string& text) {
    if (n != 0) parts += (parts.empty() ? "" : "; ") + text;
  };
  add(s.overlap_steps, fmt::format("beads overlapped at the end of {} of {} steps", s.overlap_steps,
                                   s.counted_steps));
  add(s.clamp_steps,
      fmt::format(
          "the repulsion was taken at its clamped gap (a pair at or inside contact) in {} steps",
          s.clamp_steps));
  add(s.min_gap_steps,
      fmt::format("a lubricated gap was below lubrication.min_gap in {} steps", s.min_gap_steps));
  add(s.limiter_steps,
      fmt::format("the no-slip stability limiter acted in {} steps ({} particle evaluations)",
                  s.limiter_steps, s.limited_rows));
  add(s.split_steps, fmt::format("{} steps were split by the pairs' stiffness ({} extra substeps)",
                                 s.split_steps, s.forced_substeps));
  return parts.empty() ? "" : "  warnings: " + parts + "\n";
}

nlohmann::json run_summary(const Simulation& sim, const ChainRunResult& r, double wall,
                           bool interrupted) {
  const Params& p = sim.params();
  const RunSetup& s = sim.setup();
  nlohmann::json j;
  j["scenario"] = p.name;
  j["model"] = sim.model_name();
  j["dynamics"] = run_dynamics(p);
  j["N"] = p.beads.count;
  j["omega"] = s.omega;
  j["omega_c_eq27"] = number_or_null(s.omega_c_eq27);
  j["omega_ratio"] = number_or_null(s.omega / s.omega_c_eq27);
  j["equilibrium_gap"] = number_or_null(s.equilibrium_gap);
  j["breakup_gap"] = r.threshold;
  j["broke"] = r.broke;
  j["first_breakup_time"] = number_or_null(r.first_breakup_time);
  // The bond is known when an intact chain broke (a break of a chain already in pieces
  // names none): 1-based, else null.
  const bool bond_known = r.broke && r.first_breakup_bond > 0;
  j["first_breakup_bond"] =
      bond_known ? nlohmann::json(r.first_breakup_bond) : nlohmann::json(nullptr);
  j["first_breakup_beads"] =
      bond_known ? nlohmann::json(r.first_breakup_beads) : nlohmann::json(nullptr);
  j["first_breakup_central"] =
      bond_known
          ? nlohmann::json(BreakupTracker::is_central_bond(r.first_breakup_bond, p.beads.count))
          : nlohmann::json(nullptr);
  j["breakups"] = r.breakups;
  j["reattachments"] = r.reattachments;
  j["steady_phase_lag"] = number_or_null(r.steady_phase_lag);
  j["steady_central_angle"] = number_or_null(r.steady_central_angle);
  j["eq20_phase_lag"] = std::isfinite(s.omega_c_eq27) && s.omega_c_eq27 > 0
                            ? number_or_null(theory::steady_phase_lag(s.omega, s.omega_c_eq27))
                            : nlohmann::json(nullptr);
  j["theta_c"] = std::acos(1 / std::sqrt(3.0));
  j["steps"] = r.steps;
  j["t"] = r.t;
  j["t_end"] = s.t_end;
  j["dt"] = s.dt;
  j["dt_auto"] = s.dt_auto;
  j["substeps"] = sim.stats().substeps;
  j["max_substeps_per_step"] = sim.stats().max_substeps;
  j["lubrication_sweeps"] = sim.stats().sweeps;
  j["unconverged_sweep_steps"] = sim.stats().unconverged;
  j["warnings"] = warnings_json(sim.stats());
  j["wall_seconds"] = wall;
  j["steps_per_second"] = wall > 0 ? static_cast<double>(r.steps) / wall : 0.0;
  j["completed"] = r.completed;
  j["interrupted"] = interrupted;
  j["error"] = r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  auto& events = j["events"] = nlohmann::json::array();
  for (const auto& e : r.events) {
    if (events.size() >= 10000) break;
    nlohmann::json ev{{"t", e.t}, {"fragments", e.fragments}};
    ev["kind"] = e.kind == ChainEvent::Breakup ? "breakup" : "reattachment";
    if (e.kind == ChainEvent::Breakup && e.bond > 0) {
      ev["bond"] = e.bond;
      ev["beads"] = e.beads;
    }
    events.push_back(ev);
  }
  if (const auto f = sim.fluid_summary()) {
    j["fluid"] = {{"particles", f->particles},
                  {"kinetic_energy", f->kinetic_energy},
                  {"max_speed", f->max_speed},
                  {"density_error_max", f->density_error_max},
                  {"momentum", {f->momentum.x(), f->momentum.y(), f->momentum.z()}},
                  {"simd", f->simd}};
  }
  if (p.units.given) {
    const units::Physical phys{p.units.B0, p.units.a, p.units.chi, p.units.f, p.units.eta};
    const auto c = units::convert(phys, p.magnetic.F0, p.fluid.viscosity);
    j["physical"] = {{"F0_N", c.F0_N},
                     {"time_unit_s", c.time_unit_s},
                     {"omega_rad_s", units::to_rad_per_s(s.omega, c)},
                     {"omega_hz", units::to_hz(s.omega, c)},
                     {"omega_c_eq27_rad_s", number_or_null(units::to_rad_per_s(s.omega_c_eq27, c))},
                     {"omega_c_eq27_hz", number_or_null(units::to_hz(s.omega_c_eq27, c))}};
  }
  return j;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  require_regular_or_absent(path);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(checked_output(tmp, false), std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  rename_output(tmp, path);
}

void remove_numbered_frames(const std::string& dir, const std::string& extension,
                            std::int64_t from) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    // (frame_NNNNNN.png.part: a frame that was being written when its run was killed)
    const bool part = name.size() > extension.size() + 5 &&
                      name.compare(name.size() - 5, 5, ".part") == 0 &&
                      fs::path(name.substr(0, name.size() - 5)).extension() == extension;
    if (name.rfind("frame_", 0) != 0 || (e.path().extension() != extension && !part)) continue;
    if (from > 0 && std::strtoll(name.c_str() + 6, nullptr, 10) < from) continue;
    fs::remove(e.path(), ec);
  }
}

}  // namespace magchain
