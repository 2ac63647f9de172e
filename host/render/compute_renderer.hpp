#pragma once
// The compute path: a scene's impostors (3-view or True Impostors) traced by
// kernels/threeview/threeview_trace.cl into a Framebuffer. Built once per scene (impostors uploaded,
// kernel variant compiled), then render() as often as wanted.
#include <string>
#include <vector>

#include "host/cl/cl_context.hpp"
#include "host/core/framebuffer.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview {

struct PassTimes {
  double bin_ms = 0;    // instance bounds, tile binning and their upload
  double trace_ms = 0;  // the trace kernel
  double read_ms = 0;   // reading the outputs back
};

class ComputeRenderer {
 public:
  // `assets.impostors[i]` draws scene.objects[i].
  ComputeRenderer(ClContext& cl, const Scene& scene, const TraceAssets& assets);

  Framebuffer render(PassTimes* times = nullptr);
  // The build options of the trace kernel this scene compiled: what it computes and writes.
  const std::string& variant() const { return variant_; }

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
