#include "app/report/frequency_charts.hpp"

#include <filesystem>
#include <stdexcept>

#include "app/scenario/view_overrides.hpp"
#include "render/image.hpp"

namespace magchain {

namespace {

// The paper's Fig. 5 colours where it has the model: its own (Eq. 27 / 37) red and
// 0th order (Eq. 21 / 36) green, Franke blue, Gao purple, Petousis black.
constexpr std::array<std::uint8_t, 3> kRed{214, 39, 40}, kGreen{44, 160, 44}, kBlue{31, 119, 180},
    kPurple{148, 103, 189}, kBlack{20, 20, 20}, kOlive{140, 140, 40};

ChartSeries line(std::string label, std::array<std::uint8_t, 3> rgb) {
  ChartSeries s;
  s.label = std::move(label);
  s.rgb = rgb;
  return s;
}

// w_c against N, on a log axis.
Chart frequency_axes(std::string title) {
  Chart c;
  c.title = std::move(title);
  c.x_label = "N (beads)";
  c.y_label = "w_c (dimensionless)";
  c.log_y = true;
  c.integer_x = true;
  return c;
}

}  // namespace

Chart theory_chart(const std::vector<theory::CriticalFrequencies>& rows, const std::string& subtitle) {
  Chart c = frequency_axes("Critical frequency of a chain of N beads: " + subtitle);
  ChartSeries e27 = line("Eq. 27 (lubrication)", kRed), e21 = line("Eq. 21 (drag only)", kGreen),
              e36 = line("Eq. 36 (touching beads)", kOlive), e33 = line("Eq. 33 (Franke et al.)", kBlue),
              e34 = line("Eq. 34 (Gao et al.)", kPurple), e35 = line("Eq. 35 (Petousis et al.)", kBlack);
  for (const auto& r : rows) {
    const double n = r.N;
    for (auto* s : {&e27, &e21, &e36, &e33, &e34, &e35}) s->x.push_back(n);
    e27.y.push_back(r.eq27);
    e21.y.push_back(r.eq21);
    e36.y.push_back(r.eq36);
    e33.y.push_back(r.eq33);
    e34.y.push_back(r.eq34);
    e35.y.push_back(r.eq35);
  }
  c.series = {e27, e21, e36, e33, e34, e35};
  return c;
}

Chart sweep_chart(const std::vector<CriticalSweepResult>& results, const std::string& subtitle) {
  Chart c = frequency_axes("Simulated critical frequency against Eq. 27: " + subtitle);
  ChartSeries theory = line("Eq. 27", kRed);
  ChartSeries sim = line("simulated (bisection bracket)", kBlue);
  sim.line = false;
  sim.markers = true;
  for (const auto& r : results) {
    const double n = r.N;
    theory.x.push_back(n);
    theory.y.push_back(r.omega_c_eq27);
    sim.x.push_back(n);
    const bool found = r.error.empty();
    sim.y.push_back(found ? r.omega_c_sim : NAN);
    sim.y_low.push_back(found ? r.lo * r.omega_c_eq27 : NAN);
    sim.y_high.push_back(found ? r.hi * r.omega_c_eq27 : NAN);
  }
  c.series = {theory, sim};
  return c;
}

std::string chart_request_problem(const std::string& path, const std::string& size) {
  namespace fs = std::filesystem;
  int w = 0, h = 0;
  if (!parse_wxh(size, w, h)) return "--plot-size " + size + ": expected WxH, e.g. 1280x720";
  if (w < 64 || h < 64 || w > 8192 || h > 8192)
    return "--plot-size " + size + ": each side must be 64 .. 8192 pixels";
  const fs::path p(path);
  std::error_code ec;
  if (!p.has_filename() || fs::is_directory(p, ec)) return "--plot " + path + ": names a folder, not a file";
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) return "--plot " + path + ": the folder " + dir.string() + " does not exist";
  return "";
}

void write_chart(const Chart& chart, const std::string& size, const std::string& path) {
  int w = 0, h = 0;
  if (!parse_wxh(size, w, h)) throw std::invalid_argument(size + ": expected WxH, e.g. 1280x720");
  write_png(path, render_chart(chart, w, h));
}

}  // namespace magchain
