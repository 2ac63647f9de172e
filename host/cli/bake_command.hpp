#pragma once
// `triview bake` and `triview info`.
#include <filesystem>
#include <string>

#include "bake/impostor.hpp"
#include "host/cl/cl_context.hpp"

namespace triview {

struct BakeCommand {
  std::string input;  // a mesh file, or builtin:NAME for a procedural mesh
  std::filesystem::path output;
  BakeParameters parameters;
  bool true_impostor = false;  // the True Impostors baseline instead of a 3-view impostor
  int layers = 16;             // its depth layers
};

int run_bake(ClContext& cl, const BakeCommand& command);
int run_info(const std::filesystem::path& file);

}  // namespace triview
