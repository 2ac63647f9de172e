#pragma once
// What the tracer reads of a scene's objects, packed for the device: one TraceImpostor per
// object, the texel and attribute buffers they index, and each object's box.
#include <glm/glm.hpp>
#include <vector>

#include "bake/impostor.hpp"
#include "bake/true_impostor.hpp"
#include "host/scene/scene.hpp"
#include "threeview/trace_shared.h"

namespace triview {

struct TraceAssets {
  int technique = TRIVIEW_TECHNIQUE_THREEVIEW;
  std::vector<TraceImpostor> impostors;
  std::vector<glm::vec4> texels, attributes;
  std::vector<Bounds> boxes;  // object space
};

TraceAssets pack_assets(const std::vector<Impostor>& impostors);
TraceAssets pack_assets(const std::vector<TrueImpostor>& impostors);

// Every instance of every object, in scene order: its index is its instance id on every path.
std::vector<TraceInstance> scene_instances(const Scene& scene);

}  // namespace triview
