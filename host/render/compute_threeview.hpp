#pragma once
// The compute path's objects: a scene's impostors (3-view or True Impostors) traced by
// kernels/threeview/threeview_trace.cl into a Framebuffer. Built once per scene (impostors
// uploaded, kernel variant compiled); each frame bins the instances for its camera.
#include <array>
#include <string>
#include <vector>

#include "host/cl/cl_context.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

class ComputeThreeView final : public Renderer {
 public:
  // `assets.impostors[i]` draws scene.objects[i].
  ComputeThreeView(ClContext& cl, const Scene& scene, const TraceAssets& assets);

  std::string name() const override { return "compute 3-view"; }
  // The build options of the trace kernel: what it computes and writes.
  std::string variant() const override { return variant_; }
  void set_camera(const Camera& camera) override { scene_.camera = camera; }
  // Passes: bin (instance bounds, tile binning, their upload), trace, read.
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override;
  using Renderer::render;

 private:
  ClContext& cl_;
  Scene scene_;
  Outputs outputs_;
  std::string variant_;
  cl::Kernel trace_;
  cl::Buffer impostor_buffer_, instance_buffer_, texels_, attributes_;
  std::vector<std::array<glm::vec3, 8>> instance_corners_;  // world-space box corners
  std::size_t instance_count_ = 0;
};

}  // namespace triview
