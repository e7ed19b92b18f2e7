// `magchain chart CSV --plot PNG`: draws the series of a CSV file as one chart, through the
// same renderer as `theory --plot` (render/chart.hpp). For figures assembled from several
// commands' output (scripts/reproduce.sh fig5, fig6). The CSV (docs/formats.md):
//   series,style,x,y,y_low,y_high
//   Eq. 27,line,4,0.0123,,
//   rpy model (sweep bracket),points,4,0.0161,0.0160,0.0162
// one row per point, series in the order they first appear (their legend order), style
// "line", "points" or "both" (set by a series' first row); y_low and y_high empty or both
// given (an error bar). Lines starting with '#' are comments. Labels hold no commas.
#include <fmt/core.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "app/commands/commands.hpp"
#include "app/report/frequency_charts.hpp"

namespace magchain {

namespace {

// Distinct colours, in the order series appear.
constexpr std::array<std::array<std::uint8_t, 3>, 12> kPalette{{{214, 39, 40},
                                                                {44, 160, 44},
                                                                {31, 119, 180},
                                                                {148, 103, 189},
                                                                {20, 20, 20},
                                                                {255, 127, 14},
                                                                {23, 190, 207},
                                                                {140, 86, 75},
                                                                {227, 119, 194},
                                                                {140, 140, 40},
                                                                {127, 127, 127},
                                                                {0, 80, 160}}};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A number of the CSV ("nan" allowed: a gap in a line); false when it is not one.
bool number(const std::string& s, double& x) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

struct ChartCsvError {
  std::string message;
};

std::vector<ChartSeries> read_chart_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ChartCsvError{path + ": cannot open"};
  std::vector<ChartSeries> series;
  std::map<std::string, std::size_t> index;
  std::string line;
  int line_no = 0;
  bool header = false;
  auto fail = [&](const std::string& what) {
    return ChartCsvError{fmt::format("{}:{}: {}", path, line_no, what)};
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    if (!header) {
      if (line != "series,style,x,y,y_low,y_high")
        throw fail("expected the header series,style,x,y,y_low,y_high, got \"" + line + "\"");
      header = true;
      continue;
    }
    if (f.size() != 6) throw fail(fmt::format("expected 6 fields, got {}", f.size()));
    if (f[0].empty()) throw fail("empty series label");
    if (f[1] != "line" && f[1] != "points" && f[1] != "both")
      throw fail("style \"" + f[1] + "\": expected line, points or both");
    double x = 0, y = 0, lo = 0, hi = 0;
    if (!number(f[2], x) || !std::isfinite(x))
      throw fail("x \"" + f[2] + "\" is not a finite number");
    if (!number(f[3], y)) throw fail("y \"" + f[3] + "\" is not a number");
    const bool bar = !f[4].empty() || !f[5].empty();
    if (bar && (!number(f[4], lo) || !number(f[5], hi)))
      throw fail("y_low and y_high must both be numbers, or both empty");
    auto it = index.find(f[0]);
    if (it == index.end()) {
      ChartSeries s;
      s.label = f[0];
      s.rgb = kPalette[series.size() % kPalette.size()];
      s.line = f[1] != "points";
      s.markers = f[1] != "line";
      it = index.emplace(f[0], series.size()).first;
      series.push_back(std::move(s));
    }
    ChartSeries& s = series[it->second];
    if (!s.x.empty() && bar != !s.y_low.empty())
      throw fail("series \"" + f[0] + "\" mixes rows with and without error bars");
    s.x.push_back(x);
    s.y.push_back(y);
    if (bar) {
      s.y_low.push_back(lo);
      s.y_high.push_back(hi);
    }
  }
  if (!header) throw ChartCsvError{path + ": no header line (series,style,x,y,y_low,y_high)"};
  if (series.empty()) throw ChartCsvError{path + ": no rows"};
  return series;
}

}  // namespace

int cmd_chart(const ChartOptions& o) {
  if (const std::string problem = chart_request_problem(o.plot, o.plot_size); !problem.empty()) {
    fmt::print(stderr, "error: {}\n", problem);
    return kExitBadInput;
  }
  Chart c;
  try {
    c.series = read_chart_csv(o.csv);
  } catch (const ChartCsvError& e) {
    fmt::print(stderr, "error: {}\n", e.message);
    return kExitBadInput;
  }
  c.title = o.title;
  c.x_label = o.x_label;
  c.y_label = o.y_label;
  c.log_y = o.log_y;
  c.integer_x = o.integer_x;
  c.y_top = o.y_top;
  try {
    write_chart(c, o.plot_size, o.plot);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: --plot {}: {}\n", o.plot, e.what());
    return kExitFailure;
  }
  std::size_t points = 0;
  for (const auto& s : c.series) points += s.x.size();
  fmt::print(stderr, "chart: {} ({} series, {} points, {})\n", o.plot, c.series.size(), points,
             o.plot_size);
  return kExitOk;
}

}  // namespace magchain
