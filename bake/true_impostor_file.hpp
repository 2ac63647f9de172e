#pragma once
// The True Impostors file: one OpenEXR part (`true_impostor`) of float channels
//   layers0.R layers0.G layers0.B layers0.A  layers1.R ...   depths, four layers per group
//   normal0.X normal0.Y normal0.Z  albedo0.R albedo0.G albedo0.B albedo0.A  normal1.X ...
// and the metadata as `triview:*` header attributes (see README.md).
#include <filesystem>

#include "bake/true_impostor.hpp"

namespace triview {

// Whether `path` is an OpenEXR file that says it holds True Impostors layers.
bool is_true_impostor_file(const std::filesystem::path& path);

// Written to a temporary name and renamed: a failure leaves nothing under `path`.
void write_true_impostor(const std::filesystem::path& path, const TrueImpostor& impostor);

// Reads and validates every field and value; InputError names the file and the problem.
TrueImpostor read_true_impostor(const std::filesystem::path& path);

}  // namespace triview
