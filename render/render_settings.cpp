#include "render/render_settings.hpp"

namespace magchain {

namespace {

template <class Access>
RenderKey real(std::string key, std::string unit, std::string doc, double lo, double hi,
               bool lo_open, Access access) {
  RenderKey k{ParamSpec{std::move(key), ParamKind::Real, std::move(unit), std::move(doc), lo,
                        hi, lo_open, {}, nullptr, nullptr},
              nullptr, nullptr};
  k.set = [access](RenderSettings& r, const ParamValue& v) { access(r) = std::get<double>(v); };
  k.get = [access](const RenderSettings& r) {
    return ParamValue(access(const_cast<RenderSettings&>(r)));
  };
  return k;
}

template <class Access>
RenderKey integer(std::string key, std::string unit, std::string doc, double lo, double hi,
                  Access access) {
  RenderKey k{ParamSpec{std::move(key), ParamKind::Int, std::move(unit), std::move(doc), lo, hi,
                        false, {}, nullptr, nullptr},
              nullptr, nullptr};
  k.set = [access](RenderSettings& r, const ParamValue& v) {
    access(r) = static_cast<int>(std::get<std::int64_t>(v));
  };
  k.get = [access](const RenderSettings& r) {
    return ParamValue(static_cast<std::int64_t>(access(const_cast<RenderSettings&>(r))));
  };
  return k;
}

template <class Access>
RenderKey boolean(std::string key, std::string doc, Access access) {
  RenderKey k{ParamSpec{std::move(key), ParamKind::Bool, "", std::move(doc), 0, 0, false, {},
                        nullptr, nullptr},
              nullptr, nullptr};
  k.set = [access](RenderSettings& r, const ParamValue& v) { access(r) = std::get<bool>(v); };
  k.get = [access](const RenderSettings& r) {
    return ParamValue(access(const_cast<RenderSettings&>(r)));
  };
  return k;
}

template <class Access>
RenderKey text(std::string key, std::string doc, std::vector<std::string> choices,
               Access access) {
  RenderKey k{ParamSpec{std::move(key), ParamKind::String, "", std::move(doc), 0, 0, false,
                        std::move(choices), nullptr, nullptr},
              nullptr, nullptr};
  k.set = [access](RenderSettings& r, const ParamValue& v) {
    access(r) = std::get<std::string>(v);
  };
  k.get = [access](const RenderSettings& r) {
    return ParamValue(access(const_cast<RenderSettings&>(r)));
  };
  return k;
}

constexpr double kMaxSide = 16384;  // OSMesa's largest buffer side

std::vector<RenderKey> make_schema() {
  using R = RenderSettings;
  std::vector<RenderKey> t;
  t.push_back(boolean("render.frames", "write DIR/frames/frame_NNNNNN.png while simulating",
                      [](R& r) -> bool& { return r.frames; }));
  t.push_back(boolean("render.movie", "also encode DIR/movie.mp4 with ffmpeg at the end (implies frames)",
                      [](R& r) -> bool& { return r.movie; }));
  t.push_back(integer("render.width", "px", "image width", 16, kMaxSide,
                      [](R& r) -> int& { return r.width; }));
  t.push_back(integer("render.height", "px", "image height", 16, kMaxSide,
                      [](R& r) -> int& { return r.height; }));
  t.push_back(text("render.view",
                   "fig2: fluid slice coloured by speed, beads at true size; fig4: bead centres, "
                   "field line, repulsion sectors, broken bonds",
                   {"fig2", "fig4"}, [](R& r) -> std::string& { return r.view; }));
  t.push_back(boolean("render.whole_box", "fig2: show the whole periodic box (sph) instead of the chain",
                      [](R& r) -> bool& { return r.whole_box; }));
  t.push_back(real("render.slab", "a", "fig2: thickness of the slice of fluid particles drawn as points around the chain's plane y = const",
                   0, 1e6, true, [](R& r) -> double& { return r.slab; }));
  t.push_back(text("render.fluid",
                   "fig2, particle models: \"field\" draws the SPH interpolant of the velocity on the slice "
                   "plane (a smooth field), \"points\" the slab's particles as discs",
                   {"field", "points"}, [](R& r) -> std::string& { return r.fluid; }));
  t.push_back(boolean("render.arrows", "fig2: arrows of the in-plane velocity on a grid of 40 px",
                      [](R& r) -> bool& { return r.arrows; }));
  t.push_back(boolean("render.flow_lines",
                      "fig2: flow lines of the in-plane velocity in the chain's frame (rotating with the field at omega)",
                      [](R& r) -> bool& { return r.flow_lines; }));
  t.push_back(text("render.colormap", "colour map of the speed (jet: red fast, blue slow, as in Fig. 2)",
                   {"jet", "viridis", "gray"}, [](R& r) -> std::string& { return r.colormap; }));
  t.push_back(real("render.color_max", "a/t", "speed at the top of the colour scale; 0 = maximum of each frame",
                   0, 1e12, false, [](R& r) -> double& { return r.color_max; }));
  t.push_back(real("render.extent", "a", "half height of the view; 0 = fits the chain at any angle (or the box)",
                   0, 1e6, false, [](R& r) -> double& { return r.extent; }));
  t.push_back(real("render.point_size", "a", "diameter of a drawn fluid particle; 0 = the lattice spacing fluid.dx",
                   0, 100, false, [](R& r) -> double& { return r.point_size; }));
  t.push_back(integer("render.grid", "px", "fig2: pixels between samples of the implied flow (bead-level models) or of the SPH field (no finer than h/4)",
                      1, 64, [](R& r) -> int& { return r.grid; }));
  t.push_back(integer("render.frame_every", "samples", "samples of the series between frames",
                      1, 1e9, [](R& r) -> int& { return r.frame_every; }));
  t.push_back(real("render.fps", "1/s", "frame rate of the movie", 0, 240, true,
                   [](R& r) -> double& { return r.fps; }));
  t.push_back(boolean("render.overlay.enabled", "the Dear ImGui overlay (all of its elements)",
                      [](R& r) -> bool& { return r.overlay.enabled; }));
  t.push_back(boolean("render.overlay.time", "overlay: time and step",
                      [](R& r) -> bool& { return r.overlay.time; }));
  t.push_back(boolean("render.overlay.omega", "overlay: omega / w_c of Eq. 27",
                      [](R& r) -> bool& { return r.overlay.omega; }));
  t.push_back(boolean("render.overlay.angle", "overlay: central angle theta",
                      [](R& r) -> bool& { return r.overlay.angle; }));
  t.push_back(boolean("render.overlay.fragments", "overlay: number of fragments",
                      [](R& r) -> bool& { return r.overlay.fragments; }));
  t.push_back(boolean("render.overlay.speed", "overlay: engine steps per second",
                      [](R& r) -> bool& { return r.overlay.speed; }));
  t.push_back(boolean("render.overlay.plot", "overlay: live plot of theta(t) with theta_c and pi/4 (Fig. 3)",
                      [](R& r) -> bool& { return r.overlay.plot; }));
  t.push_back(boolean("render.overlay.colorbar", "overlay: colour bar and speed scale (fig2)",
                      [](R& r) -> bool& { return r.overlay.colorbar; }));
  return t;
}

}  // namespace

const std::vector<RenderKey>& render_schema() {
  static const std::vector<RenderKey> schema = make_schema();
  return schema;
}

const RenderKey* find_render_key(std::string_view key) {
  for (const auto& k : render_schema())
    if (k.spec.key == key) return &k;
  return nullptr;
}

std::vector<ParamError> validate(const RenderSettings& r) {
  std::vector<ParamError> errors;
  // A frame lives in the GL framebuffer, the read-back buffer, the image and the
  // queues (4 bytes per pixel each, up to 10 frames in flight): refuse images beyond
  // 2^26 pixels (8192 x 8192, 256 MiB per copy) even within the side limits.
  const double area = static_cast<double>(r.width) * static_cast<double>(r.height);
  if (area > 67108864.0)
    errors.push_back({"render.height", "image of " + std::to_string(r.width) + " x " +
                                           std::to_string(r.height) +
                                           " px is beyond 2^26 pixels"});
  return errors;
}

}  // namespace magchain
