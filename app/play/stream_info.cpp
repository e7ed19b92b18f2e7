#include "app/play/stream_info.hpp"

#include <fmt/core.h>

#include <cmath>

namespace magchain {

using stream::StateStreamReader;
using stream::StreamHeader;

namespace {

std::string storage_text(const StreamHeader& h) {
  std::string s = stream::fluid_storage_name(h.fluid);
  if (h.fluid == stream::FluidStorage::Slice)
    s += fmt::format(" |y - {:g}| <= {:g}", h.slice_y0, 0.5 * h.slice_thickness);
  if (h.fluid != stream::FluidStorage::None)
    s += h.lossy() ? fmt::format(", lossy (positions to {:g}, velocities to {:g}; 0 = float32)",
                                 h.quantum_x, h.quantum_v)
                   : ", float32 (lossless)";
  return s;
}

}  // namespace

nlohmann::json info_json(const StateStreamReader& r) {
  const StreamHeader& h = r.header();
  nlohmann::json j;
  j["path"] = r.path();
  j["bytes"] = r.file_size();
  j["version"] = h.version;
  j["indexed"] = r.indexed();
  j["model"] = h.model;
  j["beads"] = h.bead_count;
  j["fluid_particles"] = h.fluid_particles;
  j["fluid_storage"] = stream::fluid_storage_name(h.fluid);
  j["slice_thickness"] = h.slice_thickness;
  j["slice_y0"] = h.slice_y0;
  j["lossy"] = h.lossy();
  j["quantum_x"] = h.quantum_x;
  j["quantum_v"] = h.quantum_v;
  nlohmann::json setup = nlohmann::json::object();
  for (const auto& [k, v] : h.setup)
    setup[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  j["setup"] = setup;
  nlohmann::json bp = nlohmann::json::array();
  for (const auto& b : h.bead_particles) bp.push_back(b.size());
  j["bead_particles"] = bp;
  j["warnings"] = r.warnings();
  nlohmann::json idx = nlohmann::json::array();
  for (std::size_t k = 0; k < r.frames(); ++k) {
    const auto& e = r.entries()[k];
    idx.push_back({{"frame", k},
                   {"offset", e.offset},
                   {"bytes", e.size},
                   {"t", e.t},
                   {"step", e.step},
                   {"checkpoint", (e.flags & stream::kHasCheckpoint) != 0}});
  }
  j["frames"] = idx;
  j["scenario"] = h.scenario;
  return j;
}

void print_info(const StateStreamReader& r) {
  const StreamHeader& h = r.header();
  fmt::print("stream: {} ({} bytes)\n", r.path(), r.file_size());
  fmt::print("format: version {}, {}\n", h.version,
             r.indexed() ? "closed (seek index present)"
                         : "not closed (no index: frames found by scanning)");
  fmt::print("model: {}, {} beads, {} fluid particles\n", h.model, h.bead_count, h.fluid_particles);
  fmt::print("fluid stored: {}\n", storage_text(h));
  std::string setup;
  for (const auto& [k, v] : h.setup)
    setup += fmt::format("{}{} = {:.10g}", setup.empty() ? "" : ", ", k, v);
  fmt::print("setup: {}\n", setup);
  if (!h.bead_particles.empty()) {
    std::size_t total = 0;
    for (const auto& b : h.bead_particles) total += b.size();
    fmt::print("bead particles: {} in {} beads\n", total, h.bead_particles.size());
  }
  std::size_t checkpoints = 0;
  for (const auto& e : r.entries()) checkpoints += (e.flags & stream::kHasCheckpoint) ? 1 : 0;
  if (r.frames() > 0)
    fmt::print("frames: {} (t = {:.6g} .. {:.6g}, steps {} .. {}), {} with a checkpoint\n",
               r.frames(), r.entries().front().t, r.entries().back().t, r.entries().front().step,
               r.entries().back().step, checkpoints);
  else
    fmt::print("frames: 0\n");
  fmt::print("index:\n  {:>7} {:>12} {:>9} {:>14} {:>10}  checkpoint\n", "frame", "offset", "bytes",
             "t", "step");
  for (std::size_t k = 0; k < r.frames(); ++k) {
    const auto& e = r.entries()[k];
    fmt::print("  {:>7} {:>12} {:>9} {:>14.8g} {:>10}  {}\n", k, e.offset, e.size, e.t, e.step,
               (e.flags & stream::kHasCheckpoint) ? "yes" : "-");
  }
  fmt::print("scenario:\n");
  std::size_t start = 0;
  while (start < h.scenario.size()) {
    const std::size_t end = h.scenario.find('\n', start);
    fmt::print("  {}\n", h.scenario.substr(
                             start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

}  // namespace magchain
