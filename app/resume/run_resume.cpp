#include "app/resume/run_resume.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/io/state_stream_reader.hpp"

namespace magchain {

std::int64_t samples_through(const RunSetup& s, std::int64_t step) {
  std::int64_t n = step / s.sample_every + 1;
  if (step == s.steps && step % s.sample_every != 0) ++n;
  return n;
}

std::size_t csv_rows_end(const std::string& path, std::int64_t rows) {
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
  return end;
}

void keep_csv_rows(const std::string& path, std::int64_t rows) {
  const std::size_t end = csv_rows_end(path, rows);
  std::error_code ec;
  std::filesystem::resize_file(path, end, ec);
  if (ec) throw std::runtime_error(path + ": cannot cut it back to the checkpoint: " + ec.message());
}

void check_kept_frames(const std::string& path, std::size_t frames) {
  stream::StateStreamReader r(path);
  for (std::size_t k = 0; k < frames && k < r.frames(); ++k) {
    try {
      r.read(k);
    } catch (const stream::StreamError& e) {
      throw std::runtime_error(path + ": " + e.what() + "; resuming in place would keep it (resume into a new "
                               "folder with --out: its stream starts at the checkpoint)");
    }
  }
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A field of series.csv: a number, or NaN for an empty field; false if neither.
bool parse_cell(const std::string& c, double& x) {
  if (c.empty()) {
    x = std::nan("");
    return true;
  }
  char* end = nullptr;
  errno = 0;
  x = std::strtod(c.c_str(), &end);
  return errno == 0 && end == c.c_str() + c.size();
}

}  // namespace

std::vector<std::pair<double, double>> read_theta_history(const std::string& path,
                                                          std::int64_t rows) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return {};
  const auto header = split_csv(line);
  std::size_t ct = header.size(), ca = header.size();
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == "t") ct = k;
    if (header[k] == "central_angle") ca = k;
  }
  if (ct == header.size() || ca == header.size()) return {};
  std::vector<std::pair<double, double>> out;
  out.reserve(static_cast<std::size_t>(std::max<std::int64_t>(rows, 0)));
  while (static_cast<std::int64_t>(out.size()) < rows && std::getline(in, line)) {
    const auto cells = split_csv(line);
    double t = 0, theta = 0;
    if (cells.size() <= std::max(ct, ca) || !parse_cell(cells[ct], t) || !parse_cell(cells[ca], theta))
      return {};
    out.emplace_back(t, theta);
  }
  if (static_cast<std::int64_t>(out.size()) < rows) return {};
  return out;
}

}  // namespace magchain
