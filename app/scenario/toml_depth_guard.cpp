#include "app/scenario/toml_depth_guard.hpp"

namespace magchain {

std::string toml_depth_problem(std::string_view text, std::string_view source) {
  if (text.size() > kMaxScenarioBytes)
    return std::string(source) + ": " + std::to_string(text.size()) +
           " bytes, more than a scenario may have (" + std::to_string(kMaxScenarioBytes) + ")";
  // Dots outside strings and comments are counted between the characters that end a
  // key or a value (= , [ ] { } and the end of a line): a dotted key or table header has
  // one fewer than its segments; a number or a date has at most one.
  enum class In { Text, Basic, Literal, MultiBasic, MultiLiteral, Comment };
  In in = In::Text;
  std::size_t line = 1, dots = 0;
  const std::size_t n = text.size();
  auto at = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    switch (in) {
      case In::Comment:
        if (c == '\n') in = In::Text;
        break;
      case In::Basic:
        if (c == '\\')
          ++i;  // an escaped character (an escaped newline is no TOML; the parser says so)
        else if (c == '"' || c == '\n')
          in = In::Text;
        break;
      case In::Literal:
        if (c == '\'' || c == '\n') in = In::Text;
        break;
      case In::MultiBasic:
        if (c == '\\' && i + 1 < n) {
          if (text[i + 1] == '\n') ++line;
          ++i;
        } else if (at(i, "\"\"\"")) {
          in = In::Text;
          i += 2;
        }
        break;
      case In::MultiLiteral:
        if (at(i, "'''")) {
          in = In::Text;
          i += 2;
        }
        break;
      case In::Text:
        if (c == '#') {
          in = In::Comment;
        } else if (at(i, "\"\"\"")) {
          in = In::MultiBasic;
          i += 2;
        } else if (at(i, "'''")) {
          in = In::MultiLiteral;
          i += 2;
        } else if (c == '"') {
          in = In::Basic;
        } else if (c == '\'') {
          in = In::Literal;
        } else if (c == '.') {
          if (++dots >= kMaxKeySegments)
            return std::string(source) + ":" + std::to_string(line) +
                   ": a dotted key or table header of more than " +
                   std::to_string(kMaxKeySegments) + " segments (refused before parsing)";
        } else if (c == '=' || c == ',' || c == '[' || c == ']' || c == '{' || c == '}' ||
                   c == '\n') {
          dots = 0;
        }
        break;
    }
  }
  return "";
}

}  // namespace magchain
