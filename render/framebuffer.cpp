#include "render/framebuffer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "render/gl.hpp"

namespace magchain {

Framebuffer::~Framebuffer() {
  if (color_) glDeleteTextures(1, &color_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
}

void Framebuffer::ensure(int w, int h) {
  if (fbo_ && w == w_ && h == h_) {
    bind();
    return;
  }
  if (!fbo_) glGenFramebuffers(1, &fbo_);
  if (!color_) glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL: cannot make a " + std::to_string(w) + " x " + std::to_string(h) +
                             " framebuffer");
  w_ = w;
  h_ = h;
}

void Framebuffer::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

void Framebuffer::write(int x, int y, int w, int h, const unsigned char* rgba) const {
  glBindTexture(GL_TEXTURE_2D, color_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

Image Framebuffer::read() const {
  Image img;
  read_into(img);
  return img;
}

void Framebuffer::read_into(Image& img) const {
  bind();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = static_cast<std::size_t>(w_) * 4;
  img.width = w_;
  img.height = h_;
  img.rgba.resize(row * static_cast<std::size_t>(h_));  // every byte is written below
  // GL's rows are bottom first, an image's top first: Mesa turns them over as it reads
  // (GL_MESA_pack_invert), otherwise the rows are read into a buffer and copied over.
  if (pack_invert()) {
    glPixelStorei(GL_PACK_INVERT_MESA, GL_TRUE);
    glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    glPixelStorei(GL_PACK_INVERT_MESA, GL_FALSE);
  } else {
    std::vector<std::uint8_t> raw(img.rgba.size());
    glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    for (int y = 0; y < h_; ++y)
      std::copy_n(raw.data() + static_cast<std::size_t>(h_ - 1 - y) * row, row,
                  img.rgba.data() + static_cast<std::size_t>(y) * row);
  }
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error(fmt::format("OpenGL error 0x{:x} while rendering", err));
  // Opaque: the alpha byte (the fourth: the word's highest on the little-endian machines
  // this builds for) set, 16 pixels at a time through a local block (vectorised).
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
  constexpr std::size_t kBlock = 16;
  std::uint8_t* p = img.rgba.data();
  const std::size_t pixels = img.rgba.size() / 4;
  std::size_t i = 0;
  for (; i + kBlock <= pixels; i += kBlock) {
    std::uint32_t px[kBlock];
    std::memcpy(px, p + 4 * i, sizeof px);
    for (std::uint32_t& v : px) v |= 0xff000000u;
    std::memcpy(p + 4 * i, px, sizeof px);
  }
  for (; i < pixels; ++i) p[4 * i + 3] = 0xff;
}

bool Framebuffer::pack_invert() const {
  if (pack_invert_ < 0) {
    pack_invert_ = 0;
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
      const auto* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
      if (name && std::string_view(name) == "GL_MESA_pack_invert") pack_invert_ = 1;
    }
  }
  return pack_invert_ == 1;
}

}  // namespace magchain
