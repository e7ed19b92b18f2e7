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

}  // namespace

Image render_chart(const Chart& chart, int width, int height) {
  if (width < 64 || height < 64 || width > 8192 || height > 8192)
    throw std::invalid_argument(fmt::format("chart size {} x {}: each side must be 64 .. 8192 pixels", width, height));
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& s : chart.series) {
    if (s.x.size() != s.y.size() || (!s.y_low.empty() && s.y_low.size() != s.y.size()) ||
        s.y_low.size() != s.y_high.size())
      throw std::invalid_argument("chart series '" + s.label + "': x, y and error bars differ in length");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !drawable(s.y[i], chart.log_y)) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
      if (!s.y_low.empty())
        for (double e : {s.y_low[i], s.y_high[i]})
          if (drawable(e, chart.log_y)) {
            y_lo = std::min(y_lo, e);
            y_hi = std::max(y_hi, e);
          }
    }
  }
  if (!(x_lo <= x_hi)) throw std::invalid_argument("chart '" + chart.title + "': no point to draw");

  // Data ranges: whole decades on a log axis; 5 % of room on a linear one; half a step
  // beyond the outer bead counts.
  Axis ax, ay;
  ay.log = chart.log_y;
  if (chart.integer_x) {
    ax.lo = x_lo - 0.5;
    ax.hi = x_hi + 0.5;
  } else {
    const double pad = x_hi > x_lo ? 0.03 * (x_hi - x_lo) : std::max(1.0, std::abs(x_lo)) * 0.5;
    ax.lo = x_lo - pad;
    ax.hi = x_hi + pad;
  }
  if (ay.log) {
    ay.lo = std::pow(10.0, std::floor(std::log10(y_lo)));
    ay.hi = std::pow(10.0, std::ceil(std::log10(y_hi)));
    if (ay.hi <= ay.lo) ay.hi = 10 * ay.lo;
    // Room above the data (for the legend): the top at least chart.y_top.
    if (std::isfinite(chart.y_top) && chart.y_top > ay.hi)
      ay.hi = std::pow(10.0, std::ceil(std::log10(chart.y_top)));
  } else {
    const double pad = y_hi > y_lo ? 0.05 * (y_hi - y_lo) : std::max(1.0, std::abs(y_lo)) * 0.5;
    ay.lo = y_lo - pad;
    ay.hi = y_hi + pad;
    if (std::isfinite(chart.y_top) && chart.y_top > ay.hi) ay.hi = chart.y_top;
  }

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
  std::vector<char> ttf = read_file(kFontPath);
  ImFont* font = nullptr;
  if (!ttf.empty()) {
    ImFontConfig cfg;
    cfg.FontDataOwnedByAtlas = false;  // ttf outlives the atlas's build below
    font = io.Fonts->AddFontFromMemoryTTF(ttf.data(), static_cast<int>(ttf.size()), px, &cfg);
  }
  if (!font) {
    ImFontConfig cfg;
    cfg.SizePixels = 13.0f * std::max(1.0f, std::round(px / 13.0f));
    font = io.Fonts->AddFontDefault(&cfg);
  }
  frame.start_backend();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 30.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  auto text_size = [&](const std::string& s) { return font->CalcTextSizeA(px, FLT_MAX, 0, s.c_str()); };
  auto text = [&](float x, float y, ImU32 c, const std::string& s) { dl->AddText(font, px, ImVec2(x, y), c, s.c_str()); };
  const ImU32 ink = IM_COL32(30, 30, 30, 255), grid = IM_COL32(225, 225, 225, 255);

  // Margins from the text they hold.
  const std::vector<Tick> yt = ay.log ? log_ticks(ay.lo, ay.hi) : linear_ticks(ay.lo, ay.hi, 8, false);
  float label_w = 0;
  for (const auto& t : yt) label_w = std::max(label_w, text_size(t.label).x);
  const float left = label_w + 1.2f * px, right = static_cast<float>(width) - 1.5f * px;
  const float top = 3.0f * px, bottom = static_cast<float>(height) - 3.2f * px;
  ax.p_lo = left;
  ax.p_hi = right;
  ay.p_lo = bottom;
  ay.p_hi = top;
  const std::vector<Tick> xt = linear_ticks(ax.lo, ax.hi, std::max(2, static_cast<int>((right - left) / (5 * px))),
                                            chart.integer_x);

  // Grid, ticks and their labels.
  for (const auto& t : yt) {
    const float y = ay.pixel(t.value);
    const float len = t.label.empty() ? 0.3f * px : 0.5f * px;
    if (!t.label.empty()) dl->AddLine(ImVec2(left, y), ImVec2(right, y), grid);
    dl->AddLine(ImVec2(left, y), ImVec2(left + len, y), ink);
    if (!t.label.empty()) text(left - 0.4f * px - text_size(t.label).x, y - 0.5f * px, ink, t.label);
  }
  for (const auto& t : xt) {
    const float x = ax.pixel(t.value);
    dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), grid);
    dl->AddLine(ImVec2(x, bottom), ImVec2(x, bottom - 0.5f * px), ink);
    text(x - 0.5f * text_size(t.label).x, bottom + 0.3f * px, ink, t.label);
  }
  dl->AddRect(ImVec2(left, top), ImVec2(right, bottom), ink, 0, 0, 1.0f);
  text(0.5f * (left + right - text_size(chart.title).x), 0.4f * px, ink, chart.title);
  text(0.5f * (left + right - text_size(chart.x_label).x), bottom + 1.7f * px, ink, chart.x_label);
  text(std::max(0.3f * px, left - label_w - 0.4f * px), top - 2.0f * px, ink, chart.y_label);

  // Series, inside the frame.
  dl->PushClipRect(ImVec2(left, top), ImVec2(right, bottom), true);
  const float line_w = std::max(1.5f, 0.12f * px), marker_r = std::max(3.0f, 0.3f * px);
  for (const auto& s : chart.series) {
    const ImU32 c = rgb_color(s.rgb);
    std::vector<ImVec2> run;
    auto flush = [&] {
      if (s.line && run.size() >= 2) dl->AddPolyline(run.data(), static_cast<int>(run.size()), c, 0, line_w);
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
        const float y0 = ay.pixel(s.y_low[i]), y1 = ay.pixel(s.y_high[i]), cap = 0.8f * marker_r;
        dl->AddLine(ImVec2(p.x, y0), ImVec2(p.x, y1), c, line_w);
        dl->AddLine(ImVec2(p.x - cap, y0), ImVec2(p.x + cap, y0), c, line_w);
        dl->AddLine(ImVec2(p.x - cap, y1), ImVec2(p.x + cap, y1), c, line_w);
      }
      if (s.markers) {
        dl->AddCircleFilled(p, marker_r, IM_COL32(255, 255, 255, 255));
        dl->AddCircle(p, marker_r, c, 0, line_w);
      }
    }
    flush();
  }

  // Legend, top right inside the frame.
  float legend_w = 0;
  int rows = 0;
  for (const auto& s : chart.series)
    if (!s.label.empty()) {
      legend_w = std::max(legend_w, text_size(s.label).x);
      ++rows;
    }
  if (rows > 0) {
    const float sample = 2.2f * px, row_h = 1.35f * px, pad = 0.5f * px;
    const float x1 = right - 0.6f * px, x0 = x1 - (legend_w + sample + 3 * pad);
    const float y0 = top + 0.6f * px, y1 = y0 + static_cast<float>(rows) * row_h + 2 * pad;
    dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(255, 255, 255, 235));
    dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(160, 160, 160, 255));
    float y = y0 + pad;
    for (const auto& s : chart.series) {
      if (s.label.empty()) continue;
      const ImU32 c = rgb_color(s.rgb);
      const float mid = y + 0.55f * px, sx0 = x0 + pad, sx1 = sx0 + sample;
      if (s.line) dl->AddLine(ImVec2(sx0, mid), ImVec2(sx1, mid), c, line_w);
      if (s.markers) {
        const ImVec2 m(0.5f * (sx0 + sx1), mid);
        dl->AddCircleFilled(m, marker_r, IM_COL32(255, 255, 255, 255));
        dl->AddCircle(m, marker_r, c, 0, line_w);
      }
      text(sx1 + pad, y, ink, s.label);
      y += row_h;
    }
  }
  dl->PopClipRect();

  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return target.read();
}

}  // namespace magchain
