// Loads a scenario (TOML, toml++) into Params, strictly: unknown keys, wrong types,
// out-of-range and inconsistent values are refused, each message naming the source,
// line and key path. `--set key=value` overrides apply on top, before checking.
// The physics keys come from engine/param_schema, the `[render]` keys from
// render/render_settings (the engine knows nothing of pixels).
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/param_schema.hpp"
#include "engine/params.hpp"
#include "render/render_settings.hpp"

namespace magchain {

class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

struct Scenario {
  Params params;
  RenderSettings render;  // the [render] table (keys in render/render_settings.cpp)
  std::string source;     // file path, or the name given for text
  std::string effective;  // the scenario with overrides applied, as TOML text, naming
                          // every key (those not given at the value they took)
  std::vector<std::string> defaulted;  // "key = value" of the keys not given
};

// A scenario name without a path (e.g. "quick") is looked up in the installed
// scenario library (share/magchain/scenarios, render/data_dir.hpp: assets/scenarios of
// the source tree, copied by the build and installed). Throws ScenarioError.
std::string resolve_scenario_path(const std::string& name_or_path);
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(std::string_view text, std::string_view source,
                        const std::vector<std::string>& overrides = {});

// The key of an override "key=value" (spaces around it dropped; the whole text when it
// has no '=').
std::string override_key(const std::string& kv);

// The message of a refused parameter, named where its value came from: "--set key: ..."
// when one of the overrides (key=value) sets it, else "SOURCE: key: ..." (the scenario
// file, or the saved state).
std::string param_error_message(const std::string& source, const std::vector<std::string>& overrides,
                                const ParamException& e);

// The scenario of all defaults (no file): only valid once the required keys are set.
Scenario default_scenario(const std::vector<std::string>& overrides);

}  // namespace magchain
