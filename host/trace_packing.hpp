#pragma once
// Scene data in the layouts of kernels/trace_shared.h, for every path that traces 3-view
// impostors: impostors with their texels and attributes, instances with their transforms.
#include <glm/glm.hpp>
#include <vector>

#include "bake/impostor.hpp"
#include "trace_shared.h"

namespace triview {

// Appends the impostor's texels (float4: near, far, dist outside the silhouette or cyl_front
// inside it, cyl_back) and attributes (per texel: front normal, front albedo, back normal,
// back albedo) and returns its descriptor with the offsets set.
TraceImpostor pack_impostor(const Impostor& impostor, std::vector<glm::vec4>& texels,
                            std::vector<glm::vec4>& attributes);

// One instance of impostor `impostor`, global instance number `id`.
TraceInstance pack_instance(const glm::mat4& to_world, int impostor, int id);

}  // namespace triview
