#include "render/framebuffer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "render/gl.hpp"

namespace magchain {

Framebuffer::~Framebuffer() {
  if (color_) glDeleteRenderbuffers(1, &color_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
}

void Framebuffer::ensure(int w, int h) {
  if (fbo_ && w == w_ && h == h_) {
    bind();
    return;
  }
  if (!fbo_) glGenFramebuffers(1, &fbo_);
  if (!color_) glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: cannot make a " + std::to_string(w) + " x " + std::to_string(h) +
                             " framebuffer");
  w_ = w;
  h_ = h;
}

void Framebuffer::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

Image Framebuffer::read() const {
  bind();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_) * 4);
  glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error(fmt::format("OpenGL error 0x{:x} while rendering", err));
  Image img(w_, h_);
  const std::size_t row = static_cast<std::size_t>(w_) * 4;
  for (int y = 0; y < h_; ++y)  // GL rows are bottom first; images top first
    std::copy_n(raw.data() + static_cast<std::size_t>(h_ - 1 - y) * row, row,
                img.rgba.data() + static_cast<std::size_t>(y) * row);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // opaque
  return img;
}

}  // namespace magchain
