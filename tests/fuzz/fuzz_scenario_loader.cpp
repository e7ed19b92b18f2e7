// libFuzzer harness: the scenario loader (app/scenario/scenario_loader.cpp) on TOML text
// and --set pairs, then the run's resolution and memory check (engine/simulation.cpp,
// engine/memory_estimate.cpp), as `magchain run FILE --set ...` does before it builds a
// model. Input: the TOML text, optionally followed by a line "%%" and one KEY=VALUE
// override a line. A refusal (ScenarioError, ParamException) is the expected answer to
// bad input; anything else escaping (another exception, a crash, a sanitizer report) is
// a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "app/scenario/scenario_loader.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/param_schema.hpp"
#include "engine/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::string_view text = all;
  std::vector<std::string> overrides;
  if (const std::size_t cut = all.find("\n%%\n"); cut != std::string_view::npos) {
    text = all.substr(0, cut + 1);
    std::string_view rest = all.substr(cut + 4);
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      overrides.emplace_back(rest.substr(0, nl));
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    }
  }
  try {
    const magchain::Scenario sc = magchain::parse_scenario(text, "fuzz.toml", overrides);
    magchain::resolve_run(sc.params);
    magchain::check_memory(sc.params);
  } catch (const magchain::ScenarioError&) {
  } catch (const magchain::ParamException&) {
  }
  return 0;
}
