#pragma once
// Exact Euclidean distance transform with feature transform, on the OpenCL device.
#include <cstdint>
#include <vector>

#include "bake/edt_shared.h"
#include "host/cl/cl_context.hpp"

namespace triview {

// A binary image: non-zero bytes are sites (the pixels distances are measured to).
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> sites;  // row-major, width * height bytes
};

// Per pixel, the squared Euclidean distance (in pixels) to the nearest site, exact, and the
// row-major index y * width + x of one site at that distance. A site's distance is 0 and its
// feature is itself. A mask without any site has no nearest site: every pixel then holds
// kNoSite in both arrays.
struct DistanceField {
  static constexpr std::int32_t kNoSite = TRIVIEW_EDT_NO_SITE;
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> dist2;
  std::vector<std::int32_t> feature;
};

// Device memory one transform of a width x height mask needs, in bytes.
std::uint64_t edt_device_bytes(int width, int height);

// Checks a mask's size before anything is allocated: sides in [1, TRIVIEW_EDT_MAX_SIDE] and
// the memory within what the device offers. Throws InputError naming the limit.
void check_edt_size(const DeviceInfo& device, int width, int height);

class DistanceTransform {
 public:
  explicit DistanceTransform(ClContext& cl);

  DistanceField compute(const Mask& mask);
  // The same, into `field`, reusing its storage (and this object's device buffers) when the
  // size allows: repeated transforms then allocate nothing.
  void compute(const Mask& mask, DistanceField& field);

 private:
  void reserve(std::size_t pixels);

  ClContext& cl_;
  int column_block_;
  cl::Kernel columns_;
  cl::Kernel rows_;
  std::size_t capacity_ = 0;  // pixels the device buffers below can hold
  cl::Buffer sites_, column_site_, dist2_, feature_;
};

}  // namespace triview
