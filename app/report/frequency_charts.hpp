// The charts of `theory --plot` and `sweep --plot`: critical frequency against bead count
// (the paper's Fig. 5), written as PNG through render/chart.
#pragma once
#include <string>
#include <vector>

#include "engine/critical_frequency.hpp"
#include "engine/theory.hpp"
#include "render/chart.hpp"

namespace magchain {

// Every model's w_c(N) (Eqs. 21, 27, 33-36), log axis.
Chart theory_chart(const std::vector<theory::CriticalFrequencies>& rows, const std::string& subtitle);
// The simulated w_c(N) as markers with their bisection brackets, over Eq. 27's line.
Chart sweep_chart(const std::vector<CriticalSweepResult>& results, const std::string& subtitle);

// "" when a chart can be written at `path` in `size` ("WxH") later: its folder exists, it
// names no folder, the size is 64 .. 8192 pixels a side. Else a message naming --plot or
// --plot-size; for checking before a long computation.
std::string chart_request_problem(const std::string& path, const std::string& size);

// Renders the chart at "WxH" and writes it as PNG. Throws std::invalid_argument for a
// malformed size and std::runtime_error when it cannot be drawn or written.
void write_chart(const Chart& chart, const std::string& size, const std::string& path);

}  // namespace magchain
