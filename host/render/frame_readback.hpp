#pragma once
// Reading a frame the kernels wrote back into a Framebuffer: colour always, then only the
// outputs the frame asks for. Shared by every compute-path renderer.
#include "host/cl/cl.hpp"
#include "host/core/framebuffer.hpp"

namespace triview {

// Device buffers of one frame: colour float4, depth float2 (linear, GL window), normal float4,
// iterations int, instance id int. Those fb.outputs does not ask for may be null.
struct DeviceFrame {
  const cl::Buffer* color = nullptr;
  const cl::Buffer* depth = nullptr;
  const cl::Buffer* normal = nullptr;
  const cl::Buffer* iterations = nullptr;
  const cl::Buffer* instance_id = nullptr;
};

// Fills fb (width, height and outputs set) from the device, in the storage fb already has
// where it is large enough; blocks until done.
void read_frame(cl::CommandQueue& queue, const DeviceFrame& device, Framebuffer& fb);

}  // namespace triview
