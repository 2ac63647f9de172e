#pragma once
// The thin display layer: a compute-path Framebuffer shown through GL. Its buffers become
// textures and a full-screen pass draws them to a target: an offscreen FrameTarget (read
// back, bit for bit what went in) or a window (colour only, sRGB-encoded).
#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"

namespace triview {

class Presenter {
 public:
  Presenter();  // needs a current GL context

  // Draws `frame` into the framebuffer `target` (0: the window) over a viewport of the
  // frame's size.
  void draw(const Framebuffer& frame, GLuint target, bool encode_srgb);
  // Through an offscreen target and back: the frame as the display layer shows it.
  Framebuffer round_trip(const Framebuffer& frame);

 private:
  GlProgram linear_, srgb_;
  GlVertexArray empty_;
};

}  // namespace triview
