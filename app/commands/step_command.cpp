#include "app/commands/step_command.hpp"

#include <cmath>

#include "app/scenario/view_overrides.hpp"
#include "engine/param_schema.hpp"
#include "render/render_settings.hpp"

namespace magchain {

namespace {

bool parse_int(const std::string& s, std::int64_t& v) {
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    return used == s.size();
  } catch (...) {
    return false;
  }
}
bool parse_real(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (...) {
    return false;
  }
}

StepCommand invalid(StepCommand c, std::string message) {
  c.kind = StepCommand::Kind::Invalid;
  c.error = std::move(message);
  return c;
}

// Render options of one `render` command, as render.* overrides.
bool render_overrides(const std::vector<std::string>& w, std::size_t from,
                      std::vector<std::string>& out, std::string& error) {
  for (std::size_t i = from; i < w.size(); ++i) {
    const std::string& o = w[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= w.size()) {
        error = "render: " + o + " needs a value";
        return false;
      }
      v = w[++i];
      return true;
    };
    std::string v;
    if (o == "--whole-box")
      out.push_back("render.whole_box=true");
    else if (o == "--no-overlay")
      out.push_back("render.overlay.enabled=false");
    else if (o == "--view" || o == "--colormap") {
      if (!value(v)) return false;
      out.push_back("render." + o.substr(2) + "=" + toml_string(v));
    } else if (o == "--slab" || o == "--extent") {
      if (!value(v)) return false;
      out.push_back("render." + o.substr(2) + "=" + v);
    } else if (o == "--color-max") {
      if (!value(v)) return false;
      out.push_back("render.color_max=" + v);
    } else if (o == "--size") {
      if (!value(v)) return false;
      const auto x = v.find_first_of("xX");
      std::int64_t a = 0, b = 0;
      if (x == std::string::npos || !parse_int(v.substr(0, x), a) ||
          !parse_int(v.substr(x + 1), b)) {
        error = "render: --size " + v + ": expected WxH, e.g. 640x360";
        return false;
      }
      out.push_back("render.width=" + std::to_string(a));
      out.push_back("render.height=" + std::to_string(b));
    } else {
      error = "render: unknown option \"" + o +
              "\" (--view, --size, --slab, --colormap, --color-max, --extent, "
              "--whole-box, --no-overlay)";
      return false;
    }
  }
  return true;
}

StepCommand parse_set(StepCommand c, const std::vector<std::string>& w) {
  if (w.size() != 3) return invalid(std::move(c), "set: expected KEY VALUE");
  c.key = w[1];
  c.value = w[2];
  std::string key = w[1];
  if (key.rfind("field.", 0) == 0) key = key.substr(6);
  if (key == "omega" || key == "omega_ratio") {
    if (!parse_real(w[2], c.number))
      return invalid(std::move(c), "set " + w[1] + ": \"" + w[2] + "\" is not a number");
    c.kind = StepCommand::Kind::SetOmega;
    c.ratio = key == "omega_ratio";
    return c;
  }
  if (w[1].rfind("render.", 0) == 0) {
    if (!find_render_key(w[1]))
      return invalid(std::move(c), "set: unknown key \"" + w[1] + "\" (magchain keys lists them)");
    c.kind = StepCommand::Kind::SetRender;
    c.overrides = {w[1] + "=" + w[2]};
    return c;
  }
  if (find_param(w[1]))
    return invalid(
        std::move(c),
        "set: " + w[1] +
            " cannot be changed during a session (settable: omega, omega_ratio, render.*)");
  return invalid(std::move(c),
                 "set: unknown key \"" + w[1] + "\" (settable: omega, omega_ratio, render.*)");
}

}  // namespace

std::vector<std::string> step_words(const std::string& line, std::string& error) {
  std::vector<std::string> out;
  std::string cur;
  bool in_word = false, quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '\\' && i + 1 < line.size())
        cur += line[++i];
      else if (c == '"')
        quoted = false;
      else
        cur += c;
    } else if (c == '"') {
      quoted = in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      if (in_word) out.push_back(cur);
      cur.clear();
      in_word = false;
    } else {
      cur += c;
      in_word = true;
    }
  }
  if (quoted) error = "unterminated quote";
  if (in_word) out.push_back(cur);
  return out;
}

StepCommand parse_step_command(const std::string& line) {
  using K = StepCommand::Kind;
  StepCommand c;
  std::string err;
  const auto w = step_words(line, err);
  if (!w.empty()) c.name = w[0];
  if (!err.empty()) return invalid(std::move(c), err);
  if (w.empty()) return invalid(std::move(c), "no command (help lists the commands)");
  const std::string& n = w[0];
  auto no_argument = [&](K kind) {
    if (w.size() > 1) return invalid(c, n + ": takes no argument");
    c.kind = kind;
    return c;
  };
  if (n == "step") {
    if (w.size() > 2)
      return invalid(std::move(c), "step: expected at most one argument, the number of steps");
    if (w.size() == 2 && (!parse_int(w[1], c.steps) || c.steps < 0))
      return invalid(std::move(c),
                     "step: \"" + w[1] + "\" is not a number of steps (an integer >= 0)");
    c.kind = K::Step;
    return c;
  }
  if (n == "run-to") {
    if (w.size() != 2) return invalid(std::move(c), "run-to: expected one argument, the time T");
    if (!parse_real(w[1], c.number))
      return invalid(std::move(c), "run-to: \"" + w[1] + "\" is not a time");
    c.kind = K::RunTo;
    return c;
  }
  if (n == "frame") return no_argument(K::Frame);
  if (n == "status") return no_argument(K::Status);
  if (n == "render") {
    if (w.size() < 2) return invalid(std::move(c), "render: expected a PNG path");
    std::string error;
    if (!render_overrides(w, 2, c.overrides, error)) return invalid(std::move(c), error);
    c.path = w[1];
    c.kind = K::Render;
    return c;
  }
  if (n == "set") return parse_set(std::move(c), w);
  if (n == "save") {
    if (w.size() != 2) return invalid(std::move(c), "save: expected a path");
    c.path = w[1];
    c.kind = K::Save;
    return c;
  }
  if (n == "help") {
    c.kind = K::Help;
    return c;
  }
  if (n == "quit" || n == "exit") return no_argument(K::Quit);
  return invalid(std::move(c), "unknown command \"" + n + "\" (help lists the commands)");
}

}  // namespace magchain
