#pragma once
// The offscreen target every GL pass draws into: the Framebuffer's buffers as attachments
// (0 colour RGBA32F, 1 linear and window depth RG32F, 2 normal RGBA32F, 3 iterations and
// instance id RG32I) plus a 32-bit float depth buffer. Read back top row first, as the
// compute path writes its buffers.
#include <glm/glm.hpp>

#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"

namespace triview {

class FrameTarget {
 public:
  FrameTarget(int width, int height);

  // Binds the target for drawing, sets the viewport and clears every attachment to what a
  // miss leaves: the background, depth `far_plane` (window depth 1), normal 0, iterations 0,
  // instance TRIVIEW_NO_INSTANCE.
  void bind_and_clear(const glm::vec4& background, float far_plane);
  // The attachments `outputs` names (colour always), after the GL work has finished.
  Framebuffer read(const Outputs& outputs) const;

  GLuint framebuffer() const { return framebuffer_.get(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  GlTexture color_, depth_pair_, normal_, ids_, depth_buffer_;
  GlFramebuffer framebuffer_;
};

}  // namespace triview
