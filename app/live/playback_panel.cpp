#include "app/live/playback_panel.hpp"

#include <imgui.h>

#include <algorithm>

namespace magchain {

PlaybackPanel::PlaybackPanel(RenderSettings look, double fps)
    : LivePanel(std::move(look), 1), fps_(static_cast<float>(std::clamp(fps, kMinFps, kMaxFps))) {}

void PlaybackPanel::build(const PlaybackState& s) {
  rects_.clear();
  if (!begin_window("magchain playback")) return;
  {
    const ImVec2 p = ImGui::GetWindowPos(), z = ImGui::GetWindowSize();
    window_ = {"panel", "magchain playback", p.x, p.y, p.x + z.x, p.y + z.y, 0, 0, 0, p.x + z.x};
  }
  const std::int64_t last = std::max<std::int64_t>(0, s.frames - 1);
  ImGui::Text("frame %lld / %lld%s", static_cast<long long>(s.frame), static_cast<long long>(last),
              s.growing ? " (being written)" : "");
  ImGui::Text("t = %.3f   step %lld", s.t, static_cast<long long>(s.step));
  ImGui::Text("%s", s.playing ? "playing" : "paused");
  ImGui::Separator();

  if (toggle_button("play", s.playing, "Play", "Pause")) playback_.toggle_play = true;
  ImGui::SameLine();
  if (button("back", "< Frame")) playback_.back = true;
  ImGui::SameLine();
  if (button("forward", "Frame >")) playback_.forward = true;

  // The slider follows the frame shown unless it is being dragged.
  if (!seek_dragging_) seek_ = static_cast<int>(s.frame);
  const float iw = ImGui::CalcItemWidth();
  // (clamped as the live panel's sliders are: Tab makes a slider a text field)
  if (ImGui::SliderInt("frame", &seek_, 0, static_cast<int>(last), "%d",
                       ImGuiSliderFlags_AlwaysClamp))
    playback_.seek = static_cast<std::int64_t>(seek_);
  seek_dragging_ = ImGui::IsItemActive();
  rect("seek", "frame", seek_, 0, static_cast<double>(last), iw);

  if (ImGui::SliderFloat("frames/s", &fps_, static_cast<float>(kMinFps),
                         static_cast<float>(kMaxFps), "%.1f",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
    playback_.fps = static_cast<double>(fps_);
  rect("fps", "frames/s", static_cast<double>(fps_), kMinFps, kMaxFps, iw);

  ImGui::Separator();
  build_look();
  if (!s.message.empty()) {
    ImGui::Separator();
    ImGui::TextWrapped("%s", s.message.c_str());
  }
  active_ = ImGui::IsAnyItemActive();
  {  // (the window's size is known at its end: auto-fitted to what it holds)
    const ImVec2 p = ImGui::GetWindowPos(), z = ImGui::GetWindowSize();
    window_ = {"panel", "magchain playback", p.x, p.y, p.x + z.x, p.y + z.y, 0, 0, 0, p.x + z.x};
  }
  ImGui::End();
}

PlaybackActions PlaybackPanel::take_playback_actions() {
  PlaybackActions a = playback_;
  playback_ = PlaybackActions{};
  const PanelActions look = take_actions();  // build_look() sets look_changed there
  a.look_changed = look.look_changed;
  return a;
}

}  // namespace magchain
