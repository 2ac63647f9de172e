#include "display/gl/frame_target.hpp"

#include <algorithm>
#include <vector>

#include "host/core/errors.hpp"
#include "threeview/trace_shared.h"

namespace triview {
namespace {

// GL rows run bottom to top; the Framebuffer's top to bottom.
template <class T>
std::vector<T> read_rows(GLuint framebuffer, GLenum attachment, GLenum format, GLenum type, int width,
                         int height, int components) {
  std::vector<T> flat(std::size_t(width) * height * components);
  gl::glNamedFramebufferReadBuffer(framebuffer, attachment);
  gl::glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  gl::glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::glReadPixels(0, 0, width, height, format, type, flat.data());
  gl::check_errors("reading back a frame");
  std::vector<T> flipped(flat.size());
  const std::size_t row = std::size_t(width) * components;
  for (int y = 0; y < height; ++y)
    std::copy_n(flat.begin() + std::ptrdiff_t(row * (height - 1 - y)), row,
                flipped.begin() + std::ptrdiff_t(row * y));
  return flipped;
}

}  // namespace

FrameTarget::FrameTarget(int width, int height)
    : width_(width),
      height_(height),
      color_(make_texture(GL_RGBA32F, width, height)),
      depth_pair_(make_texture(GL_RG32F, width, height)),
      normal_(make_texture(GL_RGBA32F, width, height)),
      ids_(make_texture(GL_RG32I, width, height)),
      depth_buffer_(make_texture(GL_DEPTH_COMPONENT32F, width, height)) {
  GLuint name = 0;
  gl::glCreateFramebuffers(1, &name);
  framebuffer_ = GlFramebuffer(name);
  gl::glNamedFramebufferTexture(name, GL_COLOR_ATTACHMENT0, color_.get(), 0);
  gl::glNamedFramebufferTexture(name, GL_COLOR_ATTACHMENT1, depth_pair_.get(), 0);
  gl::glNamedFramebufferTexture(name, GL_COLOR_ATTACHMENT2, normal_.get(), 0);
  gl::glNamedFramebufferTexture(name, GL_COLOR_ATTACHMENT3, ids_.get(), 0);
  gl::glNamedFramebufferTexture(name, GL_DEPTH_ATTACHMENT, depth_buffer_.get(), 0);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                            GL_COLOR_ATTACHMENT3};
  gl::glNamedFramebufferDrawBuffers(name, 4, buffers);
  if (gl::glCheckNamedFramebufferStatus(name, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RuntimeError("the GL driver cannot render to float and integer targets of " +
                       std::to_string(width) + "x" + std::to_string(height));
  gl::check_errors("creating a frame target");
}

void FrameTarget::bind_and_clear(const glm::vec4& background, float far_plane) {
  gl::glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.get());
  gl::glViewport(0, 0, width_, height_);
  const float color[4] = {background.r, background.g, background.b, background.a};
  const float depth_pair[4] = {far_plane, 1.0f, 0.0f, 0.0f};
  const float normal[4] = {0, 0, 0, 0};
  const GLint ids[4] = {0, TRIVIEW_NO_INSTANCE, 0, 0};
  const float depth = 1.0f;
  gl::glDepthMask(GL_TRUE);
  gl::glClearBufferfv(GL_COLOR, 0, color);
  gl::glClearBufferfv(GL_COLOR, 1, depth_pair);
  gl::glClearBufferfv(GL_COLOR, 2, normal);
  gl::glClearBufferiv(GL_COLOR, 3, ids);
  gl::glClearBufferfv(GL_DEPTH, 0, &depth);
  gl::check_errors("clearing a frame target");
}

Framebuffer FrameTarget::read(const Outputs& outputs) const {
  Framebuffer fb;
  fb.width = width_;
  fb.height = height_;
  fb.outputs = outputs;
  const std::size_t n = std::size_t(width_) * height_;
  const GLuint f = framebuffer_.get();
  const auto color = read_rows<float>(f, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_FLOAT, width_, height_, 4);
  fb.color.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    fb.color[i] = glm::vec4(color[4 * i], color[4 * i + 1], color[4 * i + 2], color[4 * i + 3]);
  if (outputs.depth) {
    const auto pair = read_rows<float>(f, GL_COLOR_ATTACHMENT1, GL_RG, GL_FLOAT, width_, height_, 2);
    fb.depth.resize(n);
    fb.gl_depth.resize(n);
    for (std::size_t i = 0; i < n; ++i) fb.depth[i] = pair[2 * i], fb.gl_depth[i] = pair[2 * i + 1];
  }
  if (outputs.normal) {
    const auto normal = read_rows<float>(f, GL_COLOR_ATTACHMENT2, GL_RGBA, GL_FLOAT, width_, height_, 4);
    fb.normal.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      fb.normal[i] = glm::vec3(normal[4 * i], normal[4 * i + 1], normal[4 * i + 2]);
  }
  if (outputs.iterations || outputs.instance_id) {
    const auto ids = read_rows<GLint>(f, GL_COLOR_ATTACHMENT3, GL_RG_INTEGER, GL_INT, width_, height_, 2);
    if (outputs.iterations) fb.iterations.resize(n);
    if (outputs.instance_id) fb.instance_id.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (outputs.iterations) fb.iterations[i] = ids[2 * i];
      if (outputs.instance_id) fb.instance_id[i] = ids[2 * i + 1];
    }
  }
  return fb;
}

}  // namespace triview
