// Whole files as text, for the tests that run the program and read what it wrote.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace magchain::test {

// The file's bytes (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace magchain::test
