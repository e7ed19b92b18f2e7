// Charts (render/chart.hpp, `theory --plot`, `sweep --plot`): a stored reference picture,
// the log axis against its definition (a factor of ten is the same height everywhere),
// points that cannot be drawn, bad charts refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "render/chart.hpp"
#include "tests/render/reference_images.hpp"

using namespace magchain;
using namespace magchain::reference_images;

namespace {

constexpr std::array<std::uint8_t, 3> kRed{220, 0, 0}, kBlue{0, 0, 220};

// Two lines ten times apart on a log axis, markers with error bars, a point at zero
// (not drawable on a log axis) and a NaN that breaks a line.
Chart sample_chart() {
  Chart c;
  c.title = "w_c(N)";
  c.x_label = "N (beads)";
  c.y_label = "w_c";
  c.log_y = true;
  c.integer_x = true;
  ChartSeries low, high, sim;
  low.label = "low";
  high.label = "ten times higher";
  sim.label = "markers";
  low.rgb = kRed;
  high.rgb = kBlue;
  sim.rgb = {0, 150, 0};
  sim.line = false;
  sim.markers = true;
  for (int n = 2; n <= 11; ++n) {
    low.x.push_back(n);
    low.y.push_back(0.02 / (n * n));
    high.x.push_back(n);
    high.y.push_back(0.2 / (n * n));
    sim.x.push_back(n);
    sim.y.push_back(n == 5 ? 0.0 : 0.05 / (n * n));
    sim.y_low.push_back(0.04 / (n * n));
    sim.y_high.push_back(0.06 / (n * n));
  }
  high.y[6] = NAN;
  c.series = {low, high, sim};
  return c;
}

bool is(const std::uint8_t* p, const std::array<std::uint8_t, 3>& c) {
  return std::abs(p[0] - c[0]) <= 8 && std::abs(p[1] - c[1]) <= 8 && std::abs(p[2] - c[2]) <= 8;
}

// The mean row of the pixels of colour c in column x, NaN when none.
double row_of(const Image& img, int x, const std::array<std::uint8_t, 3>& c) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    if (is(img.pixel(x, y), c)) {
      sum += y;
      ++n;
    }
  return n ? sum / n : NAN;
}

}  // namespace

TEST(Chart, MatchesItsReferenceAndGivesTheSameBitsTwice) {
  // The reference was drawn with DejaVu Sans 2.37 (Debian 12's fonts-dejavu-core).
  ASSERT_TRUE(std::filesystem::exists("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"))
      << "fonts-dejavu-core is not installed (scripts/setup.sh installs it); the chart falls back to ImGui's font";
  const Image img = render_chart(sample_chart(), 480, 320);
  EXPECT_EQ(img.width, 480);
  EXPECT_EQ(img.height, 320);
  expect_not_blank(img);
  expect_matches_reference("chart_log", img);
  EXPECT_EQ(render_chart(sample_chart(), 480, 320).rgba, img.rgba);
}

// On a log axis y and 10 y are a decade apart wherever they are: the two lines keep the
// same vertical distance across the chart, while each falls by more than that distance
// (a factor of 30 from N = 2 to 11). Columns with the legend or the gap left out.
TEST(Chart, ALogAxisPutsAFactorOfTenAtTheSameHeightEverywhere) {
  Chart c = sample_chart();
  c.series.pop_back();               // the markers
  c.series[1].y[6] = 0.2 / (8 * 8);  // no gap
  for (auto& s : c.series) s.label.clear();  // no legend
  const Image img = render_chart(c, 800, 600);
  std::vector<double> gaps;
  double first_low = NAN, last_low = NAN;
  for (int x = 0; x < img.width; x += 7) {
    const double lo = row_of(img, x, kRed), hi = row_of(img, x, kBlue);
    if (std::isnan(lo) || std::isnan(hi)) continue;
    gaps.push_back(lo - hi);
    if (std::isnan(first_low)) first_low = lo;
    last_low = lo;
  }
  ASSERT_GE(gaps.size(), 50u);
  for (double g : gaps) EXPECT_NEAR(g, gaps.front(), 2.0);
  EXPECT_GT(gaps.front(), 40.0);
  EXPECT_GT(last_low - first_low, 1.3 * gaps.front());  // log10(30) = 1.48 decades
}

TEST(Chart, NothingToDrawOrABadShapeIsRefused) {
  Chart none = sample_chart();
  for (auto& s : none.series)
    for (auto& y : s.y) y = -1;  // nothing positive on a log axis
  EXPECT_THROW(render_chart(none, 320, 240), std::invalid_argument);
  Chart uneven = sample_chart();
  uneven.series[0].y.pop_back();
  EXPECT_THROW(render_chart(uneven, 320, 240), std::invalid_argument);
  EXPECT_THROW(render_chart(sample_chart(), 32, 240), std::invalid_argument);
  EXPECT_THROW(render_chart(sample_chart(), 320, 10000), std::invalid_argument);
  Chart linear = none;  // the same points are drawable on a linear axis
  linear.log_y = false;
  EXPECT_NO_THROW(render_chart(linear, 320, 240));
}
