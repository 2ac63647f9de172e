#pragma once
// What a crowd draws: its model posed over one cycle (the geometry tier's frames) and the
// billboard atlas (read from the scene's atlas file, or baked from the model).
#include <vector>

#include "bake/billboard_atlas.hpp"
#include "bake/mesh/mesh.hpp"
#include "host/scene/crowd_scene.hpp"

namespace triview {

struct CrowdAssets {
  std::vector<Mesh> poses;  // one per atlas frame, all with the same vertices and triangles
  BillboardAtlas atlas;
  bool animated = false;  // more than one frame
  int closed = 0;         // closed_orientation of the mesh: nonzero, its back faces are skipped
};

// `scene_file` names the file in messages. InputError for a model without animation under
// `walk` while `animate` is on, naming crowd.model.
CrowdAssets load_crowd_assets(const CrowdSpec& crowd, const std::string& scene_file);

}  // namespace triview
