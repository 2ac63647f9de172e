#include "display/raster/raster_threeview.hpp"

#include "display/raster/raster_frame.hpp"
#include "host/cl/cl_error.hpp"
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

bool has_object_tiers(const LevelOfDetail& lod) { return lod.splat_below > 0 || lod.billboard_below > 0; }

RasterThreeView::RasterThreeView(const Scene& scene, const TraceAssets& assets, ClContext* cl)
    : scene_(threeview_only(scene, assets)),
      variant_(raster_variant(scene)),
      program_(make_program("glsl/raster_threeview.vert.glsl", "glsl/raster_threeview.frag.glsl",
                            raster_defines(scene))),
      empty_(make_vertex_array()),
      target_(scene.camera.width, scene.camera.height),
      cl_(cl) {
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
  if (has_object_tiers(scene.lod)) {
    if (!cl) throw RuntimeError("the raster path picks the objects' tiers with OpenCL: no context given");
    lod_ = std::make_unique<ObjectLod>(*cl, scene, assets);
    billboard_program_ = make_program("glsl/raster_billboard.vert.glsl", "glsl/raster_billboard.frag.glsl",
                                      raster_defines(scene));
    splat_program_ =
        make_program("glsl/raster_splat.vert.glsl", "glsl/raster_splat.frag.glsl", raster_defines(scene));
    set_frame_uniforms(billboard_program_.get(), scene_);
    set_frame_uniforms(splat_program_.get(), scene_);
    billboards_ = make_buffer(assets.billboards.data(), assets.billboards.size() * sizeof(TraceBillboard));
    billboard_cells_ =
        make_buffer(assets.billboard_cells.data(), assets.billboard_cells.size() * sizeof(glm::vec4));
    billboard_texels_ =
        make_buffer(assets.billboard_texels.data(), assets.billboard_texels.size() * sizeof(glm::vec4));
  } else {
    threeview_.resize(std::size_t(instance_count_));
    for (int i = 0; i < instance_count_; ++i) threeview_[std::size_t(i)] = i;
    threeview_list_ = make_buffer(threeview_.data(), threeview_.size() * sizeof(std::int32_t));
  }
  gl::check_errors("uploading the scene to GL");
}

void RasterThreeView::list_tiers() {
  const int tile = cl_->parameters().trace_tile;
  const TraceLod lod = lod_->params(scene_.camera, tile);
  const std::size_t tiles = std::size_t(lod.tiles_x) * lod.tiles_y;
  if (!tile_counts_())
    tile_counts_ = cl::Buffer(cl_->context(), CL_MEM_READ_WRITE, std::max<std::size_t>(tiles * 4, 16));
  try {
    cl_->queue().enqueueFillBuffer(tile_counts_, 0u, 0, tiles * 4);
    lod_->select(lod, tile_counts_);
    lod_->read_tier_counts(false);
    lod_->read_tiers(tier_, &view_);
  } catch (const cl::Error& error) {
    throw RuntimeError("picking tiers for " + scene_.file.string() + ": " + triview::describe(error));
  }
  threeview_.clear();
  splats_.clear();
  billboard_entries_.clear();
  for (std::size_t i = 0; i < tier_.size(); ++i) {
    const std::int32_t id = std::int32_t(i);
    // A crossfading instance is in both of its tiers' lists; the fragments keep each pixel
    // in one (raster_crossfade.glsl).
    const int tier = TRIVIEW_TIER_OF(tier_[i]), crossfade = TRIVIEW_TIER_CROSSFADE;
    if (tier == TRIVIEW_TIER_THREEVIEW || tier == crossfade) threeview_.push_back(id);
    if (tier == TRIVIEW_TIER_SPLAT) splats_.push_back(id);
    if (tier == TRIVIEW_TIER_BILLBOARD || tier == crossfade) billboard_entries_.emplace_back(id, view_[i]);
  }
  auto list = [](const auto& items) { return make_buffer(items.data(), items.size() * sizeof(items[0])); };
  threeview_list_ = list(threeview_);
  splat_list_ = list(splats_);
  billboard_list_ = list(billboard_entries_);
  if (objects_fade_band(scene_) > 0) {  // the tier bytes, read four to a uint
    std::vector<std::uint8_t> words(tier_);
    words.resize((words.size() + 4) / 4 * 4, 0);
    tier_bytes_ = list(words);
  }
}

void RasterThreeView::render(int frame_index, Framebuffer& fb, PassTimes* times) {
  auto start = Clock::now();
  if (lod_) list_tiers();
  const double lod_ms = ms_since(start);
  start = Clock::now();
  target_.bind_and_clear(scene_.render.background, scene_.camera.far_plane);
  gl::glEnable(GL_DEPTH_TEST);
  gl::glDepthFunc(GL_LESS);
  // Back faces only (see raster_threeview.vert.glsl); no near/far clipping of the proxy, as
  // the compute path clips rays to the near plane only and clamps depth at far.
  gl::glEnable(GL_CULL_FACE);
  gl::glCullFace(GL_FRONT);
  gl::glEnable(GL_DEPTH_CLAMP);
  if (objects_fade_band(scene_) > 0) {
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 9, tier_bytes_.get());
    for (GLuint program : {program_.get(), billboard_program_.get()})
      gl::glProgramUniform1i(program, gl::glGetUniformLocation(program, "frame_index"), frame_index);
  }
  gl::glUseProgram(program_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, texels_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, attributes_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, instances_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, impostors_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, placements_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 8, threeview_list_.get());
  gl::glBindVertexArray(empty_.get());
  gl::glDrawArraysInstanced(GL_TRIANGLES, 0, 36, GLsizei(threeview_.size()));
  gl::glDisable(GL_CULL_FACE);
  if (!billboard_entries_.empty()) {  // two-sided, clipped at the near plane by the fragments
    gl::glUseProgram(billboard_program_.get());
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, billboards_.get());
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, billboard_cells_.get());
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, billboard_texels_.get());
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 8, billboard_list_.get());
    gl::glDrawArraysInstanced(GL_TRIANGLES, 0, 6, GLsizei(billboard_entries_.size()));
  }
  if (!splats_.empty()) {
    gl::glUseProgram(splat_program_.get());
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 8, splat_list_.get());
    gl::glDrawArrays(GL_POINTS, 0, GLsizei(splats_.size()));
  }
  gl::glFinish();
  gl::glDisable(GL_DEPTH_CLAMP);
  gl::check_errors("drawing 3-view impostors");
  const double draw_ms = ms_since(start);
  start = Clock::now();
  fb = target_.read(scene_.effects.outputs);
  const double read_ms = ms_since(start);
  start = Clock::now();
  if (lod_)
    fill_lod(fb, [&](std::int32_t id, int x, int y) {
      return ObjectLod::pixel_tier(tier_[std::size_t(id)], id, x, y, frame_index);
    });
  else
    fill_lod(fb, [](std::int32_t, int, int) { return TRIVIEW_TIER_THREEVIEW; });
  if (times) {
    times->clear();
    if (lod_) times->push_back({"lod", lod_ms, "tiers on the device, their lists to GL"});
    times->push_back({"draw", draw_ms, ""});
    times->push_back({"read", read_ms, ""});
    if (scene_.effects.outputs.lod)
      times->push_back({"lod output", ms_since(start), "each pixel's tier, from its id"});
  }
}

std::vector<std::string> RasterThreeView::summary() const {
  if (!lod_) return {};
  return lod_->summary();
}

void RasterThreeView::set_camera(const Camera& camera) {
  if (camera.width != scene_.camera.width || camera.height != scene_.camera.height)
    throw RuntimeError("the raster path's image size is fixed when it is built");
  scene_.camera = camera;
  set_frame_uniforms(program_.get(), scene_);
}

}  // namespace triview
