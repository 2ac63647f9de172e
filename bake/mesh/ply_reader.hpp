#pragma once
// PLY meshes, read here rather than by Assimp: every element the header declares is walked
// and checked as it is decoded, so what is checked is what is read (Assimp's reader looped on
// a header without end_header, read fewer elements than declared, and asserted in its
// triangulation on headers it parsed differently from the check that used to run before it).
#include <string>
#include <string_view>

#include "bake/mesh/mesh.hpp"

namespace triview {

// The mesh of a PLY file (ASCII, binary little or big endian) whose bytes are `bytes`:
// vertices from x y z and, when the header has them, nx ny nz, red green blue [alpha] (integer
// types scaled to [0, 1]) and texture coordinates (s t, u v, texture_u texture_v or texture_s
// texture_t; v is flipped, as for the other formats); faces from vertex_indices lists, each
// polygon a fan of triangles about its first vertex. Other elements and properties are walked
// and skipped. InputError naming `file` for a header that does not parse, a body that holds
// fewer or more than the header declares, a value that is not a number, a face of fewer than
// 3 vertices or one naming a vertex the file does not have, or a mesh past the memory budget.
// finish_and_validate is left to the caller, as is the mesh's source.
Mesh read_ply(std::string_view bytes, const std::string& file);

}  // namespace triview
