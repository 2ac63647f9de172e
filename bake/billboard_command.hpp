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
  float height = 1.8f;  // the model is scaled to this height, as a crowd does
};

int run_bake_billboard(const BillboardBakeCommand& command);

}  // namespace triview
