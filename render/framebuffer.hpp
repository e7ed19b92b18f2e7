// An RGBA8 framebuffer object to draw into off-screen, and its pixels read back as an
// Image (top row first, opaque). GL calls need a current context: create, use and
// destroy a Framebuffer with the context it was made in current.
#pragma once
#include "render/image.hpp"

namespace magchain {

class Framebuffer {
 public:
  Framebuffer() = default;
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  // Allocates (or re-allocates) the colour buffer at w x h and binds the framebuffer.
  // Throws std::runtime_error when GL cannot make it.
  void ensure(int w, int h);
  void bind() const;
  // The whole framebuffer; throws std::runtime_error naming a pending GL error.
  Image read() const;

 private:
  unsigned fbo_ = 0, color_ = 0;
  int w_ = 0, h_ = 0;
};

}  // namespace magchain
