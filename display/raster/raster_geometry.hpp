#pragma once
// The raster path's real geometry: each object's mesh as triangles, instanced over its
// instances, shaded with the shared model: the ground truth that `triview compare` holds the
// impostors against.
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"
#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

class RasterGeometry final : public Renderer {
 public:
  // `meshes[i]` draws scene.objects[i]. Needs a current GL context.
  RasterGeometry(const Scene& scene, const std::vector<Mesh>& meshes);
  std::string name() const override { return "geometry"; }
  std::string variant() const override { return "geometry shaders, " + variant_; }
  // Passes: draw (until GL has finished), read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  // The image size stays.
  void set_camera(const Camera& camera) override;

 private:
  struct Batch {  // one material of one object
    int object = 0, first_index = 0, index_count = 0, texture = -1;
  };
  Scene scene_;
  std::string variant_;  // the GLSL definitions that vary with the scene
  GlProgram program_;
  GlBuffer vertices_, indices_, instances_;
  std::vector<GlTexture> textures_;  // per object and texture; the last is 1x1 white
  std::vector<Batch> batches_;
  std::vector<int> first_instance_;
  GlVertexArray empty_;
  FrameTarget target_;
};

}  // namespace triview
