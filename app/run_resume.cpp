#include "app/run_resume.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace magchain {

std::int64_t samples_through(const RunSetup& s, std::int64_t step) {
  std::int64_t n = step / s.sample_every + 1;
  if (step == s.steps && step % s.sample_every != 0) ++n;
  return n;
}

void keep_csv_rows(const std::string& path, std::int64_t rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open it to continue the run");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // Header + rows lines, each ending in '\n'.
  std::size_t end = 0;
  for (std::int64_t line = 0; line <= rows; ++line) {
    const std::size_t nl = text.find('\n', end);
    if (nl == std::string::npos)
      throw std::runtime_error(path + ": has " + std::to_string(line > 0 ? line - 1 : 0) +
                               " complete rows, the checkpoint needs " + std::to_string(rows) +
                               " (continue into a new folder with --out)");
    end = nl + 1;
  }
  in.close();
  std::error_code ec;
  std::filesystem::resize_file(path, end, ec);
  if (ec) throw std::runtime_error(path + ": cannot cut it back to the checkpoint: " + ec.message());
}

}  // namespace magchain
