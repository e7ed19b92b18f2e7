#include "app/scenario/view_overrides.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <regex>
#include <stdexcept>

#include "app/scenario/scenario_loader.hpp"

namespace magchain {

std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

bool parse_wxh(const std::string& text, int& w, int& h) {
  static const std::regex wxh(R"(\s*(-?[0-9]+)\s*[xX]\s*(-?[0-9]+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, wxh)) return false;
  // Too many digits for an int: the largest int, which every range check refuses.
  auto to_int = [](const std::string& digits) {
    const long long v = std::strtoll(digits.c_str(), nullptr, 10);
    return static_cast<int>(std::clamp<long long>(v, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  };
  w = to_int(m[1].str());
  h = to_int(m[2].str());
  return true;
}

std::vector<std::string> view_overrides(const ViewOptions& o) {
  std::vector<std::string> v;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    if (!parse_wxh(o.size, w, h))
      throw std::runtime_error("--size " + o.size + ": expected WxH, e.g. 1280x720 (render.width x render.height)");
    v.push_back(fmt::format("render.width={}", w));
    v.push_back(fmt::format("render.height={}", h));
  }
  if (!o.view.empty()) v.push_back("render.view=" + toml_string(o.view));
  if (!o.colormap.empty()) v.push_back("render.colormap=" + toml_string(o.colormap));
  if (!std::isnan(o.slab)) v.push_back(fmt::format("render.slab={}", o.slab));
  if (!std::isnan(o.color_max)) v.push_back(fmt::format("render.color_max={}", o.color_max));
  if (o.whole_box) v.push_back("render.whole_box=true");
  if (o.no_overlay) v.push_back("render.overlay.enabled=false");
  return v;
}

std::string name_view_option(const std::string& message, const ViewOptions& o,
                             const std::vector<std::string>& user_overrides) {
  std::vector<std::pair<std::string, std::string>> options;  // key, option as typed
  if (!o.size.empty()) {
    options.emplace_back("render.width", "--size " + o.size);
    options.emplace_back("render.height", "--size " + o.size);
  }
  if (!o.view.empty()) options.emplace_back("render.view", "--view " + o.view);
  if (!o.colormap.empty()) options.emplace_back("render.colormap", "--colormap " + o.colormap);
  if (!std::isnan(o.slab)) options.emplace_back("render.slab", fmt::format("--slab {}", o.slab));
  if (!std::isnan(o.color_max)) options.emplace_back("render.color_max", fmt::format("--color-max {}", o.color_max));
  for (const auto& [key, option] : options) {
    const std::string prefix = "--set " + key + ":";
    if (message.rfind(prefix, 0) != 0) continue;
    for (const auto& kv : user_overrides)
      if (override_key(kv) == key) return message;  // the user's own --set
    return option + ": " + key + ":" + message.substr(prefix.size());
  }
  return message;
}

}  // namespace magchain
