#pragma once
// The crowd on the raster path: the compute path's passes 1-4 (update, LOD map, detail
// selection, compaction: CrowdRenderer) pick the characters, and GL draws the compacted
// lists: instanced camera-facing billboards sampling the atlas (pass 5) and the instanced
// posed mesh for the near tier (pass 6), with the view, frame and tint of crowd_view.h and
// the shading of shading.h, into the same outputs as the compute path.
#include <vector>

#include "display/gl/frame_target.hpp"
#include "display/gl/gl_objects.hpp"
#include "host/core/framebuffer.hpp"
#include "host/render/crowd_renderer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

struct RasterCrowdTimes {
  double passes_ms = 0;  // update, LOD map, detail selection and compaction (OpenCL)
  double share_ms = 0;   // the characters and the list read back and given to GL
  double draw_ms = 0;    // ground, billboards and near geometry (GL), until finished
};

class RasterCrowd {
 public:
  // Draws what `passes` selects (it must outlive this); needs a current GL context.
  RasterCrowd(CrowdRenderer& passes, const Scene& scene);
  Framebuffer render(int frame, RasterCrowdTimes* times = nullptr);
  // Moves the camera of both paths; the image size stays.
  void set_camera(const Camera& camera);
  CrowdCounts last_counts() const { return counts_; }

 private:
  struct Batch {  // near-geometry triangles of one texture (or none)
    int first_index = 0, index_count = 0, texture = -1;
  };
  void set_uniforms();

  CrowdRenderer& passes_;
  Scene scene_;
  GlProgram ground_, billboards_, mesh_;
  GlTexture atlas_color_, atlas_normal_;
  std::vector<GlTexture> textures_;
  GlBuffer stack_v_, positions_, normals_, vertices_, indices_;
  GlBuffer characters_, list_;  // this frame's pass buffers
  std::vector<Batch> batches_;
  GlVertexArray empty_, mesh_vao_;
  FrameTarget target_;
  CrowdCounts counts_;
};

}  // namespace triview
