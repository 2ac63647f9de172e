#include "host/render/frame_readback.hpp"

#include <algorithm>
#include <functional>
#include <thread>
#include <vector>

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

// Copies n elements into v, reusing its storage when it already holds n (a frame rendered
// into the same Framebuffer again touches no fresh pages), in one slice per core: one thread
// copies a frame of float colour at about half the memory bandwidth two reach.
// A buffer that wraps v's own storage (CL_MEM_USE_HOST_PTR on a device in host memory) maps
// onto it: nothing to copy.
template <class T>
void copy_pixels(std::vector<T>& v, const T* source, std::size_t n) {
  if (v.size() == n && v.data() == source) return;
  v.resize(n);
  constexpr std::size_t kSliceBytes = std::size_t(1) << 20;  // below this a thread costs more than it saves
  const std::size_t threads = std::clamp<std::size_t>(n * sizeof(T) / kSliceBytes, 1,
                                                      std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::jthread> helpers;
  const std::size_t slice = (n + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t)
    helpers.emplace_back([&v, source, n, slice, t] {
      const std::size_t first = std::min(n, t * slice), last = std::min(n, first + slice);
      std::copy(source + first, source + last, v.begin() + std::ptrdiff_t(first));
    });
  std::copy(source, source + std::min(n, slice), v.begin());
}

}  // namespace

void read_frame(cl::CommandQueue& queue, const DeviceFrame& device, Framebuffer& fb) {
  const std::size_t n = std::size_t(fb.width) * fb.height;
  with_mapped<glm::vec4>(queue, *device.color, n, [&](const glm::vec4* p) { copy_pixels(fb.color, p, n); });
  // Outputs not asked for are left empty; those asked for are resized, not cleared first,
  // so a reused Framebuffer's storage is overwritten in one pass.
  if (!fb.outputs.depth) fb.depth.clear(), fb.gl_depth.clear();
  if (!fb.outputs.normal) fb.normal.clear();
  if (!fb.outputs.iterations) fb.iterations.clear();
  if (!fb.outputs.instance_id) fb.instance_id.clear();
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
                              [&](const std::int32_t* p) { copy_pixels(fb.iterations, p, n); });
  if (fb.outputs.instance_id)
    with_mapped<std::int32_t>(queue, *device.instance_id, n,
                              [&](const std::int32_t* p) { copy_pixels(fb.instance_id, p, n); });
  queue.finish();  // every unmap done before the buffers are written again
}

}  // namespace triview
