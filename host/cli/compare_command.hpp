#pragma once
// `triview compare`: one scene on the compute path (3-view), the raster path (3-view) and as
// real geometry (each object's mesh, the ground truth); metrics for every pair, the time of
// each path, and the images.
#include <filesystem>
#include <iosfwd>

#include "display/gl/gl_context.hpp"
#include "host/cl/cl_context.hpp"

namespace triview {

struct CompareCommand {
  std::filesystem::path scene;
  std::filesystem::path output_dir = "triview-compare";
  int repeat = 5;  // timed frames per path, after one warm-up
  GlBackend backend = GlBackend::automatic;
};

int run_compare(ClContext& cl, const CompareCommand& command, std::ostream& out);

}  // namespace triview
