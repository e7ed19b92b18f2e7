// What a rendered frame looks like: the `[render]` section of a scenario and the
// `run` options that override it. The engine knows nothing of pixels; this struct
// and its key table live here, and the app's scenario loader reads the `[render]`
// table through find_render_key() with the same strictness as the physics keys.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/param_schema.hpp"

namespace magchain {

struct OverlaySettings {
  bool enabled = true;    // master switch of the Dear ImGui overlay
  bool time = true;       // t and step
  bool omega = true;      // omega / w_c (Eq. 27)
  bool angle = true;      // central angle theta
  bool fragments = true;  // number of fragments
  bool speed = true;      // engine steps per second
  bool plot = true;       // live plot of theta(t) with theta_c and pi/4 (Fig. 3)
  bool colorbar = true;   // colour bar and scale of the Fig. 2 view
};

struct RenderSettings {
  bool frames = false;        // write DIR/frames/frame_NNNNNN.png while the run goes
  bool movie = false;         // also DIR/movie.mp4 through ffmpeg at the end
  int width = 1280, height = 720;
  std::string view = "fig2";  // "fig2" (fluid slice, speed) or "fig4" (bonds, sectors)
  bool whole_box = false;     // fig2: show the whole periodic box (sph) instead of the chain
  double slab = 2.0;          // fig2: thickness of the slice around the chain's plane [a]
  std::string fluid = "field";  // fig2, particle models: "field" (SPH interpolant) or "points"
  bool arrows = false;        // fig2: velocity arrows on a coarse grid
  bool flow_lines = false;    // fig2: flow lines in the chain's frame (rotating at omega)
  std::string colormap = "jet";  // "jet" (red fast, blue slow, as in Fig. 2), "viridis", "gray"
  double color_max = 0.0;     // speed at the top of the colour scale; 0 = per frame maximum
  double extent = 0.0;        // half height of the view [a]; 0 = fits the chain (or the box)
  double point_size = 0.0;    // fluid particle diameter [a]; 0 = the lattice spacing dx
  int grid = 4;               // bead-level models: pixels per sample of the implied flow
  int frame_every = 1;        // samples of the series between frames
  double fps = 25.0;          // frames per second of the movie
  OverlaySettings overlay;
};

// One key of the `[render]` table. `spec` carries path, kind, unit, doc and range
// (its Params setters are unused); set/get act on RenderSettings.
struct RenderKey {
  ParamSpec spec;
  std::function<void(RenderSettings&, const ParamValue&)> set;
  std::function<ParamValue(const RenderSettings&)> get;
};

const std::vector<RenderKey>& render_schema();
const RenderKey* find_render_key(std::string_view key);  // key is "render.width" etc.

// Consistency of the settings as a whole (e.g. the image area). Keys as in the table.
std::vector<ParamError> validate(const RenderSettings& settings);

}  // namespace magchain
