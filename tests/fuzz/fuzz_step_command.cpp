// libFuzzer harness: the command lines of `magchain step` (app/commands/step_command.cpp)
// as the session reads them (one a line; blank and # lines skipped), and the render
// settings a `render` or `set render.*` command asks of the scenario loader, on a
// scenario of the library's shape (the quick chain). A command's error reply is the
// expected answer; an exception escaping the parser, a crash or a sanitizer report is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "app/commands/step_command.hpp"
#include "app/scenario/scenario_loader.hpp"

namespace {

constexpr const char* kScenario =
    "name = \"quick\"\n[beads]\ncount = 7\n[field]\nomega_ratio = 1.6\n[time]\nrotations = 2\n"
    "[render]\nview = \"fig2\"\nwidth = 320\nheight = 240\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string line(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const magchain::StepCommand c = magchain::parse_step_command(line);
    using K = magchain::StepCommand::Kind;
    if (c.kind == K::Render || c.kind == K::SetRender) {
      try {
        (void)magchain::parse_scenario(kScenario, "quick.toml", c.overrides);
      } catch (const magchain::ScenarioError&) {
      }
    }
  }
  return 0;
}
