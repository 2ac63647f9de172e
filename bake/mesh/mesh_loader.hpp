#pragma once
// Meshes from files: glTF 2.0 (.gltf, .glb) through tinygltf; OBJ (with MTL diffuse colours
// and textures) and PLY (binary and ASCII) through Assimp. Node transforms are applied, so the
// result is one triangle list in object space.
#include <filesystem>

#include "bake/mesh/mesh.hpp"

namespace triview {

// Throws InputError, naming the file, for anything missing, unreadable or malformed.
Mesh load_mesh(const std::filesystem::path& path);

}  // namespace triview
