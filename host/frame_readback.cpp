#include "host/frame_readback.hpp"

namespace triview {

void read_frame(cl::CommandQueue& queue, const DeviceFrame& device, Framebuffer& fb) {
  const std::size_t pixels = std::size_t(fb.width) * fb.height;
  fb.color.resize(pixels);
  queue.enqueueReadBuffer(*device.color, CL_FALSE, 0, pixels * 16, fb.color.data());
  std::vector<glm::vec2> depth_pairs;
  std::vector<glm::vec4> normals;
  if (fb.outputs.depth) {
    depth_pairs.resize(pixels);
    queue.enqueueReadBuffer(*device.depth, CL_FALSE, 0, pixels * 8, depth_pairs.data());
  }
  if (fb.outputs.normal) {
    normals.resize(pixels);
    queue.enqueueReadBuffer(*device.normal, CL_FALSE, 0, pixels * 16, normals.data());
  }
  if (fb.outputs.iterations) {
    fb.iterations.resize(pixels);
    queue.enqueueReadBuffer(*device.iterations, CL_FALSE, 0, pixels * 4, fb.iterations.data());
  }
  if (fb.outputs.instance_id) {
    fb.instance_id.resize(pixels);
    queue.enqueueReadBuffer(*device.instance_id, CL_FALSE, 0, pixels * 4, fb.instance_id.data());
  }
  queue.finish();
  fb.depth.clear(), fb.gl_depth.clear(), fb.normal.clear();
  for (const glm::vec2& d : depth_pairs) fb.depth.push_back(d.x), fb.gl_depth.push_back(d.y);
  for (const glm::vec4& n : normals) fb.normal.emplace_back(n);
}

}  // namespace triview
