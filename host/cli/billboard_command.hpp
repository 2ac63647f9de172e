#pragma once
// `triview bake --billboard`: a model's animated billboard atlas.
#include <filesystem>
#include <string>

#include "bake/billboard_atlas.hpp"

namespace triview {

struct BillboardBakeCommand {
  std::string input;  // .gltf/.glb (skinned and animated, or not), any mesh, or builtin:walker
  std::filesystem::path output;
  AtlasParameters parameters;
  float height = 1.8f;    // the model is scaled to this height, as a crowd does
  std::string animation;  // the model's animation: a name or index; empty: the first
};

int run_bake_billboard(const BillboardBakeCommand& command);

// Whether `file` is a billboard atlas (has triview:atlas_version), and `triview info` for one.
bool is_billboard_atlas(const std::filesystem::path& file);
int run_atlas_info(const std::filesystem::path& file);

}  // namespace triview
