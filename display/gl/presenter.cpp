#include "display/gl/presenter.hpp"

#include <vector>

namespace triview {
namespace {

// A texture holding `values` (components per pixel as `format` says), or a 1x1 one when the
// frame lacks that buffer.
template <class T>
GlTexture upload(GLenum internal_format, GLenum format, GLenum type, int width, int height,
                 const std::vector<T>& values) {
  if (values.empty()) return make_texture(internal_format, 1, 1);
  GlTexture texture = make_texture(internal_format, width, height);
  gl::glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::glTextureSubImage2D(texture.get(), 0, 0, 0, width, height, format, type, values.data());
  gl::check_errors("uploading a frame to GL");
  return texture;
}

}  // namespace

Presenter::Presenter()
    : linear_(make_program("glsl/fullscreen.vert.glsl", "glsl/present.frag.glsl", {{"ENCODE_SRGB", "0"}})),
      srgb_(make_program("glsl/fullscreen.vert.glsl", "glsl/present.frag.glsl", {{"ENCODE_SRGB", "1"}})),
      empty_(make_vertex_array()) {}

void Presenter::draw(const Framebuffer& frame, GLuint target, bool encode_srgb) {
  const int w = frame.width, h = frame.height;
  std::vector<float> depth_pairs;
  for (std::size_t i = 0; i < frame.depth.size(); ++i)
    depth_pairs.insert(depth_pairs.end(), {frame.depth[i], frame.gl_depth[i]});
  std::vector<glm::vec4> normals;
  for (const glm::vec3& n : frame.normal) normals.emplace_back(n, 0.0f);
  std::vector<GLint> ids;
  if (!frame.iterations.empty() || !frame.instance_id.empty())
    for (std::size_t i = 0; i < frame.color.size(); ++i)
      ids.insert(ids.end(), {frame.iterations.empty() ? 0 : frame.iterations[i],
                             frame.instance_id.empty() ? -1 : frame.instance_id[i]});
  const GlTexture color = upload(GL_RGBA32F, GL_RGBA, GL_FLOAT, w, h, frame.color);
  const GlTexture depth = upload(GL_RG32F, GL_RG, GL_FLOAT, w, h, depth_pairs);
  const GlTexture normal = upload(GL_RGBA32F, GL_RGBA, GL_FLOAT, w, h, normals);
  const GlTexture id = upload(GL_RG32I, GL_RG_INTEGER, GL_INT, w, h, ids);

  gl::glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  gl::glViewport(0, 0, w, h);
  gl::glDisable(GL_DEPTH_TEST);
  gl::glDisable(GL_CULL_FACE);
  gl::glUseProgram(encode_srgb ? srgb_.get() : linear_.get());
  gl::glBindTextureUnit(0, color.get());
  gl::glBindTextureUnit(1, depth.get());
  gl::glBindTextureUnit(2, normal.get());
  gl::glBindTextureUnit(3, id.get());
  gl::glBindVertexArray(empty_.get());
  gl::glDrawArrays(GL_TRIANGLES, 0, 3);
  gl::glFinish();
  gl::check_errors("presenting a frame");
}

Framebuffer Presenter::round_trip(const Framebuffer& frame) {
  FrameTarget target(frame.width, frame.height);
  target.bind_and_clear(glm::vec4(0), 0.0f);
  draw(frame, target.framebuffer(), false);
  return target.read(frame.outputs);
}

}  // namespace triview
