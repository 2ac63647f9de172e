#pragma once
#include "bake/mesh/mesh.hpp"

namespace triview {

// Gives every vertex whose normal is missing (absent, zero or not finite) one computed from
// the faces around its position: the area-weighted sum of those that meet its own face at
// less than `crease_degrees`. Smooth across seams where a file splits vertices for their
// texture coordinates, sharp across real edges: a vertex whose corners disagree is split.
// Normals come out unit length. The split copies are appended; `copied_from`, when given, is
// set to the original vertex of each vertex past the original count.
void fill_missing_normals(Mesh& mesh, float crease_degrees = 60.0f,
                          std::vector<std::uint32_t>* copied_from = nullptr);

}  // namespace triview
