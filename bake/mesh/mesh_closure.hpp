#pragma once
// Whether a mesh is closed and which way its triangles face: a renderer may skip the back
// faces of a closed mesh, which no ray from outside ever sees first.
#include "bake/mesh/mesh.hpp"

namespace triview {

// +1: closed (vertices welded by position, collapsed triangles left out, every edge met
// exactly once in each direction) with its triangles counter-clockwise seen from outside
// (positive volume); -1: closed and clockwise; 0: open or not consistently oriented.
int closed_orientation(const Mesh& mesh);

}  // namespace triview
