#include "render/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace magchain {

std::string data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("MAGCHAIN_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec) return "";
  // The executable's folder, then up to three of its ancestors (test programs sit in
  // build/tests/<group>/).
  fs::path dir = exe.parent_path();
  for (int up = 0; up < 4 && !dir.empty(); ++up) {
    const fs::path candidate = dir.parent_path() / "share" / "magchain";
    if (fs::is_directory(candidate / "shaders", ec)) return candidate.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return "";
}

std::string data_path(const std::string& sub) {
  static const std::string dir = data_dir();
  return dir.empty() ? sub : dir + "/" + sub;
}

}  // namespace magchain
