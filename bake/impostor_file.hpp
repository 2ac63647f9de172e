#pragma once
// The impostor file: one OpenEXR file with three parts, one per view (view_z, view_x, view_y),
// each holding float channels
//   near far dist cyl_front cyl_back
//   front.R front.G front.B front.A front_normal.X front_normal.Y front_normal.Z
//   back.R  back.G  back.B  back.A  back_normal.X  back_normal.Y  back_normal.Z
// and the metadata as `triview:*` header attributes (see README.md).
#include <filesystem>

#include "bake/impostor.hpp"

namespace triview {

// Written to a temporary name and renamed: a failure leaves nothing under `path`.
void write_impostor(const std::filesystem::path& path, const Impostor& impostor);

// Reads and validates every field and value; throws InputError naming the file and the
// problem for anything else.
Impostor read_impostor(const std::filesystem::path& path);

}  // namespace triview
