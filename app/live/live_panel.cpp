#include "app/live/live_panel.hpp"

#include <fmt/core.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace magchain {

namespace {
constexpr std::array<const char*, 2> kViews = {"fig2", "fig4"};
constexpr std::array<const char*, 3> kColormaps = {"jet", "viridis", "gray"};
constexpr int kSpaceKey = 11;  // kLiveKeys: " "
constexpr int kShiftKey = 12;
}  // namespace

LivePanel::LivePanel(RenderSettings look, int samples_per_frame)
    : look_(std::move(look)), samples_per_frame_(std::max(1, samples_per_frame)) {
  slab_ = static_cast<float>(look_.slab);
  if (look_.color_max > 0) color_max_ = static_cast<float>(look_.color_max);
}

void LivePanel::queue(const std::vector<LiveEvent>& events) {
  pending_.insert(pending_.end(), events.begin(), events.end());
  // The queue feeding it is bounded (kQueueCapacity); so is what waits here.
  while (pending_.size() > 4 * kQueueCapacity) pending_.pop_front();
}

void LivePanel::feed(ImGuiIO& io) {
  using T = LiveEvent::Type;
  // ImGui 1.86's keyboard map: our key indices (kLiveKeys) stand for its named keys.
  const std::array<std::pair<ImGuiKey_, int>, 11> map = {{{ImGuiKey_Tab, 0},
                                                          {ImGuiKey_LeftArrow, 1},
                                                          {ImGuiKey_RightArrow, 2},
                                                          {ImGuiKey_UpArrow, 3},
                                                          {ImGuiKey_DownArrow, 4},
                                                          {ImGuiKey_Home, 5},
                                                          {ImGuiKey_End, 6},
                                                          {ImGuiKey_Delete, 7},
                                                          {ImGuiKey_Backspace, 8},
                                                          {ImGuiKey_Enter, 9},
                                                          {ImGuiKey_Escape, 10}}};
  for (const auto& [k, i] : map) io.KeyMap[k] = i;
  io.KeyMap[ImGuiKey_Space] = kSpaceKey;
  io.MouseWheel = 0;
  io.MouseWheelH = 0;
  // Where the last frame had the pointer (NewFrame floors io.MousePos to whole pixels).
  const ImVec2 seen = io.MousePos;
  while (!pending_.empty()) {
    const LiveEvent e = pending_.front();
    if (e.type == T::Down || e.type == T::Up) {
      const bool down = e.type == T::Down;
      if (io.MouseDown[e.button] != down &&
          (seen.x != std::floor(e.x) || seen.y != std::floor(e.y))) {
        io.MousePos = ImVec2(e.x, e.y);
        break;  // ImGui finds what is under the pointer first; the button in the next frame
      }
      io.MousePos = ImVec2(e.x, e.y);
      if (io.MouseDown[e.button] != down) {
        io.MouseDown[e.button] = down;
        pending_.pop_front();
        break;  // the rest in the next frame
      }
    } else if (e.type == T::Move) {
      io.MousePos = ImVec2(e.x, e.y);
    } else if (e.type == T::Wheel) {
      io.MouseWheel -= e.dy;
      io.MouseWheelH -= e.dx;
    } else if (e.type == T::Key) {
      if (e.key == kShiftKey) io.KeyShift = e.down;
      if (io.KeysDown[e.key] != e.down) {
        io.KeysDown[e.key] = e.down;
        pending_.pop_front();
        break;
      }
    } else if (e.type == T::Char) {
      io.AddInputCharacter(e.codepoint);
    }
    pending_.pop_front();
  }
}

void LivePanel::rect(const char* id, const std::string& label, double value, double min, double max,
                     float item_width) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rects_.push_back(
      {id, label, a.x, a.y, b.x, b.y, value, min, max, item_width > 0 ? a.x + item_width : b.x});
  last_[id] = rects_.back();
}

// An open combo's own rectangle is no longer ImGui's last item (its popup is): the one of
// the frame before, when it was closed.
void LivePanel::open_combo_rect(const char* id) {
  const auto it = last_.find(id);
  if (it != last_.end()) rects_.push_back(it->second);
}

nlohmann::json widget_listing(const std::vector<WidgetRect>& rects) {
  nlohmann::json widgets = nlohmann::json::array();
  for (const WidgetRect& w : rects)
    widgets.push_back({{"id", w.id},
                       {"label", w.label},
                       {"x0", w.x0},
                       {"y0", w.y0},
                       {"x1", w.x1},
                       {"y1", w.y1},
                       {"value", w.value},
                       {"min", w.min},
                       {"max", w.max},
                       {"frame_x1", w.frame_x1}});
  return widgets;
}

bool LivePanel::begin_window(const char* title) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - kWidth - 8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kWidth, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  if (ImGui::Begin(
          title, nullptr,
          ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings))
    return true;
  ImGui::End();
  active_ = ImGui::IsAnyItemActive();
  return false;
}

bool LivePanel::button(const char* id, const char* label, float width) {
  // "###id": the same widget whatever its label says.
  const std::string shown = std::string(label) + "###" + id;
  const bool clicked = ImGui::Button(shown.c_str(), ImVec2(width, 0));
  rect(id, label);
  return clicked;
}

bool LivePanel::toggle_button(const char* id, bool on, const char* label_on,
                              const char* label_off) {
  const bool space = ImGui::IsKeyPressed(kSpaceKey, false) && !ImGui::GetIO().WantTextInput;
  return button(id, on ? label_off : label_on, 80) || space;
}

void LivePanel::build(const PanelState& s) {
  rects_.clear();
  if (!begin_window("magchain live")) return;
  // A live session runs on past the scenario's end until it is stopped.
  if (s.t <= s.t_end)
    ImGui::Text("t = %.3f / %.3f   step %lld", s.t, s.t_end, static_cast<long long>(s.step));
  else
    ImGui::Text("t = %.3f (past t_end %.3f)   step %lld", s.t, s.t_end,
                static_cast<long long>(s.step));
  ImGui::Text("omega/w_c = %.4f   breakups %d", s.omega_ratio, s.breakups);
  ImGui::Text("%s%s", s.paused ? "paused" : "running", s.busy ? " (stepping)" : "");
  ImGui::Separator();

  if (toggle_button("run", !s.paused, "Run", "Pause")) actions_.toggle_run = true;
  ImGui::SameLine();
  if (button("step_sample", "Step sample")) actions_.step_sample = true;
  ImGui::SameLine();
  if (button("step_frame", "Step frame")) actions_.step_frame = true;

  // The slider follows the engine unless it is being dragged.
  if (!ratio_dragging_) ratio_ = static_cast<float>(s.omega_ratio);
  const float iw = ImGui::CalcItemWidth();
  // Every slider clamps (ImGuiSliderFlags_AlwaysClamp): Tab turns one into a text field in
  // which any number can be typed.
  if (ImGui::SliderFloat("omega/w_c", &ratio_, 0.0f, static_cast<float>(kMaxRatio), "%.3f",
                         ImGuiSliderFlags_AlwaysClamp))
    actions_.omega_ratio = static_cast<double>(ratio_);
  ratio_dragging_ = ImGui::IsItemActive();
  rect("omega_ratio", "omega/w_c", static_cast<double>(ratio_), 0, kMaxRatio, iw);

  int spf = samples_per_frame_;
  if (ImGui::SliderInt("samples/frame", &spf, 1, 50, "%d", ImGuiSliderFlags_AlwaysClamp)) {
    samples_per_frame_ = spf;
    actions_.samples_per_frame = spf;
  }
  rect("samples_per_frame", "samples/frame", spf, 1, 50, iw);

  ImGui::SetNextItemWidth(100);
  ImGui::InputFloat("##run_to_t", &run_to_, 0, 0, "%.3f");
  rect("run_to_t", "T", static_cast<double>(run_to_));
  ImGui::SameLine();
  if (button("run_to", "Run to T") && std::isfinite(run_to_))  // (1e999 types as infinity)
    actions_.run_to = static_cast<double>(run_to_);

  ImGui::Separator();
  build_look();
  ImGui::Separator();

  bool recording = s.recording;
  if (ImGui::Checkbox("Record PNG frames", &recording)) actions_.record = recording;
  rect("record", "Record PNG frames", recording ? 1 : 0);
  ImGui::SameLine();
  ImGui::Text("%lld", static_cast<long long>(s.recorded));
  if (button("save", "Save checkpoint")) actions_.save = true;
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
  active_ = ImGui::IsAnyItemActive();
  ImGui::End();
}

void LivePanel::build_look() {
  int view = look_.view == "fig4" ? 1 : 0;
  if (!ImGui::BeginCombo("view", kViews[static_cast<std::size_t>(view)])) {
    rect("view", "view");
  } else {
    open_combo_rect("view");
    // A popup is placed in its second frame: its items are listed from then on.
    const bool appearing = ImGui::IsWindowAppearing();
    for (std::size_t i = 0; i < kViews.size(); ++i) {
      if (ImGui::Selectable(kViews[i], static_cast<int>(i) == view)) {
        look_.view = kViews[i];
        actions_.look_changed = true;
      }
      if (!appearing) rect(i == 0 ? "view:fig2" : "view:fig4", kViews[i]);
    }
    ImGui::EndCombo();
  }
  if (look_.view == "fig2") {
    if (ImGui::SliderFloat("slab [a]", &slab_, 0.25f, 8.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp)) {
      look_.slab = static_cast<double>(slab_);
      actions_.look_changed = true;
    }
    rect("slab", "slab [a]", look_.slab, 0.25, 8.0, ImGui::CalcItemWidth());
    const std::string cm = look_.colormap;
    if (!ImGui::BeginCombo("colours", cm.c_str())) {
      rect("colours", "colours");
    } else {
      open_combo_rect("colours");
      const bool appearing = ImGui::IsWindowAppearing();
      for (const char* c : kColormaps) {
        if (ImGui::Selectable(c, cm == c)) {
          look_.colormap = c;
          actions_.look_changed = true;
        }
        if (!appearing) rect(fmt::format("colours:{}", c).c_str(), c);
      }
      ImGui::EndCombo();
    }
    bool automatic = look_.color_max <= 0;
    if (ImGui::Checkbox("auto scale", &automatic)) {
      look_.color_max = automatic ? 0.0 : static_cast<double>(color_max_);
      actions_.look_changed = true;
    }
    rect("auto_scale", "auto scale", automatic ? 1 : 0);
    if (!automatic) {
      if (ImGui::SliderFloat("|v| max", &color_max_, 0.001f, 0.2f, "%.4f",
                             ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
        look_.color_max = static_cast<double>(color_max_);
        actions_.look_changed = true;
      }
      rect("color_max", "|v| max", look_.color_max, 0.001, 0.2, ImGui::CalcItemWidth());
    }
  }
  const bool open = ImGui::TreeNode("overlay");
  rect("overlay", "overlay");
  if (open) {
    OverlaySettings& o = look_.overlay;
    const std::array<std::pair<const char*, bool*>, 8> boxes = {{{"on", &o.enabled},
                                                                 {"time", &o.time},
                                                                 {"omega", &o.omega},
                                                                 {"angle", &o.angle},
                                                                 {"fragments", &o.fragments},
                                                                 {"speed", &o.speed},
                                                                 {"plot", &o.plot},
                                                                 {"colour bar", &o.colorbar}}};
    for (const auto& [name, flag] : boxes) {
      if (ImGui::Checkbox(name, flag)) actions_.look_changed = true;
      rect(fmt::format("overlay:{}", name).c_str(), name, *flag ? 1 : 0);
    }
    ImGui::TreePop();
  }
}

PanelActions LivePanel::take_actions() {
  PanelActions a = actions_;
  actions_ = PanelActions{};
  return a;
}

}  // namespace magchain
