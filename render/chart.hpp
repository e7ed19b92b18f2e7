// A line chart drawn off-screen into an image: the critical frequencies w_c(N) of the
// theory (`magchain theory --plot`) and a sweep's simulated w_c(N) with its brackets over
// Eq. 27 (`magchain sweep --plot`), the paper's Fig. 5. Axes with ticks (linear or
// decades), one line or set of markers per series, error bars, a legend.
//
// Drawn with its own GL context and Dear ImGui context (text in DejaVu Sans, from the
// Debian package fonts-dejavu-core, or ImGui's built-in font when that is missing). Call it
// on a thread with no other GL context current. The same chart gives the same bits.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace magchain {

struct ChartSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  // error bars: empty, or one pair per point
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  bool line = true;      // the points joined by a line
  bool markers = false;  // a disc at each point
};

struct Chart {
  std::string title, x_label, y_label;
  bool log_y = false;
  bool integer_x = false;  // ticks at whole numbers only (bead counts)
  // The y axis reaches at least this high (NaN: the data's top), e.g. to keep the legend
  // clear of the data; on a log axis, the decade at or above it.
  double y_top = std::numeric_limits<double>::quiet_NaN();
  std::vector<ChartSeries> series;
};

// Points that cannot be drawn (not finite; not positive on a log axis) are left out, and a
// line is broken there. Throws std::invalid_argument when no point can be drawn, when a
// series' sizes disagree or the size is not 64 .. 8192 pixels a side; std::runtime_error
// when GL fails.
Image render_chart(const Chart& chart, int width, int height);

}  // namespace magchain
