#include "display/raster/raster_threeview.hpp"

#include "display/raster/raster_frame.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"

namespace triview {

namespace {

// The technique is checked before any GL work is done.
const Scene& threeview_only(const Scene& scene, const TraceAssets& assets) {
  require_threeview(scene);
  if (assets.technique != TRIVIEW_TECHNIQUE_THREEVIEW)
    throw InputError(scene.file.string() + ": the raster path draws threeview impostors only");
  return scene;
}

}  // namespace

void require_threeview(const Scene& scene) {
  if (scene.render.technique != Technique::threeview)
    throw InputError(scene.file.string() +
                     ": render.technique: the raster path draws threeview impostors only, got true_impostor");
}

RasterThreeView::RasterThreeView(const Scene& scene, const TraceAssets& assets)
    : scene_(threeview_only(scene, assets)),
      variant_(raster_variant(scene)),
      program_(make_program("glsl/raster_threeview.vert.glsl", "glsl/raster_threeview.frag.glsl",
                            raster_defines(scene))),
      empty_(make_vertex_array()),
      target_(scene.camera.width, scene.camera.height) {
  if (assets.impostors.size() != scene.objects.size())
    throw RuntimeError("one impostor per scene object expected");
  const std::vector<glm::vec4>& texels = assets.texels;
  const std::vector<glm::vec4>& attributes = assets.attributes;
  const std::vector<TraceImpostor>& packed = assets.impostors;
  const SceneInstances instances = scene_instances(scene);
  instance_count_ = int(instances.instances.size());
  texels_ = make_buffer(texels.data(), texels.size() * sizeof(glm::vec4));
  attributes_ = make_buffer(attributes.data(), attributes.size() * sizeof(glm::vec4));
  instances_ = make_buffer(instances.instances.data(), instances.instances.size() * sizeof(TraceInstance));
  placements_ =
      make_buffer(instances.placements.data(), instances.placements.size() * sizeof(TracePlacement));
  impostors_ = make_buffer(packed.data(), packed.size() * sizeof(TraceImpostor));
  set_frame_uniforms(program_.get(), scene_);
  gl::check_errors("uploading the scene to GL");
}

void RasterThreeView::render(int, Framebuffer& fb, PassTimes* times) {
  auto start = Clock::now();
  target_.bind_and_clear(scene_.render.background, scene_.camera.far_plane);
  gl::glEnable(GL_DEPTH_TEST);
  gl::glDepthFunc(GL_LESS);
  // Back faces only (see raster_threeview.vert.glsl); no near/far clipping of the proxy, as
  // the compute path clips rays to the near plane only and clamps depth at far.
  gl::glEnable(GL_CULL_FACE);
  gl::glCullFace(GL_FRONT);
  gl::glEnable(GL_DEPTH_CLAMP);
  gl::glUseProgram(program_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, texels_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, attributes_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, instances_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, impostors_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, placements_.get());
  gl::glBindVertexArray(empty_.get());
  gl::glDrawArraysInstanced(GL_TRIANGLES, 0, 36, instance_count_);
  gl::glFinish();
  gl::glDisable(GL_DEPTH_CLAMP);
  gl::glDisable(GL_CULL_FACE);
  gl::check_errors("drawing 3-view impostors");
  const double draw_ms = ms_since(start);
  start = Clock::now();
  fb = target_.read(scene_.effects.outputs);
  fill_lod(fb,
           [](std::int32_t) { return TRIVIEW_TIER_THREEVIEW; });  // the raster path draws no other tier yet
  if (times) *times = {{"draw", draw_ms, ""}, {"read", ms_since(start), ""}};
}

void RasterThreeView::set_camera(const Camera& camera) {
  if (camera.width != scene_.camera.width || camera.height != scene_.camera.height)
    throw RuntimeError("the raster path's image size is fixed when it is built");
  scene_.camera = camera;
  set_frame_uniforms(program_.get(), scene_);
}

}  // namespace triview
