#pragma once
// The meshes the project owns: built-in defaults and test subjects, each a hard case of the
// 3-view paper. All are closed, coloured per vertex, and span about [-1, 1].
#include <string>
#include <string_view>
#include <vector>

#include "bake/mesh/mesh.hpp"

namespace triview {

// Names accepted by procedural_mesh: sphere, torus, interlocked_tori (figure 8a),
// truncated_sphere (figure 7), thin_plate (one texel thin at res 256), aircraft (thin wings
// and fins, figure 6), tree (branching, figure 8c).
const std::vector<std::string>& procedural_names();

// Throws InputError for an unknown name, listing the known ones.
Mesh procedural_mesh(const std::string& name);

// How files and command lines name a procedural mesh: builtin:NAME.
inline constexpr std::string_view kBuiltinPrefix = "builtin:";
inline bool is_builtin(std::string_view source) { return source.starts_with(kBuiltinPrefix); }

// A mesh named as a file or as builtin:NAME.
Mesh load_mesh_or_builtin(const std::string& source);

}  // namespace triview
