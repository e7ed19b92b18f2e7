// `magchain keys`: every scenario key with its type, default, unit and range.
#include <fmt/core.h>

#include <algorithm>

#include "app/commands/commands.hpp"
#include "engine/param_schema.hpp"
#include "render/render_settings.hpp"

namespace magchain {

int cmd_keys() {
  const Params defaults;
  const RenderSettings render_defaults;
  std::size_t width = 0;  // the longest key's, so that the columns line up
  for (const auto& s : param_schema()) width = std::max(width, s.key.size());
  for (const auto& k : render_schema()) width = std::max(width, k.spec.key.size());
  const auto row = [width](const ParamSpec& s, const ParamValue& value) {
    fmt::print("{:{}} {:17} default {:14} {}{}\n", s.key, width, kind_name(s.kind),
               format_value(value), s.unit.empty() ? "" : "[" + s.unit + "] ", format_range(s));
    fmt::print("{:{}} {}\n", "", width, s.doc);
  };
  for (const auto& s : param_schema()) row(s, s.get(defaults));
  for (const auto& k : render_schema()) row(k.spec, k.get(render_defaults));
  fmt::print("\nExactly one of field.omega / field.omega_ratio and one of time.rotations / "
             "time.duration must be given; --set of one replaces the other.\n");
  return kExitOk;
}

}  // namespace magchain
