#include "app/play/stream_view.hpp"

#include <fmt/core.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "app/scenario/view_overrides.hpp"
#include "engine/model_traits.hpp"

namespace magchain {

Scenario stream_render_scenario(const stream::StreamHeader& h, const std::string& stream_path,
                                const ViewOptions& view, const std::vector<std::string>& overrides) {
  std::vector<std::string> all = overrides;
  for (const auto& s : overrides)
    if (s.rfind("render.", 0) != 0)
      throw std::runtime_error("--set " + s + ": only render.* keys can change (the run is recorded)");
  for (auto& v : view_overrides(view)) all.push_back(std::move(v));
  try {
    return parse_scenario(h.scenario, stream_path + " (scenario of the stream)", all);
  } catch (const ScenarioError& e) {
    std::vector<std::string> named;
    for (const auto& m : e.messages()) named.push_back(name_view_option(m, view, overrides));
    throw ScenarioError(std::move(named));
  }
}

bool stream_render_scenario_or_say(const stream::StreamHeader& h, const std::string& stream_path,
                                   const ViewOptions& view, const std::vector<std::string>& overrides,
                                   Scenario& scenario) {
  try {
    scenario = stream_render_scenario(h, stream_path, view, overrides);
    return true;
  } catch (const ScenarioError& e) {
    for (const auto& m : e.messages()) fmt::print(stderr, "error: {}\n", m);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
  }
  return false;
}

FrameInfo stream_frame_info(const stream::StreamHeader& h) {
  FrameInfo base;
  base.omega_c = h.setup_value("omega_c_eq27", std::numeric_limits<double>::quiet_NaN());
  base.breakup_gap = h.setup_value("breakup_gap", std::numeric_limits<double>::quiet_NaN());
  base.implied_flow = implied_flow_of(h.model);
  const ModelTraits* model = find_model(h.model);  // (the reader refuses unknown models)
  if (model && model->fluid_particles) {
    base.particle_spacing = h.setup_value("dx", 0);
    base.smoothing_length = h.setup_value("h", base.particle_spacing);  // older streams: h = dx
    base.box = Vec3(h.setup_value("box.lx", 0), h.setup_value("box.ly", 0), h.setup_value("box.lz", 0));
  }
  return base;
}

std::unique_ptr<stream::StateStreamReader> open_stream(const std::string& path, bool wait, double timeout,
                                                       const std::atomic<bool>& stop) {
  const auto opened_at = std::chrono::steady_clock::now();
  for (;;) {
    try {
      return std::make_unique<stream::StateStreamReader>(path);
    } catch (const std::exception& e) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_at).count();
      if (!wait || waited > timeout || stop) {
        std::string what = e.what();  // the reader's messages start with the path
        if (what.rfind(path, 0) != 0) what = path + ": " + what;
        if (wait && !stop) what += fmt::format(" (waited {:g} s, --timeout)", timeout);
        throw std::runtime_error(what);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
}

ChainGeometry frame_geometry(const Snapshot& s, const FrameInfo& info) {
  return analyze_chain(s.beads.x, s.beads.radius, s.field_phase, info.breakup_gap);
}

}  // namespace magchain
