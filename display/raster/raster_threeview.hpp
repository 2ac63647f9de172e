#pragma once
// The raster path's objects: every instance drawn in its level-of-detail tier, picked on the
// OpenCL device by the compute path's own selection (host/render/object_lod.hpp) where the
// scene has tier bounds: the 3-view tier as proxy cubes in one instanced call, each fragment
// tracing kernels/threeview/threeview_step.h in GLSL and writing gl_FragDepth; billboards as
// instanced quads meeting each pixel's ray with the atlas cell (threeview/billboard_quad.h);
// splats as points. Into the Framebuffer the compute path fills.
#include <memory>
#include <string>
#include <vector>

#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/cl/cl_context.hpp"
#include "host/core/framebuffer.hpp"
#include "host/render/object_lod.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

// InputError naming render.technique unless the scene draws 3-view impostors: the raster
// path has no True Impostors shader.
void require_threeview(const Scene& scene);

// Whether a scene's objects have tiers other than the 3-view (scene "lod").
bool has_object_tiers(const LevelOfDetail& lod);

class RasterThreeView final : public Renderer {
 public:
  // `assets.impostors[i]` draws scene.objects[i]. Needs a current GL context, and an OpenCL
  // context where the scene has tier bounds (RuntimeError without one). InputError naming
  // render.technique for assets of another technique.
  RasterThreeView(const Scene& scene, const TraceAssets& assets, ClContext* cl = nullptr);
  std::string name() const override { return "raster 3-view"; }
  std::string variant() const override { return "raster 3-view shaders, " + variant_; }
  // Passes: lod (the selection and its lists, where the scene has tiers), draw (until GL has
  // finished), read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  // The image size stays.
  void set_camera(const Camera& camera) override;
  // The last frame's tier counts, where the scene has tiers.
  std::vector<std::string> summary() const override;

 private:
  // This frame's instances of each tier, from the device's selection.
  void list_tiers();

  Scene scene_;
  std::string variant_;  // the GLSL definitions that vary with the scene
  GlProgram program_, billboard_program_, splat_program_;
  GlBuffer texels_, attributes_, instances_, placements_, impostors_;
  GlBuffer billboards_, billboard_cells_, billboard_texels_;
  GlBuffer threeview_list_, billboard_list_, splat_list_;  // per tier its instances
  GlBuffer tier_bytes_;                                    // with a crossfade: tier_, on GL
  GlVertexArray empty_;
  FrameTarget target_;
  int instance_count_ = 0;
  std::unique_ptr<ObjectLod> lod_;  // null: every instance is 3-view
  ClContext* cl_ = nullptr;
  cl::Buffer tile_counts_;
  std::vector<std::uint8_t> tier_;  // this frame's, per instance
  std::vector<std::uint16_t> view_;
  std::vector<std::int32_t> threeview_, splats_;
  std::vector<glm::ivec2> billboard_entries_;
};

}  // namespace triview
