#pragma once
// Ambient occlusion, baked with the attribute maps when a bake asks for it (--occlusion, or a
// scene with effects.occlusion): at the surface point a texel sees, the cosine-weighted share
// of the hemisphere facing the view from which no triangle lies within the reach.
#include <cstdint>
#include <glm/glm.hpp>

#include "bake/mesh/mesh_bvh.hpp"

namespace triview {

inline constexpr int kOcclusionRays = 32;
// The reach as a fraction of the box's longest side: creases and the object's own overhangs
// darken, the far side of the object does not.
inline constexpr float kOcclusionReach = 0.5f;

// The open share in [0, 1] at `point` on a surface with unit `normal` (the side it faces):
// kOcclusionRays cosine-weighted rays of length `reach`, from a fixed Hammersley set turned
// about the normal by `turn` (in turns, [0, 1)) so that neighbouring texels sample differently.
// Rays start `offset` above the surface, clear of the triangle the point lies on.
float open_share(const MeshBvh& bvh, glm::vec3 point, glm::vec3 normal, float reach, float offset,
                 float turn);

}  // namespace triview
