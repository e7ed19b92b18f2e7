// An RGBA8 framebuffer object to draw into off-screen (its colour buffer a texture, so that
// a block of pixels made on the CPU is written into it in place), and its pixels read back
// as an Image (top row first, opaque). GL calls need a current context: create, use and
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
  // Replaces the pixels of the rectangle at (x, y) (GL order: row 0 at the bottom), w x h,
  // with rgba (w * h * 4 bytes, rows bottom first), as drawn (no blending).
  void write(int x, int y, int w, int h, const unsigned char* rgba) const;
  // The whole framebuffer; throws std::runtime_error naming a pending GL error.
  Image read() const;
  // The same into `img`, whose buffer is reused when it is already this size (a frame
  // loop then allocates and clears no 3.7 MB image a frame).
  void read_into(Image& img) const;

 private:
  // Whether GL_MESA_pack_invert is there (-1: not asked yet).
  bool pack_invert() const;

  unsigned fbo_ = 0, color_ = 0;
  int w_ = 0, h_ = 0;
  mutable int pack_invert_ = -1;
};

}  // namespace magchain
