#pragma once
// The raster path's 3-view impostors: every instance's box drawn as a proxy cube in one
// instanced call, each fragment tracing kernels/threeview/threeview_step.h in GLSL and writing
// gl_FragDepth, into the Framebuffer the compute path fills.
#include <string>
#include <vector>

#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

// InputError naming render.technique unless the scene draws 3-view impostors: the raster
// path has no True Impostors shader.
void require_threeview(const Scene& scene);

class RasterThreeView final : public Renderer {
 public:
  // `assets.impostors[i]` draws scene.objects[i]. Needs a current GL context. InputError
  // naming render.technique for assets of another technique.
  RasterThreeView(const Scene& scene, const TraceAssets& assets);
  std::string name() const override { return "raster 3-view"; }
  std::string variant() const override { return "raster 3-view shaders, " + variant_; }
  // Passes: draw (until GL has finished), read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  // The image size stays.
  void set_camera(const Camera& camera) override;

 private:
  Scene scene_;
  std::string variant_;  // the GLSL definitions that vary with the scene
  GlProgram program_;
  GlBuffer texels_, attributes_, instances_, placements_, impostors_;
  GlVertexArray empty_;
  FrameTarget target_;
  int instance_count_ = 0;
};

}  // namespace triview
