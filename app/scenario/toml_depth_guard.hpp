// Refuses TOML text that toml++ cannot parse safely, before it is parsed: a dotted key
// or a table header of tens of thousands of segments (`x.x.x....x = 1`) makes the
// parser recurse once per segment and overflow the stack, and a huge file is no
// scenario. The scan knows TOML's strings and comments, so dots in them do not count.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace magchain {

// The most segments a dotted key or table header may have (the deepest key of the
// schema has 3), and the largest scenario text accepted, in bytes.
inline constexpr std::size_t kMaxKeySegments = 64;
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;

// "" when the text is within both bounds, else the reason, naming `source` and the
// line ("SOURCE:LINE: ...").
std::string toml_depth_problem(std::string_view text, std::string_view source);

}  // namespace magchain
