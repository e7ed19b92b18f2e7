// The view options shared by `run` and `play` (--view --size --colormap --slab
// --color-max --whole-box --no-overlay) as overrides of render.* keys, so that they
// are checked like the scenario's own keys.
#pragma once
#include <string>
#include <vector>

#include "app/commands/commands.hpp"

namespace magchain {

// Throws std::runtime_error for a malformed --size.
std::vector<std::string> view_overrides(const ViewOptions& o);

// "WxH" (spaces allowed, x or X) into w and h; false when it is not of that form. The
// numbers may be out of any range: the caller checks them.
bool parse_wxh(const std::string& text, int& w, int& h);

std::string toml_string(const std::string& s);  // a TOML basic string

// The loader names a bad override "--set KEY: ..."; for a render.* key that a view option
// set (and the user's own --set did not), the message names that option instead, e.g.
// "--size 0x720: render.width: must be ...".
std::string name_view_option(const std::string& message, const ViewOptions& o,
                             const std::vector<std::string>& user_overrides);

}  // namespace magchain
