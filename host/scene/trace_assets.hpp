#pragma once
// What the tracer reads of a scene's objects, packed for the device: one TraceImpostor per
// object, the texel and attribute buffers they index, and each object's box.
#include <glm/glm.hpp>
#include <vector>

#include "bake/billboard_atlas.hpp"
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
  // The billboard tier's atlases (impostors[o].billboard indexes them) and their texels, two
  // float4 each (colour with coverage, object-space normal).
  std::vector<TraceBillboard> billboards;
  std::vector<glm::vec4> billboard_texels;
  // Per atlas cell (stack * slices + slice) two float4: the part of its quad the opaque texels
  // cover, widened by half a texel (u in [x, y], v from the bottom in [z, w]; x > y for a cell
  // with none), so that pixels beside the figure skip it; then the quad's direction (x, z) and
  // its bottom and top heights.
  std::vector<glm::vec4> billboard_cells;
};

TraceAssets pack_assets(const std::vector<Impostor>& impostors);
TraceAssets pack_assets(const std::vector<TrueImpostor>& impostors);

// Gives object `object` a billboard tier drawn from `atlas`, which was baked about the vertical
// line through `axis` (object space).
void add_billboard(TraceAssets& assets, std::size_t object, const BillboardAtlas& atlas, glm::vec3 axis);

// Every instance of every object, in scene order (its index is its instance id on every
// path), and the placements they share: one per object and linear part of its instances'
// transforms (a scene file gives an object's instances one).
struct SceneInstances {
  std::vector<TracePlacement> placements;
  std::vector<TraceInstance> instances;
};
SceneInstances scene_instances(const Scene& scene);

}  // namespace triview
