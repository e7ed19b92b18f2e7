// Turns an engine snapshot into an image: the Fig. 2 view (slice of the fluid
// coloured by speed, beads at true size) or the Fig. 4 view (bead centres, field
// line, repulsion sectors, broken bonds), with the Dear ImGui overlay on top.
//
// A Renderer owns its GL context and its ImGui context: create it, and call it, on
// one thread only (ImGui's current context is process-wide: one Renderer in use at
// a time). Output is deterministic: the same snapshot and info give the same bits.
#pragma once
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/model_traits.hpp"
#include "engine/snapshot.hpp"
#include "render/field_pixels.hpp"
#include "render/image.hpp"
#include "render/render_settings.hpp"
#include "render/sph_slice_field.hpp"

struct ImGuiIO;

struct ImDrawList;

namespace magchain {

// A Dear ImGui panel drawn into the frame (the live session's controls): `input` feeds the
// frame's pointer, wheel and key state into ImGui's IO before NewFrame, `widgets` builds
// windows and widgets between NewFrame and Render, on the renderer's thread.
struct UiPanel {
  std::function<void(ImGuiIO&)> input;
  std::function<void()> widgets;
};

// What a frame shows besides the snapshot (from the run and its diagnostics).
struct FrameInfo {
  double omega_c = std::numeric_limits<double>::quiet_NaN();  // Eq. 27
  double breakup_gap =
      std::numeric_limits<double>::quiet_NaN();  // a bond is broken at this surface gap
  double central_angle = std::numeric_limits<double>::quiet_NaN();  // theta, rad (NaN: broken)
  int fragments = 1;
  double steps_per_second = std::numeric_limits<double>::quiet_NaN();
  double particle_spacing = 0;  // dx of the fluid lattice (sph)
  double smoothing_length = 0;  // h of the SPH kernel; 0: the lattice spacing (h = dx)
  Vec3 box = Vec3::Zero();      // periodic box lengths (sph); zero for bead-level models
  ImpliedFlow implied_flow = ImpliedFlow::stokeslets;  // what fig2 draws of a bead-level model
};

// Where the view looks, in world units of the x-z plane (the field's plane).
struct ViewGeometry {
  double cx = 0, cz = 0;   // centre
  double half_height = 1;  // world units from the centre to the top edge
  double ppu = 1;          // pixels per world unit
  double y0 = 0;           // the slice plane y = y0
};

std::string default_shader_dir();  // $MAGCHAIN_SHADER_DIR, else data_path("shaders") (data_dir.hpp)

class Renderer {
 public:
  explicit Renderer(RenderSettings settings, std::string shader_dir = default_shader_dir());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderSettings& settings() const { return settings_; }
  // Another look (view, colour map, slab, size, overlay) for the next frames, keeping the
  // GL and ImGui contexts (and so a panel's state).
  void set_settings(const RenderSettings& settings) { settings_ = settings; }
  // The panel of the next frames (none: nullptr members); the frame is built with
  // ImGui even when the overlay is off.
  void set_panel(UiPanel panel) { panel_ = std::move(panel); }
  std::string context_description() const;

  // One point of the theta(t) plot (rad; NaN while the chain is broken: not drawn).
  void add_history(double t, double theta);
  // The plot emptied (a playback seeking back rebuilds it from the frames before).
  void clear_history() {
    hist_t_.clear();
    hist_theta_.clear();
  }
  // view: where to look (default: view_geometry(), which follows the chain's mean).
  Image render(const Snapshot& snapshot, const FrameInfo& info, const ViewGeometry* view = nullptr);
  // The same into `out`, its buffer reused when it is already the frame's size.
  void render_into(Image& out, const Snapshot& snapshot, const FrameInfo& info,
                   const ViewGeometry* view = nullptr);
  // The view render() uses for this snapshot (for tests: a pixel in world units).
  ViewGeometry view_geometry(const Snapshot& snapshot, const FrameInfo& info) const;

  // A known picture for exact-pixel tests: column i of the top half shows colour
  // table entry round(255 i / (w - 1)) of the colour map, through the same shader and
  // texture path as the speed field; the bottom half shows the gray map the same way.
  Image render_ramp(const std::string& colormap, int width, int height);

 private:
  struct Gl;
  void draw_slab_points(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g);
  void draw_theta_plot(ImDrawList* dl, float w, float h) const;
  void draw_colour_bar(ImDrawList* dl, float w, float h) const;
  void draw_fig2(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g);
  void draw_fig4(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g);
  void draw_flow_marks(const Snapshot& s, const ViewGeometry& g,
                       const std::function<bool(double, double, Vec3&)>& u);
  void draw_overlay(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g);
  void draw_imgui(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g);

  RenderSettings settings_;
  UiPanel panel_;
  std::unique_ptr<Gl> gl_;
  std::vector<float> hist_t_, hist_theta_;
  double vmax_ = 1;  // colour scale of the current frame
  // The SPH slice field of the last frame and what it was computed from: a frame of the
  // same snapshot in the same view (the live panel's frames while paused, a playback
  // standing on a frame) takes it again instead of summing it anew.
  struct SliceCache {
    std::uint64_t key = 0;
    bool valid = false;
    SliceField field;
  } slice_cache_;
  FieldPixels field_pixels_;  // the Fig. 2 field's block of pixels, its buffer reused
  const SliceField& slice_field(const Snapshot& s, const FrameInfo& info, const SliceGrid& grid,
                                double h, double dx);
};

}  // namespace magchain
