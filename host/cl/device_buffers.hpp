#pragma once
// The buffer and launch helpers every compute pass uses.
#include <algorithm>
#include <vector>

#include "host/cl/cl.hpp"
#include "host/cl/cl_context.hpp"

namespace triview {

// A device copy of `data` (read-only unless `flags` say otherwise). An empty vector still gets
// a small, unread buffer, since every kernel argument must be one.
template <class T>
cl::Buffer upload(const cl::Context& context, const std::vector<T>& data,
                  cl_mem_flags flags = CL_MEM_READ_ONLY) {
  if (data.empty()) return cl::Buffer(context, flags, 16);
  return cl::Buffer(context, flags | CL_MEM_COPY_HOST_PTR, data.size() * sizeof(T),
                    const_cast<T*>(data.data()));
}

// An uninitialized read-write buffer of at least `bytes` (and at least 16).
inline cl::Buffer device_buffer(const cl::Context& context, std::size_t bytes) {
  return cl::Buffer(context, CL_MEM_READ_WRITE, std::max<std::size_t>(bytes, 16));
}

// `items` work-items (rounded up to whole groups) in groups of `group`; nothing for none.
inline void run_1d(cl::CommandQueue& queue, cl::Kernel& kernel, std::size_t items, std::size_t group) {
  if (items == 0) return;
  queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(round_up(items, group)), cl::NDRange(group));
}

}  // namespace triview
