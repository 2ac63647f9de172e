#include "host/frame_readback.hpp"

#include <functional>

namespace triview {
namespace {

// Maps `buffer` for reading and hands its `pixels` elements of type T to `take`. Mapping
// instead of reading into a vector: on a device that shares host memory it is no copy, and
// the vectors are built from it in one pass instead of zero-filled first and then copied over.
template <class T>
void with_mapped(cl::CommandQueue& queue, const cl::Buffer& buffer, std::size_t pixels,
                 const std::function<void(const T*)>& take) {
  void* mapped = queue.enqueueMapBuffer(buffer, CL_TRUE, CL_MAP_READ, 0, pixels * sizeof(T));
  take(static_cast<const T*>(mapped));
  queue.enqueueUnmapMemObject(buffer, mapped);
}

}  // namespace

void read_frame(cl::CommandQueue& queue, const DeviceFrame& device, Framebuffer& fb) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  with_mapped<glm::vec4>(queue, *device.color, n, [&](const glm::vec4* p) { fb.color.assign(p, p + n); });
  fb.depth.clear(), fb.gl_depth.clear(), fb.normal.clear();
  if (fb.outputs.depth)
    with_mapped<glm::vec2>(queue, *device.depth, n, [&](const glm::vec2* p) {
      fb.depth.resize(n), fb.gl_depth.resize(n);
      for (std::size_t i = 0; i < n; ++i) fb.depth[i] = p[i].x, fb.gl_depth[i] = p[i].y;
    });
  if (fb.outputs.normal)
    with_mapped<glm::vec4>(queue, *device.normal, n, [&](const glm::vec4* p) {
      fb.normal.resize(n);
      for (std::size_t i = 0; i < n; ++i) fb.normal[i] = glm::vec3(p[i]);
    });
  if (fb.outputs.iterations)
    with_mapped<std::int32_t>(queue, *device.iterations, n,
                              [&](const std::int32_t* p) { fb.iterations.assign(p, p + n); });
  if (fb.outputs.instance_id)
    with_mapped<std::int32_t>(queue, *device.instance_id, n,
                              [&](const std::int32_t* p) { fb.instance_id.assign(p, p + n); });
  queue.finish();  // every unmap done before the buffers are written again
}

}  // namespace triview
