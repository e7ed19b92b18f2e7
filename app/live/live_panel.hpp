// The control panel of `magchain live`: a Dear ImGui window (buttons, sliders, combos,
// checkboxes) built on the renderer's thread inside the frame's ImGui frame. It knows
// nothing of HTTP or the engine: it is fed input events and the session's state, and
// hands back what the person asked for (PanelActions), so the same code would serve a
// desktop window. After each frame it lists every widget's rectangle in frame pixels
// (taken from ImGui: GetItemRectMin/Max after each widget) for /ui.json.
#pragma once
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/live/live_input.hpp"
#include "render/render_settings.hpp"

struct ImGuiIO;

namespace magchain {

// What the panel shows (the session's state before the frame).
struct PanelState {
  double t = 0, t_end = 0;
  std::int64_t step = 0;
  double omega_ratio = 0;            // omega / w_c (Eq. 27)
  bool paused = true, busy = false;  // busy: the engine is stepping
  int breakups = 0, reattachments = 0, fragments = 1;
  bool recording = false;
  std::int64_t recorded = 0;
  std::string message;  // the last thing done ("saved ...")
};

// What the person asked for in this frame.
struct PanelActions {
  bool toggle_run = false, step_sample = false, step_frame = false, save = false;
  std::optional<double> omega_ratio;  // the slider's new value
  std::optional<double> run_to;       // a time
  std::optional<bool> record;         // PNG frames on / off
  std::optional<int> samples_per_frame;
  bool look_changed = false;  // view, slab, colour map, scale or overlay (settings())
  bool any() const {
    return toggle_run || step_sample || step_frame || save || omega_ratio || run_to || record ||
           samples_per_frame || look_changed;
  }
};

struct WidgetRect {
  std::string id, label;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double value = 0;  // sliders: the current value; checkboxes: 0/1
  double min = 0, max = 0;
  float frame_x1 = 0;  // sliders, inputs: the right end of the frame (x1 includes the label)
};

// The widgets as /ui.json lists them: id, label, x0 y0 x1 y1, value, min, max, frame_x1.
nlohmann::json widget_listing(const std::vector<WidgetRect>& rects);

class LivePanel {
 public:
  static constexpr float kWidth = 300;
  static constexpr double kMaxRatio = 3.0;
  explicit LivePanel(RenderSettings look, int samples_per_frame);

  // Events waiting for the next frames. A button press or release ends a frame's input, and
  // one at a new position first moves the pointer there in a frame of its own: ImGui 1.86
  // sees a click only over two frames, on an item it found hovered the frame before.
  void queue(const std::vector<LiveEvent>& events);
  bool input_pending() const { return !pending_.empty(); }
  // Before NewFrame: the queued events up to the first button change, into io.
  void feed(ImGuiIO& io);
  // Between NewFrame and Render: the window and its widgets.
  void build(const PanelState& state);

  PanelActions take_actions();
  const std::vector<WidgetRect>& widgets() const { return rects_; }
  const RenderSettings& look() const { return look_; }
  int samples_per_frame() const { return samples_per_frame_; }
  // Whether the last frame's ImGui wants the pointer (a drag is in progress, etc.).
  bool active() const { return active_; }

 protected:  // (the playback panel, app/live/playback_panel, builds on these)
  void rect(const char* id, const std::string& label, double value = 0, double min = 0,
            double max = 0, float item_width = 0);
  void build_look();
  void open_combo_rect(const char* id);
  // The panel's window at the frame's top right; false (the window ended) when collapsed.
  bool begin_window(const char* title);
  // A button listed in /ui.json as `id` with `label`; true when clicked.
  bool button(const char* id, const char* label, float width = 0);
  // The run / play button: its label says what a click does (`label_off` while `on`,
  // else `label_on`); the space key clicks it too, unless a text field has the keys.
  bool toggle_button(const char* id, bool on, const char* label_on, const char* label_off);

  RenderSettings look_;
  int samples_per_frame_;
  float ratio_ = 1, run_to_ = 0, slab_ = 2, color_max_ = 0.025f;
  std::deque<LiveEvent> pending_;
  PanelActions actions_;
  std::vector<WidgetRect> rects_;
  std::map<std::string, WidgetRect> last_;
  bool active_ = false;
  bool ratio_dragging_ = false;
};

}  // namespace magchain
