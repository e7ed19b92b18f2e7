#include "render/renderer.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <fmt/core.h>
#include <imgui.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/spanning_tree.hpp"
#include "render/axis_ticks.hpp"
#include "render/colormap.hpp"
#include "render/data_dir.hpp"
#include "render/flow_marks.hpp"
#include "render/field_pixels.hpp"
#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/gl_context.hpp"
#include "render/implied_flow.hpp"
#include "render/sph_slice_field.hpp"

namespace magchain {

namespace {

constexpr double kPi = 3.14159265358979323846;
// theta_c = arccos(1/sqrt 3) (Eq. 7): the pair force turns repulsive for bond angles
// beyond it, i.e. within pi/2 - theta_c = 35.26 deg of the normal to B.
const double kThetaC = std::acos(1.0 / std::sqrt(3.0));

struct Rgba {
  float r, g, b, a;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the shader");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

GLuint compile_stage(GLenum stage, const std::string& path) {
  const std::string src = read_text(path);
  const GLuint sh = glCreateShader(stage);
  const char* p = src.c_str();
  glShaderSource(sh, 1, &p, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(sh, sizeof log, nullptr, log);
    glDeleteShader(sh);
    throw std::runtime_error(path + ": shader does not compile: " + log);
  }
  return sh;
}

GLuint load_program(const std::string& dir, const std::string& name) {
  const GLuint vs = compile_stage(GL_VERTEX_SHADER, dir + "/" + name + ".vert");
  const GLuint fs = compile_stage(GL_FRAGMENT_SHADER, dir + "/" + name + ".frag");
  const GLuint prog = glCreateProgram();
  glAttachShader(prog, vs);
  glAttachShader(prog, fs);
  glLinkProgram(prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(prog, sizeof log, nullptr, log);
    glDeleteProgram(prog);
    throw std::runtime_error(dir + "/" + name + ": shaders do not link: " + log);
  }
  return prog;
}

struct ShapeVertex {
  float x, z, r, g, b, a, edge, half;
};

struct DiscInstance {
  float x, z, radius, fill[4], ring[4];
};

// Triangles of filled shapes and anti-aliased thick lines in world coordinates.
struct ShapeBuilder {
  double ppu = 1;
  std::vector<ShapeVertex> v;

  void vertex(double x, double z, Rgba c, double edge, double half) {
    v.push_back({static_cast<float>(x), static_cast<float>(z), c.r, c.g, c.b, c.a,
                 static_cast<float>(edge), static_cast<float>(half)});
  }
  void triangle(double x0, double z0, double x1, double z1, double x2, double z2, Rgba c) {
    vertex(x0, z0, c, 0, 1);
    vertex(x1, z1, c, 0, 1);
    vertex(x2, z2, c, 0, 1);
  }
  void line(double x0, double z0, double x1, double z1, double width_px, Rgba c) {
    const double dx = x1 - x0, dz = z1 - z0, len = std::hypot(dx, dz);
    if (!(len > 0)) return;
    const double half = 0.5 * width_px, reach = half + 1.0;
    const double nx = -dz / len * reach / ppu, nz = dx / len * reach / ppu;
    vertex(x0 + nx, z0 + nz, c, reach, half);
    vertex(x0 - nx, z0 - nz, c, -reach, half);
    vertex(x1 + nx, z1 + nz, c, reach, half);
    vertex(x1 + nx, z1 + nz, c, reach, half);
    vertex(x0 - nx, z0 - nz, c, -reach, half);
    vertex(x1 - nx, z1 - nz, c, -reach, half);
  }
  void dashed(double x0, double z0, double x1, double z1, double dash, double gap, double width_px,
              Rgba c) {
    const double len = std::hypot(x1 - x0, z1 - z0);
    if (!(len > 0)) return;
    const double ux = (x1 - x0) / len, uz = (z1 - z0) / len;
    for (double s = 0; s < len; s += dash + gap) {
      const double e = std::min(len, s + dash);
      line(x0 + ux * s, z0 + uz * s, x0 + ux * e, z0 + uz * e, width_px, c);
    }
  }
  void sector(double cx, double cz, double a0, double a1, double radius, Rgba c) {
    const int n = std::max(2, static_cast<int>(std::ceil((a1 - a0) / (kPi / 90))));
    for (int i = 0; i < n; ++i) {
      const double t0 = a0 + (a1 - a0) * i / n, t1 = a0 + (a1 - a0) * (i + 1) / n;
      triangle(cx, cz, cx + radius * std::cos(t0), cz + radius * std::sin(t0),
               cx + radius * std::cos(t1), cz + radius * std::sin(t1), c);
    }
  }
};

// Bonds of the chain's backbone: the minimum spanning tree of the bead centres, the
// bonds engine/chain_diagnostics finds (none drawn beyond 4096 beads: O(N^2) per frame).
std::vector<std::pair<int, int>> backbone(const Vec3s& x) {
  std::vector<std::pair<int, int>> edges;
  if (x.size() > 4096) return edges;
  for (const TreeEdge& e : minimum_spanning_tree(x)) edges.emplace_back(e.a, e.b);
  return edges;
}

ImU32 im_color(int r, int g, int b, int a = 255) { return IM_COL32(r, g, b, a); }

}  // namespace

std::string default_shader_dir() {
  if (const char* env = std::getenv("MAGCHAIN_SHADER_DIR"); env && *env) return env;
  return data_path("shaders");
}

struct Renderer::Gl {
  std::unique_ptr<GlContext> context;
  GLuint disc = 0, points = 0, field = 0, shape = 0;
  GLuint vao = 0;
  GLuint quad_vbo = 0, instance_vbo = 0, points_vbo = 0, field_vbo = 0, shape_vbo = 0;
  GLuint lut = 0, speed_texture = 0;
  Framebuffer target;  // what every view draws into (after context: destroyed first)
  std::string lut_name;
  ImGuiContext* imgui = nullptr;

  void upload_lut(const std::string& name) {
    if (name == lut_name) return;
    const ColorTable& t = color_table(name);
    std::vector<std::uint8_t> rgba(256 * 4);
    for (std::size_t i = 0; i < 256; ++i) {
      for (std::size_t c = 0; c < 3; ++c) rgba[4 * i + c] = t[i][c];
      rgba[4 * i + 3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, lut);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    lut_name = name;
  }

  void set_view(GLuint prog, const ViewGeometry& g, int w, int h) {
    glUseProgram(prog);
    const float sx = static_cast<float>(2.0 * g.ppu / w), sy = static_cast<float>(2.0 * g.ppu / h);
    glUniform4f(glGetUniformLocation(prog, "u_view"), static_cast<float>(g.cx),
                static_cast<float>(g.cz), sx, sy);
    const GLint vp = glGetUniformLocation(prog, "u_viewport");
    if (vp >= 0) glUniform2f(vp, static_cast<float>(w), static_cast<float>(h));
    const GLint ppu = glGetUniformLocation(prog, "u_ppu");
    if (ppu >= 0) glUniform1f(ppu, static_cast<float>(g.ppu));
  }

  void draw_shapes(const ShapeBuilder& sb, const ViewGeometry& g, int w, int h) {
    if (sb.v.empty()) return;
    set_view(shape, g, w, h);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, shape_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sb.v.size() * sizeof(ShapeVertex)),
                 sb.v.data(), GL_STREAM_DRAW);
    const GLsizei stride = sizeof(ShapeVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(6 * sizeof(float)));
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(sb.v.size()));
    for (GLuint i = 0; i < 3; ++i) glDisableVertexAttribArray(i);
  }

  void draw_discs(const std::vector<DiscInstance>& d, const ViewGeometry& g, int w, int h,
                  double ring_px) {
    if (d.empty()) return;
    set_view(disc, g, w, h);
    glUniform1f(glGetUniformLocation(disc, "u_ring_px"), static_cast<float>(ring_px));
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, quad_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.size() * sizeof(DiscInstance)),
                 d.data(), GL_STREAM_DRAW);
    const GLsizei stride = sizeof(DiscInstance);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(7 * sizeof(float)));
    for (GLuint i = 1; i <= 4; ++i) glVertexAttribDivisor(i, 1);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(d.size()));
    for (GLuint i = 1; i <= 4; ++i) glVertexAttribDivisor(i, 0);
    for (GLuint i = 0; i <= 4; ++i) glDisableVertexAttribArray(i);
  }

  // A rectangle [x0, x1] x [z0, z1] textured with an nx x nz speed field.
  void draw_field(const std::vector<float>& speed, int nx, int nz, bool nearest, double x0,
                  double z0, double x1, double z1, double vmax, const ViewGeometry& g, int w,
                  int h) {
    set_view(field, g, w, h);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, speed_tex());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, nx, nz, 0, GL_RED, GL_FLOAT, speed.data());
    const GLint filter = nearest ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, lut);
    glUniform1i(glGetUniformLocation(field, "u_speed"), 0);
    glUniform1i(glGetUniformLocation(field, "u_lut"), 1);
    glUniform1f(glGetUniformLocation(field, "u_vmax"), static_cast<float>(vmax));
    const float q[] = {static_cast<float>(x0), static_cast<float>(z0), 0, 0,
                       static_cast<float>(x1), static_cast<float>(z0), 1, 0,
                       static_cast<float>(x0), static_cast<float>(z1), 0, 1,
                       static_cast<float>(x1), static_cast<float>(z1), 1, 1};
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, field_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof q, q, GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glDisableVertexAttribArray(0);
    glDisableVertexAttribArray(1);
    glActiveTexture(GL_TEXTURE0);
  }
  GLuint speed_tex() const { return speed_texture; }

  // The field coloured on the CPU (field_pixels.hpp), written into the frame's pixels.
  void draw_field_pixels(const FieldPixels& px) {
    if (!px.rgba.empty()) target.write(px.x, px.y, px.width, px.height, px.rgba.data());
  }
};

Renderer::Renderer(RenderSettings settings, std::string dir)
    : settings_(std::move(settings)), gl_(std::make_unique<Gl>()) {
  color_table(settings_.colormap);  // throws on an unknown map
  gl_->context = make_offscreen_context();
  Gl& g = *gl_;
  g.disc = load_program(dir, "disc");
  g.points = load_program(dir, "points");
  g.field = load_program(dir, "field");
  g.shape = load_program(dir, "shape");
  glGenVertexArrays(1, &g.vao);
  GLuint buffers[5];
  glGenBuffers(5, buffers);
  g.quad_vbo = buffers[0], g.instance_vbo = buffers[1], g.points_vbo = buffers[2];
  g.field_vbo = buffers[3], g.shape_vbo = buffers[4];
  const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, g.quad_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  GLuint tex[2];
  glGenTextures(2, tex);
  g.lut = tex[0], g.speed_texture = tex[1];
  for (GLuint t : tex) {
    glBindTexture(GL_TEXTURE_2D, t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  g.upload_lut(settings_.colormap);
  g.target.ensure(settings_.width, settings_.height);

  IMGUI_CHECKVERSION();
  g.imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(g.imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  if (!ImGui_ImplOpenGL3_Init("#version 330 core") || !ImGui_ImplOpenGL3_CreateDeviceObjects())
    throw std::runtime_error("Dear ImGui: the OpenGL3 backend does not start");
  // The font atlas read without filtering. Glyphs and filled shapes are drawn at whole
  // pixels, one texel a pixel, so their texels are read at their centres and the picture
  // is the same; only a one-pixel line at a fractional height (a colour-bar tick) is drawn
  // on its nearest row instead of shared between two. llvmpipe's unfiltered reads make
  // the overlay and the panel cheaper to shade.
  glBindTexture(GL_TEXTURE_2D,
                static_cast<GLuint>(reinterpret_cast<std::intptr_t>(io.Fonts->TexID)));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

Renderer::~Renderer() {
  try {
    gl_->context->make_current();
  } catch (...) {
  }
  if (gl_->imgui) {
    ImGui::SetCurrentContext(gl_->imgui);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(gl_->imgui);
  }
  Gl& g = *gl_;
  glDeleteProgram(g.disc);
  glDeleteProgram(g.points);
  glDeleteProgram(g.field);
  glDeleteProgram(g.shape);
  const GLuint buffers[] = {g.quad_vbo, g.instance_vbo, g.points_vbo, g.field_vbo, g.shape_vbo};
  glDeleteBuffers(5, buffers);
  const GLuint tex[] = {g.lut, g.speed_texture};
  glDeleteTextures(2, tex);
  glDeleteVertexArrays(1, &g.vao);
}

std::string Renderer::context_description() const { return gl_->context->description(); }

void Renderer::add_history(double t, double theta) {
  hist_t_.push_back(static_cast<float>(t));
  hist_theta_.push_back(static_cast<float>(theta));
}

ViewGeometry Renderer::view_geometry(const Snapshot& s, const FrameInfo& info) const {
  ViewGeometry g;
  const double w = settings_.width, h = settings_.height, aspect = w / h;
  const std::size_t n = s.beads.size();
  const bool have_box = info.box.minCoeff() > 0;
  Vec3 mean = Vec3::Zero();
  for (const auto& x : s.beads.x) mean += x;
  if (n) mean /= static_cast<double>(n);
  if (have_box && (settings_.whole_box || n == 0)) {
    g.cx = 0.5 * info.box.x();
    g.cz = 0.5 * info.box.z();
    g.half_height = 1.02 * std::max(0.5 * info.box.z(), 0.5 * info.box.x() / aspect);
    g.y0 = n ? mean.y() : 0.5 * info.box.y();
  } else if (n) {
    g.cx = mean.x();
    g.cz = mean.z();
    // The chain, whatever its angle: half its touching length, a margin, one radius.
    g.half_height = 1.15 * s.beads.radius * static_cast<double>(n) + s.beads.radius;
    g.y0 = mean.y();
  } else {
    g.half_height = 10;
  }
  if (settings_.extent > 0) g.half_height = settings_.extent;
  g.ppu = h / (2.0 * g.half_height);
  return g;
}

Image Renderer::render(const Snapshot& s, const FrameInfo& info, const ViewGeometry* view) {
  Image img;
  render_into(img, s, info, view);
  return img;
}

void Renderer::render_into(Image& out, const Snapshot& s, const FrameInfo& info,
                           const ViewGeometry* view) {
  Gl& gl = *gl_;
  gl.context->make_current();
  const int w = settings_.width, h = settings_.height;
  gl.target.ensure(w, h);
  gl.upload_lut(settings_.colormap);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const bool fig4 = settings_.view == "fig4";
  if (fig4)
    glClearColor(1, 1, 1, 1);
  else
    glClearColor(0.08f, 0.08f, 0.10f, 1);
  // Fig. 2 clears only where its speed field does not cover the whole frame (draw_fig2).
  if (fig4) glClear(GL_COLOR_BUFFER_BIT);
  const ViewGeometry g = view ? *view : view_geometry(s, info);
  if (fig4)
    draw_fig4(s, info, g);
  else
    draw_fig2(s, info, g);
  if (settings_.overlay.enabled || panel_.widgets) draw_imgui(s, info, g);
  gl.target.read_into(out);
}

namespace {

// Samples without fluid (bead interiors) take the mean of their neighbours with fluid, a
// few rings deep, so the linear filtering between samples does not blend a dark rim of
// zero speed into the liquid at a bead's edge (the bead is drawn over its interior).
void fill_from_neighbours(std::vector<float>& speed, std::vector<unsigned char> empty, int nx,
                          int nz) {
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<unsigned char> next = empty;
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(nx) +
                              static_cast<std::size_t>(i);
        if (!empty[c]) continue;
        float sum = 0;
        int n = 0;
        for (int b = std::max(0, k - 1); b <= std::min(nz - 1, k + 1); ++b)
          for (int a = std::max(0, i - 1); a <= std::min(nx - 1, i + 1); ++a) {
            const std::size_t d = static_cast<std::size_t>(b) * static_cast<std::size_t>(nx) +
                                  static_cast<std::size_t>(a);
            if (!empty[d]) {
              sum += speed[d];
              ++n;
            }
          }
        if (n) {
          speed[c] = sum / static_cast<float>(n);
          next[c] = 0;
        }
      }
    empty.swap(next);
  }
}

}  // namespace

// The slice |y - y0| <= slab/2 of the fluid particles as discs coloured by speed
// (render.fluid = "points").
void Renderer::draw_slab_points(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g) {
  Gl& gl = *gl_;
  const int w = settings_.width, h = settings_.height;
  const double half = 0.5 * settings_.slab;
  std::vector<float> pts;
  pts.reserve(3 * 1024);
  float vmax = 0;
  const auto& fx = s.fluid->x;
  const auto& fv = s.fluid->v;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    if (std::abs(static_cast<double>(fx[i].y()) - g.y0) > half) continue;
    const float sp = i < fv.size() ? fv[i].norm() : 0.0f;
    pts.push_back(fx[i].x());
    pts.push_back(fx[i].z());
    pts.push_back(sp);
    vmax = std::max(vmax, sp);
  }
  vmax_ = settings_.color_max > 0 ? settings_.color_max : (vmax > 0 ? vmax : 1.0);
  if (!pts.empty()) {
    const double diameter = settings_.point_size > 0    ? settings_.point_size
                            : info.particle_spacing > 0 ? info.particle_spacing
                                                        : 1.0 / 3.0;
    const double px = std::clamp(diameter * g.ppu, 1.0, 64.0);
    gl.set_view(gl.points, g, w, h);
    glUniform1f(glGetUniformLocation(gl.points, "u_point_px"), static_cast<float>(px));
    glUniform1f(glGetUniformLocation(gl.points, "u_vmax"), static_cast<float>(vmax_));
    glUniform1i(glGetUniformLocation(gl.points, "u_lut"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl.lut);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(gl.vao);
    glBindBuffer(GL_ARRAY_BUFFER, gl.points_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pts.size() * sizeof(float)), pts.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 3 * sizeof(float),
                          reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 3 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(pts.size() / 3));
    glDisableVertexAttribArray(0);
    glDisableVertexAttribArray(1);
  }
}

namespace {

// A 64-bit hash of an array of values, 8 bytes at a time (multiply and xor-shift).
template <class T>
void mix_bytes(std::uint64_t& hsh, const T* data, std::size_t count) {
  const auto* b = reinterpret_cast<const unsigned char*>(data);
  const std::size_t n = count * sizeof(T);
  std::size_t i = 0;
  // Four independent lanes of 8 bytes (a chain of multiplies each), folded at the end.
  std::uint64_t lane[4] = {hsh, hsh ^ 1, hsh ^ 2, hsh ^ 3};
  for (; i + 32 <= n; i += 32)
    for (int k = 0; k < 4; ++k) {
      std::uint64_t w;
      std::memcpy(&w, b + i + 8 * k, 8);
      lane[k] = (lane[k] ^ w) * 0x9E3779B97F4A7C15ull;
      lane[k] ^= lane[k] >> 29;
    }
  for (const std::uint64_t l : lane) hsh = ((hsh ^ l) * 0x9E3779B97F4A7C15ull) ^ (hsh >> 29);
  for (; i < n; ++i) hsh = (hsh ^ b[i]) * 1099511628211ull;
}
template <class T>
void mix(std::uint64_t& hsh, const T& v) {
  mix_bytes(hsh, &v, 1);
}

}  // namespace

const SliceField& Renderer::slice_field(const Snapshot& s, const FrameInfo& info,
                                        const SliceGrid& grid, double h, double dx) {
  // The key: a hash of everything the field depends on (every particle's position and
  // velocity: one pass over the arrays, against a kernel sum over each sample's reach).
  std::uint64_t key = 1469598103934665603ull;
  for (const double v : {s.t, grid.x0, grid.z0, grid.y0, grid.spacing, h, dx, info.box.x(),
                         info.box.y(), info.box.z(), s.beads.radius})
    mix(key, v);
  mix(key, s.step);
  mix(key, grid.nx);
  mix(key, grid.nz);
  const auto& fx = s.fluid->x;
  const auto& fv = s.fluid->v;
  mix(key, fx.size());
  mix(key, fv.size());
  mix_bytes(key, fx.data(), fx.size());
  mix_bytes(key, fv.data(), fv.size());
  for (const Vec3& b : s.beads.x) mix(key, b);
  if (!slice_cache_.valid || slice_cache_.key != key) {
    slice_cache_.field = sph_slice_field_refined(*s.fluid, s.beads, info.box, h, dx, grid);
    slice_cache_.key = key;
    slice_cache_.valid = true;
  }
  return slice_cache_.field;
}

void Renderer::draw_fig2(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g) {
  Gl& gl = *gl_;
  const int w = settings_.width, h = settings_.height;
  const bool particles = s.fluid && !s.fluid->x.empty();
  const bool marks = settings_.arrows || settings_.flow_lines;
  // A bead-level model's implied flow (implied_flow.hpp).
  const std::function<Vec3(const Vec3&)> implied =
      particles ? nullptr : implied_velocity(s.beads, info.implied_flow);
  // The SPH interpolant of the velocity on the plane y = y0 (sph_slice_field.hpp): the
  // picture of render.fluid = "field", and the velocity the flow marks follow.
  // The renderer's cached field, read in place.
  SliceGrid grid;
  static const SliceField kNoField;
  const SliceField* fieldp = &kNoField;
  if (particles && (settings_.fluid == "field" || marks)) {
    const double dx = info.particle_spacing > 0 ? info.particle_spacing : 1.0 / 3.0;
    const double hk = info.smoothing_length > 0 ? info.smoothing_length : dx;
    grid = view_slice_grid(g.cx, g.cz, g.y0, g.ppu, w, h, settings_.grid, hk);
    fieldp = &slice_field(s, info, grid, hk, dx);
  }
  const SliceField& field = *fieldp;
  // The frame's background, unless the field's pixels below replace every one of them
  // (llvmpipe would clear 3.7 MB at 1280 x 720 only to have it written over).
  auto clear_unless_covered = [&] {
    const FieldPixels& f = field_pixels_;
    if (f.x > 0 || f.y > 0 || f.width < w || f.height < h) glClear(GL_COLOR_BUFFER_BIT);
  };
  if (particles && settings_.fluid == "field") {
    // Coloured with bilinear interpolation between the samples (field_pixels.hpp).
    const double spacing = grid.spacing;
    std::vector<float> speed(field.u.size());
    float vmax = 0;
    for (std::size_t i = 0; i < speed.size(); ++i) {
      speed[i] = static_cast<float>(field.u[i].norm());
      if (!field.no_fluid[i]) vmax = std::max(vmax, speed[i]);
    }
    fill_from_neighbours(speed, field.no_fluid, grid.nx, grid.nz);
    vmax_ = settings_.color_max > 0 ? settings_.color_max : (vmax > 0 ? vmax : 1.0);
    colour_field(speed, grid.nx, grid.nz, grid.x0, grid.z0, grid.x0 + grid.nx * spacing,
                 grid.z0 + grid.nz * spacing, vmax_, color_table(settings_.colormap), g.cx, g.cz,
                 g.ppu, w, h, field_pixels_);
    clear_unless_covered();
    gl.draw_field_pixels(field_pixels_);
  } else if (particles) {
    glClear(GL_COLOR_BUFFER_BIT);
    draw_slab_points(s, info, g);
  } else if (s.beads.size()) {
    // Bead-level model: the flow it implies, sampled every `grid` pixels.
    const int step = settings_.grid;
    const int nx = (w + step - 1) / step, nz = (h + step - 1) / step;
    const double spacing = step / g.ppu;
    const double x0 = g.cx - 0.5 * w / g.ppu, z0 = g.cz - 0.5 * h / g.ppu;
    std::vector<unsigned char> inside;
    const std::vector<float> speed =
        speed_grid(s.beads, implied, x0, z0, g.y0, spacing, nx, nz, &inside);
    float vmax = 0;
    for (std::size_t i = 0; i < speed.size(); ++i)
      if (!inside[i]) vmax = std::max(vmax, speed[i]);
    vmax_ = settings_.color_max > 0 ? settings_.color_max : (vmax > 0 ? vmax : 1.0);
    colour_field(speed, nx, nz, x0, z0, x0 + nx * spacing, z0 + nz * spacing, vmax_,
                 color_table(settings_.colormap), g.cx, g.cz, g.ppu, w, h, field_pixels_);
    clear_unless_covered();
    gl.draw_field_pixels(field_pixels_);
  } else {
    glClear(GL_COLOR_BUFFER_BIT);
  }
  if (marks && (particles || s.beads.size())) {
    PlaneVelocity u;
    if (particles) {
      u = [&](double x, double z, Vec3& out) { return sample_slice_field(field, grid, x, z, out); };
    } else {
      u = [&](double x, double z, Vec3& out) {
        const Vec3 p(x, g.y0, z);
        for (const auto& b : s.beads.x)
          if ((p - b).norm() < s.beads.radius) return false;
        out = implied(p);
        return true;
      };
    }
    draw_flow_marks(s, g, u);
  }
  std::vector<DiscInstance> discs;
  for (const auto& x : s.beads.x)
    discs.push_back({static_cast<float>(x.x()),
                     static_cast<float>(x.z()),
                     static_cast<float>(s.beads.radius),
                     {0.86f, 0.86f, 0.86f, 1.0f},
                     {0.22f, 0.22f, 0.22f, 1.0f}});
  gl.draw_discs(discs, g, w, h, 1.5);
}

void Renderer::draw_flow_marks(const Snapshot& s, const ViewGeometry& g, const PlaneVelocity& u) {
  const int w = settings_.width, h = settings_.height;
  FlowView v;
  v.x0 = g.cx - 0.5 * w / g.ppu;
  v.x1 = g.cx + 0.5 * w / g.ppu;
  v.z0 = g.cz - 0.5 * h / g.ppu;
  v.z1 = g.cz + 0.5 * h / g.ppu;
  v.cx = g.cx;
  v.cz = g.cz;
  if (s.beads.size()) {  // the chain's centre, also when the view frames the whole box
    Vec3 mean = Vec3::Zero();
    for (const auto& x : s.beads.x) mean += x;
    mean /= static_cast<double>(s.beads.size());
    v.cx = mean.x();
    v.cz = mean.z();
  }
  v.omega = s.omega;
  ShapeBuilder sb;
  sb.ppu = g.ppu;
  if (settings_.flow_lines)
    for (const auto& line : flow_lines(u, v, 48 / g.ppu, 2 / g.ppu, 0.5 * h / g.ppu))
      for (std::size_t k = 1; k < line.size(); ++k)
        sb.line(line[k - 1].x(), line[k - 1].z(), line[k].x(), line[k].z(), 1.0,
                {0.95f, 0.95f, 0.95f, 0.55f});
  if (settings_.arrows)
    for (const Segment& a : velocity_arrows(u, v, 40 / g.ppu, settings_.color_max))
      sb.line(a.x0, a.z0, a.x1, a.z1, 1.5, {1.0f, 1.0f, 1.0f, 0.9f});
  gl_->draw_shapes(sb, g, w, h);
}

void Renderer::draw_fig4(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g) {
  Gl& gl = *gl_;
  const int w = settings_.width, h = settings_.height;
  const double a = s.beads.radius;
  const std::size_t n = s.beads.size();
  const double psi = s.field_phase;
  const double reach = n ? 1.1 * a * static_cast<double>(n) : g.half_height * 0.9;
  ShapeBuilder sb;
  sb.ppu = g.ppu;
  // Repulsion sectors: bond orientations beyond theta_c from B, i.e. within
  // pi/2 - theta_c of the normal to B, on both sides.
  const double open = 0.5 * kPi - kThetaC;
  for (double side : {0.5 * kPi, -0.5 * kPi})
    sb.sector(g.cx, g.cz, psi + side - open, psi + side + open, reach, {0.80f, 0.80f, 0.84f, 1.0f});
  // Field direction, dashed, through the chain's centre.
  const double ex = std::cos(psi), ez = std::sin(psi);
  sb.dashed(g.cx - reach * ex, g.cz - reach * ez, g.cx + reach * ex, g.cz + reach * ez, 0.6 * a,
            0.4 * a, 2.5, {0.10f, 0.30f, 0.90f, 1.0f});
  // Bonds of the backbone; broken ones (surface gap at the breakup threshold) marked.
  for (const auto& [i, j] : backbone(s.beads.x)) {
    const Vec3& p = s.beads.x[static_cast<std::size_t>(i)];
    const Vec3& q = s.beads.x[static_cast<std::size_t>(j)];
    const double gap = (p - q).norm() - 2 * a;
    const bool broken = std::isfinite(info.breakup_gap) && gap >= info.breakup_gap;
    if (!broken) {
      sb.line(p.x(), p.z(), q.x(), q.z(), 1.5, {0.25f, 0.25f, 0.25f, 1.0f});
      continue;
    }
    const Rgba mark{0.95f, 0.45f, 0.0f, 1.0f};
    sb.dashed(p.x(), p.z(), q.x(), q.z(), 0.25 * a, 0.2 * a, 1.5, mark);
    const double mx = 0.5 * (p.x() + q.x()), mz = 0.5 * (p.z() + q.z()), c = 0.35 * a;
    sb.line(mx - c, mz - c, mx + c, mz + c, 3.0, mark);
    sb.line(mx - c, mz + c, mx + c, mz - c, 3.0, mark);
  }
  gl.draw_shapes(sb, g, w, h);
  // Bead centres: red circles (like Fig. 4, not at the beads' size).
  std::vector<DiscInstance> discs;
  for (const auto& x : s.beads.x)
    discs.push_back({static_cast<float>(x.x()),
                     static_cast<float>(x.z()),
                     static_cast<float>(0.45 * a),
                     {1.0f, 1.0f, 1.0f, 0.0f},
                     {0.85f, 0.08f, 0.08f, 1.0f}});
  gl.draw_discs(discs, g, w, h, 2.0);
}

// One ImGui frame: the panel's input, the overlay (when enabled), the panel's widgets.
void Renderer::draw_imgui(const Snapshot& s, const FrameInfo& info, const ViewGeometry& g) {
  ImGui::SetCurrentContext(gl_->imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize =
      ImVec2(static_cast<float>(settings_.width), static_cast<float>(settings_.height));
  io.DeltaTime = 1.0f / 30.0f;
  if (panel_.input) panel_.input(io);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  if (settings_.overlay.enabled) draw_overlay(s, info, g);
  if (panel_.widgets) panel_.widgets();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

// Live plot of theta(t) against theta_c and pi/4 (Fig. 3), bottom left of a w x h frame.
void Renderer::draw_theta_plot(ImDrawList* dl, float w, float h) const {
  const ImU32 white = im_color(240, 240, 240), panel = im_color(0, 0, 0, 150);
  const float pw = std::clamp(0.34f * w, 110.0f, 420.0f),
              ph = std::clamp(0.30f * h, 64.0f, 220.0f);
  const ImVec2 p0(4, h - ph - 4), p1(4 + pw, h - 4);
  dl->AddRectFilled(p0, p1, panel, 3.0f);
  const ImVec2 a0(p0.x + 26, p0.y + 16), a1(p1.x - 8, p1.y - 8);  // axes box
  dl->AddText(ImVec2(a0.x + 4, p0.y + 2), white,
              pw < 160 ? "theta [deg]" : "theta(t) [deg]");  // right of the "90"
  dl->AddRect(a0, a1, im_color(160, 160, 160));
  const float ymax = 90.0f;
  auto ypix = [&](float deg) {
    return a1.y - (a1.y - a0.y) * std::clamp(deg / ymax, 0.0f, 1.0f);
  };
  dl->AddText(ImVec2(p0.x + 4, a0.y - 6), white, "90");
  dl->AddText(ImVec2(p0.x + 10, a1.y - 8), white, "0");
  const float yc = ypix(static_cast<float>(kThetaC * 180 / kPi)), y45 = ypix(45.0f);
  dl->AddLine(ImVec2(a0.x, yc), ImVec2(a1.x, yc), im_color(255, 120, 40), 1.5f);
  for (float x = a0.x; x < a1.x; x += 8.0f)  // pi/4, dashed
    dl->AddLine(ImVec2(x, y45), ImVec2(std::min(x + 4.0f, a1.x), y45), white, 1.0f);
  dl->AddText(ImVec2(a1.x - ImGui::CalcTextSize("theta_c").x - 2, yc - 14),
              im_color(255, 120, 40), "theta_c");
  dl->AddText(ImVec2(a0.x + 2, y45 + 1), white, "pi/4");
  if (!hist_t_.empty()) {
    const float t0 = hist_t_.front(), t1 = std::max(hist_t_.back(), t0 + 1e-6f);
    const std::size_t stride =
        std::max<std::size_t>(1, hist_t_.size() / static_cast<std::size_t>(2 * (a1.x - a0.x)));
    std::vector<ImVec2> run;
    auto flush = [&] {
      if (run.size() >= 2)
        dl->AddPolyline(run.data(), static_cast<int>(run.size()), im_color(90, 200, 255), 0,
                        1.5f);
      run.clear();
    };
    for (std::size_t i = 0; i < hist_t_.size(); i += stride) {
      const float th = hist_theta_[i];
      if (!std::isfinite(th)) {
        flush();
        continue;
      }
      run.emplace_back(a0.x + (a1.x - a0.x) * (hist_t_[i] - t0) / (t1 - t0),
                       ypix(std::abs(th) * 57.29578f));
    }
    flush();
  }

}

// Colour bar and scale of the Fig. 2 view, right.
void Renderer::draw_colour_bar(ImDrawList* dl, float w, float h) const {
  const ImU32 white = im_color(240, 240, 240), panel = im_color(0, 0, 0, 150);
  const ColorTable& t = color_table(settings_.colormap);
  const float bh = std::clamp(0.5f * h, 40.0f, 400.0f), bw = 12.0f;
  // Ticks at 1, 2 or 5 times a power of ten, and the top of the scale itself.
  const std::string top = fmt::format("{:.3g}", vmax_);
  const char* const title = "|v| [a/t]";
  std::vector<Tick> ticks = linear_ticks(0, vmax_, 4);
  float label_w = ImGui::CalcTextSize(top.c_str()).x;
  for (const Tick& k : ticks) label_w = std::max(label_w, ImGui::CalcTextSize(k.label.c_str()).x);
  const float x1 = std::min(w - 10 - label_w - 10, w - 4 - ImGui::CalcTextSize(title).x),
              x0 = x1 - bw;
  const float y0 = 0.5f * (h - bh), y1 = y0 + bh;
  dl->AddRectFilled(ImVec2(x0 - 4, y0 - 20), ImVec2(w - 4, y1 + 6), panel, 3.0f);
  const int segments = 64;
  for (int i = 0; i < segments; ++i) {
    const auto& c = t[static_cast<std::size_t>((255 * i + (segments - 1) / 2) / (segments - 1))];
    const float ya = y1 - bh * static_cast<float>(i + 1) / segments,
                yb = y1 - bh * static_cast<float>(i) / segments;
    dl->AddRectFilled(ImVec2(x0, ya), ImVec2(x1, yb), im_color(c[0], c[1], c[2]));
  }
  dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), white);
  dl->AddText(ImVec2(x0, y0 - 17), white, title);
  const float line_h = ImGui::GetTextLineHeight();
  float last_y = 1e9f;  // the highest label so far: labels one line apart at least
  for (const Tick& k : ticks) {
    const float y = y1 - bh * static_cast<float>(k.value / vmax_);
    dl->AddLine(ImVec2(x1, y), ImVec2(x1 + 4, y), white);
    if (last_y - y < line_h) continue;
    dl->AddText(ImVec2(x1 + 7, y - 0.5f * line_h), white, k.label.c_str());
    last_y = y;
  }
  // The top of the scale (the frame's largest speed, or color_max), where it has room.
  if (last_y - y0 >= line_h) {
    dl->AddLine(ImVec2(x1, y0), ImVec2(x1 + 4, y0), white);
    dl->AddText(ImVec2(x1 + 7, y0 - 0.5f * line_h), white, top.c_str());
  }

}

void Renderer::draw_overlay(const Snapshot& s, const FrameInfo& info, const ViewGeometry&) {
  const float w = static_cast<float>(settings_.width), h = static_cast<float>(settings_.height);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();  // under a panel's windows
  const OverlaySettings& o = settings_.overlay;
  const ImU32 white = im_color(240, 240, 240), panel = im_color(0, 0, 0, 150);

  // Text block, top left.
  std::vector<std::string> lines;
  if (o.time) lines.push_back(fmt::format("t = {:.2f}   step {}", s.t, s.step));
  if (o.omega)
    lines.push_back(std::isfinite(info.omega_c) && info.omega_c > 0
                        ? fmt::format("omega/w_c = {:.3f} (Eq. 27)", s.omega / info.omega_c)
                        : fmt::format("omega = {:.4g}", s.omega));
  if (o.angle)
    lines.push_back(
        std::isfinite(info.central_angle)
            ? fmt::format("theta = {:.1f} deg (theta_c = 54.7)", info.central_angle * 180 / kPi)
            : std::string("theta = -- (chain broken)"));
  if (o.fragments) lines.push_back(fmt::format("fragments = {}", info.fragments));
  if (o.speed)
    lines.push_back(std::isfinite(info.steps_per_second)
                        ? fmt::format("{:.0f} steps/s", info.steps_per_second)
                        : std::string("-- steps/s"));
  if (!lines.empty()) {
    const float lh = ImGui::GetTextLineHeightWithSpacing();
    float tw = 0;
    for (const auto& l : lines) tw = std::max(tw, ImGui::CalcTextSize(l.c_str()).x);
    dl->AddRectFilled(ImVec2(4, 4), ImVec2(12 + tw, 8 + lh * static_cast<float>(lines.size())),
                      panel, 3.0f);
    for (std::size_t i = 0; i < lines.size(); ++i)
      dl->AddText(ImVec2(8, 6 + lh * static_cast<float>(i)), white, lines[i].c_str());
  }

  if (o.plot) draw_theta_plot(dl, w, h);
  if (o.colorbar && settings_.view == "fig2") draw_colour_bar(dl, w, h);
}

Image Renderer::render_ramp(const std::string& colormap, int width, int height) {
  Gl& gl = *gl_;
  gl.context->make_current();
  gl.target.ensure(width, height);
  gl.upload_lut(colormap);
  gl.target.bind();
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  // One texel per column: s = round(255 i / (w - 1)) / 255 hits colour-table entries exactly.
  std::vector<float> speed(static_cast<std::size_t>(width));
  for (int i = 0; i < width; ++i)
    speed[static_cast<std::size_t>(i)] =
        static_cast<float>(std::lround(255.0 * i / std::max(1, width - 1))) / 255.0f;
  ViewGeometry g;
  g.cx = 0.5 * width;
  g.cz = 0.5 * height;
  g.ppu = 1;
  const int top = height / 2;
  gl.draw_field(speed, width, 1, true, 0, height - top, width, height, 1.0, g, width, height);
  gl.upload_lut("gray");
  gl.draw_field(speed, width, 1, true, 0, 0, width, height - top, 1.0, g, width, height);
  Image img = gl.target.read();
  gl.upload_lut(settings_.colormap);
  gl.target.ensure(settings_.width, settings_.height);
  return img;
}

}  // namespace magchain
