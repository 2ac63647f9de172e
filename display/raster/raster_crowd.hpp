#pragma once
// The crowd on the raster path: passes 1-4 (update, LOD map, detail selection, compaction:
// CrowdPasses, shared with the compute path) pick the characters, and GL draws the compacted
// lists: instanced camera-facing billboards sampling the atlas (pass 5) and the instanced
// posed mesh for the near tier (pass 6), with the view, frame and tint of crowd_view.h and
// the shading of shading.h, into the same outputs as the compute path.
#include <memory>
#include <string>
#include <vector>

#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"
#include "host/render/crowd_passes.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

class RasterCrowd final : public Renderer {
 public:
  // Draws what `passes` selects, sharing it with any other path; needs a current GL context.
  RasterCrowd(std::shared_ptr<CrowdPasses> passes, const Scene& scene);

  std::string name() const override { return "raster crowd"; }
  std::string variant() const override;
  // The image size stays.
  void set_camera(const Camera& camera) override;
  // Passes: 1-4 OpenCL (update, LOD map, detail selection, compaction), share (the characters
  // and the list read back and given to GL), 5-6 GL draw (ground, billboards and near
  // geometry, until finished and read back).
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;
  std::vector<std::string> summary() const override;
  CrowdCounts last_counts() const { return counts_; }

 private:
  struct Batch {  // near-geometry triangles of one texture (or none)
    int first_index = 0, index_count = 0, texture = -1;
  };
  void set_uniforms();

  std::shared_ptr<CrowdPasses> passes_;
  Scene scene_;
  GlProgram ground_, billboards_, mesh_;
  GlTexture atlas_color_, atlas_normal_;
  std::vector<GlTexture> textures_;
  GlBuffer stack_v_, positions_, normals_, vertices_, indices_;
  GlBuffer characters_, list_, tier_bytes_;  // this frame's pass buffers (tier bytes: crossfade)
  std::vector<Batch> batches_;
  GlVertexArray empty_, mesh_vao_;
  FrameTarget target_;
  CrowdCounts counts_;
};

}  // namespace triview
