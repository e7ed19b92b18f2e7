#include "app/view_overrides.hpp"

#include <fmt/core.h>

#include <cmath>
#include <regex>
#include <stdexcept>

namespace magchain {

std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::vector<std::string> view_overrides(const ViewOptions& o) {
  std::vector<std::string> v;
  if (!o.size.empty()) {
    static const std::regex wxh(R"(\s*(-?[0-9]+)\s*[xX]\s*(-?[0-9]+)\s*)");
    std::smatch m;
    if (!std::regex_match(o.size, m, wxh))
      throw std::runtime_error("--size " + o.size + ": expected WxH, e.g. 1280x720 (render.width x render.height)");
    v.push_back("render.width=" + m[1].str());
    v.push_back("render.height=" + m[2].str());
  }
  if (!o.view.empty()) v.push_back("render.view=" + toml_string(o.view));
  if (!o.colormap.empty()) v.push_back("render.colormap=" + toml_string(o.colormap));
  if (!std::isnan(o.slab)) v.push_back(fmt::format("render.slab={}", o.slab));
  if (!std::isnan(o.color_max)) v.push_back(fmt::format("render.color_max={}", o.color_max));
  if (o.whole_box) v.push_back("render.whole_box=true");
  if (o.no_overlay) v.push_back("render.overlay.enabled=false");
  return v;
}

}  // namespace magchain
