#include "render/chart.hpp"
#include "render/axis_ticks.hpp"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/core.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <memory>
#include <iterator>
#include <stdexcept>

#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/gl_context.hpp"

namespace magchain {

namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

bool drawable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// One axis: data interval [lo, hi] onto pixels [p_lo, p_hi].
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  float p_lo = 0, p_hi = 1;
  float pixel(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return p_lo + (p_hi - p_lo) * static_cast<float>(t);
  }
};

// m 10^k as 0.02 .. 5000, else as 2e-3.
std::string decade_label(int m, int k) {
  return k >= -2 && k <= 3 ? fmt::format("{:g}", m * std::pow(10.0, k)) : fmt::format("{}e{}", m, k);
}

// Decades, labelled, and 2..9 times each as minor ticks when there are few decades (2 and
// 5 labelled too when there are one or two).
std::vector<Tick> log_ticks(double lo, double hi) {
  const int k0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int k1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const int every = std::max(1, (k1 - k0 + 7) / 8);
  std::vector<Tick> t;
  for (int k = k0; k <= k1; ++k) {
    const double d = std::pow(10.0, k);
    if (d >= lo * (1 - 1e-9) && d <= hi * (1 + 1e-9) && (k - k0) % every == 0) t.push_back({d, decade_label(1, k)});
    if (k1 - k0 <= 6)
      for (int m = 2; m <= 9; ++m)
        if (m * d >= lo && m * d <= hi)
          t.push_back({m * d, k1 - k0 <= 2 && (m == 2 || m == 5) ? decade_label(m, k) : ""});
  }
  return t;
}

ImU32 rgb_color(const std::array<std::uint8_t, 3>& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

std::vector<char> read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The ImGui context of one chart; the OpenGL3 backend shut down and the context destroyed
// on every way out.
class ImGuiFrame {
 public:
  ImGuiFrame() : ctx_(ImGui::CreateContext()) { ImGui::SetCurrentContext(ctx_); }
  ~ImGuiFrame() {
    ImGui::SetCurrentContext(ctx_);
    if (backend_) ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(ctx_);
  }
  ImGuiFrame(const ImGuiFrame&) = delete;
  ImGuiFrame& operator=(const ImGuiFrame&) = delete;
  void start_backend() {
    if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
      throw std::runtime_error("Dear ImGui: the OpenGL3 backend does not start");
    backend_ = true;
  }

 private:
  ImGuiContext* ctx_;
  bool backend_ = false;
};

// The data's extent over every drawable point and error bar; throws std::invalid_argument
// for series of unequal lengths or nothing to draw.
struct Extent {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
};
Extent data_extent(const Chart& chart) {
  Extent e;
  for (const auto& s : chart.series) {
    if (s.x.size() != s.y.size() || (!s.y_low.empty() && s.y_low.size() != s.y.size()) ||
        s.y_low.size() != s.y_high.size())
      throw std::invalid_argument("chart series '" + s.label + "': x, y and error bars differ in length");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !drawable(s.y[i], chart.log_y)) continue;
      e.x_lo = std::min(e.x_lo, s.x[i]);
      e.x_hi = std::max(e.x_hi, s.x[i]);
      e.y_lo = std::min(e.y_lo, s.y[i]);
      e.y_hi = std::max(e.y_hi, s.y[i]);
      if (!s.y_low.empty())
        for (double v : {s.y_low[i], s.y_high[i]})
          if (drawable(v, chart.log_y)) {
            e.y_lo = std::min(e.y_lo, v);
            e.y_hi = std::max(e.y_hi, v);
          }
    }
  }
  if (!(e.x_lo <= e.x_hi)) throw std::invalid_argument("chart '" + chart.title + "': no point to draw");
  return e;
}

// Data ranges: whole decades on a log axis; 5 % of room on a linear one; half a step
// beyond the outer bead counts.
void fit_ranges(const Chart& chart, const Extent& e, Axis& ax, Axis& ay) {
  ay.log = chart.log_y;
  if (chart.integer_x) {
    ax.lo = e.x_lo - 0.5;
    ax.hi = e.x_hi + 0.5;
  } else {
    const double pad = e.x_hi > e.x_lo ? 0.03 * (e.x_hi - e.x_lo) : std::max(1.0, std::abs(e.x_lo)) * 0.5;
    ax.lo = e.x_lo - pad;
    ax.hi = e.x_hi + pad;
  }
  if (ay.log) {
    ay.lo = std::pow(10.0, std::floor(std::log10(e.y_lo)));
    ay.hi = std::pow(10.0, std::ceil(std::log10(e.y_hi)));
    if (ay.hi <= ay.lo) ay.hi = 10 * ay.lo;
    // Room above the data (for the legend): the top at least chart.y_top.
    if (std::isfinite(chart.y_top) && chart.y_top > ay.hi)
      ay.hi = std::pow(10.0, std::ceil(std::log10(chart.y_top)));
  } else {
    const double pad = e.y_hi > e.y_lo ? 0.05 * (e.y_hi - e.y_lo) : std::max(1.0, std::abs(e.y_lo)) * 0.5;
    ay.lo = e.y_lo - pad;
    ay.hi = e.y_hi + pad;
    if (std::isfinite(chart.y_top) && chart.y_top > ay.hi) ay.hi = chart.y_top;
  }
}

// DejaVu Sans at px pixels, or ImGui's own font scaled to about that without it.
ImFont* load_font(ImGuiIO& io, float px, std::vector<char>& ttf) {
  ttf = read_file(kFontPath);
  ImFont* font = nullptr;
  if (!ttf.empty()) {
    ImFontConfig cfg;
    cfg.FontDataOwnedByAtlas = false;  // ttf outlives the atlas's build
    font = io.Fonts->AddFontFromMemoryTTF(ttf.data(), static_cast<int>(ttf.size()), px, &cfg);
  }
  if (!font) {
    ImFontConfig cfg;
    cfg.SizePixels = 13.0f * std::max(1.0f, std::round(px / 13.0f));
    font = io.Fonts->AddFontDefault(&cfg);
  }
  return font;
}

// What draws: the draw list, the font at its size, the chart frame and the line widths.
struct Pen {
  ImDrawList* dl;
  ImFont* font;
  float px;
  float left = 0, right = 0, top = 0, bottom = 0;
  float line_w = std::max(1.5f, 0.12f * px), marker_r = std::max(3.0f, 0.3f * px);
  ImU32 ink = IM_COL32(30, 30, 30, 255);
  ImVec2 size(const std::string& s) const { return font->CalcTextSizeA(px, FLT_MAX, 0, s.c_str()); }
  void text(float x, float y, ImU32 c, const std::string& s) const {
    dl->AddText(font, px, ImVec2(x, y), c, s.c_str());
  }
  void marker(const ImVec2& p, ImU32 c) const {
    dl->AddCircleFilled(p, marker_r, IM_COL32(255, 255, 255, 255));
    dl->AddCircle(p, marker_r, c, 0, line_w);
  }
};

// The frame with its margins from the text they hold, the grid, ticks, labels and
// titles; sets the axes' pixel ranges.
void draw_axes(const Chart& chart, int width, int height, Pen& pen, Axis& ax, Axis& ay) {
  const float px = pen.px;
  const ImU32 grid = IM_COL32(225, 225, 225, 255);
  const std::vector<Tick> yt = ay.log ? log_ticks(ay.lo, ay.hi) : linear_ticks(ay.lo, ay.hi, 8, false);
  float label_w = 0;
  for (const auto& t : yt) label_w = std::max(label_w, pen.size(t.label).x);
  pen.left = label_w + 1.2f * px;
  pen.right = static_cast<float>(width) - 1.5f * px;
  pen.top = 3.0f * px;
  pen.bottom = static_cast<float>(height) - 3.2f * px;
  const float left = pen.left, right = pen.right, top = pen.top, bottom = pen.bottom;
  ax.p_lo = left;
  ax.p_hi = right;
  ay.p_lo = bottom;
  ay.p_hi = top;
  const std::vector<Tick> xt = linear_ticks(ax.lo, ax.hi, std::max(2, static_cast<int>((right - left) / (5 * px))),
                                            chart.integer_x);
  for (const auto& t : yt) {
    const float y = ay.pixel(t.value);
    const float len = t.label.empty() ? 0.3f * px : 0.5f * px;
    if (!t.label.empty()) pen.dl->AddLine(ImVec2(left, y), ImVec2(right, y), grid);
    pen.dl->AddLine(ImVec2(left, y), ImVec2(left + len, y), pen.ink);
    if (!t.label.empty()) pen.text(left - 0.4f * px - pen.size(t.label).x, y - 0.5f * px, pen.ink, t.label);
  }
  for (const auto& t : xt) {
    const float x = ax.pixel(t.value);
    pen.dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), grid);
    pen.dl->AddLine(ImVec2(x, bottom), ImVec2(x, bottom - 0.5f * px), pen.ink);
    pen.text(x - 0.5f * pen.size(t.label).x, bottom + 0.3f * px, pen.ink, t.label);
  }
  pen.dl->AddRect(ImVec2(left, top), ImVec2(right, bottom), pen.ink, 0, 0, 1.0f);
  pen.text(0.5f * (left + right - pen.size(chart.title).x), 0.4f * px, pen.ink, chart.title);
  pen.text(0.5f * (left + right - pen.size(chart.x_label).x), bottom + 1.7f * px, pen.ink, chart.x_label);
  pen.text(std::max(0.3f * px, left - label_w - 0.4f * px), top - 2.0f * px, pen.ink, chart.y_label);
}

// Each series' lines (broken at points that cannot be drawn), error bars and markers.
void draw_series(const Chart& chart, const Pen& pen, const Axis& ax, const Axis& ay) {
  for (const auto& s : chart.series) {
    const ImU32 c = rgb_color(s.rgb);
    std::vector<ImVec2> run;
    auto flush = [&] {
      if (s.line && run.size() >= 2) pen.dl->AddPolyline(run.data(), static_cast<int>(run.size()), c, 0, pen.line_w);
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !drawable(s.y[i], ay.log)) {
        flush();
        continue;
      }
      const ImVec2 p(ax.pixel(s.x[i]), ay.pixel(s.y[i]));
      run.push_back(p);
      if (!s.y_low.empty() && drawable(s.y_low[i], ay.log) && drawable(s.y_high[i], ay.log)) {
        const float y0 = ay.pixel(s.y_low[i]), y1 = ay.pixel(s.y_high[i]), cap = 0.8f * pen.marker_r;
        pen.dl->AddLine(ImVec2(p.x, y0), ImVec2(p.x, y1), c, pen.line_w);
        pen.dl->AddLine(ImVec2(p.x - cap, y0), ImVec2(p.x + cap, y0), c, pen.line_w);
        pen.dl->AddLine(ImVec2(p.x - cap, y1), ImVec2(p.x + cap, y1), c, pen.line_w);
      }
      if (s.markers) pen.marker(p, c);
    }
    flush();
  }
}

// The legend of the labelled series, top right inside the frame.
void draw_legend(const Chart& chart, const Pen& pen) {
  float legend_w = 0;
  int rows = 0;
  for (const auto& s : chart.series)
    if (!s.label.empty()) {
      legend_w = std::max(legend_w, pen.size(s.label).x);
      ++rows;
    }
  if (rows == 0) return;
  const float px = pen.px, sample = 2.2f * px, row_h = 1.35f * px, pad = 0.5f * px;
  const float x1 = pen.right - 0.6f * px, x0 = x1 - (legend_w + sample + 3 * pad);
  const float y0 = pen.top + 0.6f * px, y1 = y0 + static_cast<float>(rows) * row_h + 2 * pad;
  pen.dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(255, 255, 255, 235));
  pen.dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(160, 160, 160, 255));
  float y = y0 + pad;
  for (const auto& s : chart.series) {
    if (s.label.empty()) continue;
    const ImU32 c = rgb_color(s.rgb);
    const float mid = y + 0.55f * px, sx0 = x0 + pad, sx1 = sx0 + sample;
    if (s.line) pen.dl->AddLine(ImVec2(sx0, mid), ImVec2(sx1, mid), c, pen.line_w);
    if (s.markers) pen.marker(ImVec2(0.5f * (sx0 + sx1), mid), c);
    pen.text(sx1 + pad, y, pen.ink, s.label);
    y += row_h;
  }
}

}  // namespace

Image render_chart(const Chart& chart, int width, int height) {
  if (width < 64 || height < 64 || width > 8192 || height > 8192)
    throw std::invalid_argument(fmt::format("chart size {} x {}: each side must be 64 .. 8192 pixels", width, height));
  Axis ax, ay;
  fit_ranges(chart, data_extent(chart), ax, ay);

  std::unique_ptr<GlContext> context = make_offscreen_context();
  context->make_current();
  Framebuffer target;
  target.ensure(width, height);
  glViewport(0, 0, width, height);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);

  IMGUI_CHECKVERSION();
  ImGuiFrame frame;
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  const float px = std::clamp(std::round(static_cast<float>(height) / 40.0f), 12.0f, 64.0f);
  std::vector<char> ttf;
  ImFont* font = load_font(io, px, ttf);
  frame.start_backend();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 30.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  Pen pen{ImGui::GetForegroundDrawList(), font, px};
  draw_axes(chart, width, height, pen, ax, ay);
  pen.dl->PushClipRect(ImVec2(pen.left, pen.top), ImVec2(pen.right, pen.bottom), true);
  draw_series(chart, pen, ax, ay);
  draw_legend(chart, pen);
  pen.dl->PopClipRect();

  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return target.read();
}

}  // namespace magchain
