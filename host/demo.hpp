#pragma once
// `triview demo`: the built-in default job. For now a signed distance field of a built-in
// shape, computed with the OpenCL distance transform and written as a picture.
#include <filesystem>

#include "host/cl_context.hpp"
#include "host/edt.hpp"

namespace triview {

// The front silhouette of two tori that interlock at right angles (the 3-view paper's
// figure 8a): a ring with a bar through it, centred in a size x size mask.
Mask interlocked_tori_silhouette(int size);

struct DemoReport {
  int size = 0;
  double transform_ms = 0;  // both distance transforms, upload and read-back included
  double max_distance = 0;  // largest unsigned distance in the picture, in pixels
};

// Computes the signed distance field (outside: distance to the shape; inside: distance to the
// background) and writes it to `output` as a colour picture with iso-distance bands.
DemoReport run_demo(ClContext& cl, int size, const std::filesystem::path& output);

}  // namespace triview
