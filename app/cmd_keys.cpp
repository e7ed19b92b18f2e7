// `magchain keys`: every scenario key with its type, default, unit and range.
#include <fmt/core.h>

#include "app/commands.hpp"
#include "engine/param_schema.hpp"
#include "render/render_settings.hpp"

namespace magchain {

int cmd_keys() {
  const Params defaults;
  for (const auto& s : param_schema()) {
    fmt::print("{:28} {:17} default {:14} {}{}\n", s.key, kind_name(s.kind),
               format_value(s.get(defaults)), s.unit.empty() ? "" : "[" + s.unit + "] ",
               format_range(s));
    fmt::print("{:28} {}\n", "", s.doc);
  }
  const RenderSettings render_defaults;
  for (const auto& k : render_schema()) {
    const ParamSpec& s = k.spec;
    fmt::print("{:28} {:17} default {:14} {}{}\n", s.key, kind_name(s.kind),
               format_value(k.get(render_defaults)), s.unit.empty() ? "" : "[" + s.unit + "] ",
               format_range(s));
    fmt::print("{:28} {}\n", "", s.doc);
  }
  fmt::print("\nExactly one of field.omega / field.omega_ratio and one of time.rotations / "
             "time.duration must be given; --set of one replaces the other.\n");
  return kExitOk;
}

}  // namespace magchain
