#pragma once
// Mesh -> 3-view impostor on the OpenCL device.
#include <functional>
#include <string>

#include "bake/impostor.hpp"
#include "host/cl/cl_context.hpp"

namespace triview {

// Called after each stage with a short description and the fraction done.
using BakeProgress = std::function<void(const std::string& stage, double fraction)>;

// Throws InputError naming the flag when a parameter is out of range.
void check_bake_parameters(const BakeParameters& parameters);

// The box and texel size a bake would use, and the memory it would need; throws InputError
// for a resolution outside [1, 16384] or a bake that would not fit the device.
struct BakeLayout {
  Bounds box;
  float h = 0;
  std::array<glm::ivec2, 3> sizes;
  std::uint64_t device_bytes = 0;
};
BakeLayout plan_bake(const Bounds& mesh_bounds, const BakeParameters& parameters, const DeviceInfo& device);

// Rectangles (half-width, half-height) in texels whose union holds every texel offset
// (di, dj) with di^2 + dj^2 <= reach^2: the windows of the cylinder pass.
std::vector<glm::ivec2> disk_cover(float reach);

Impostor bake_impostor(ClContext& cl, const Mesh& mesh, const BakeParameters& parameters,
                       const BakeProgress& progress = {});

}  // namespace triview
