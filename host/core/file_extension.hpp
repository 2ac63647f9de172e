#pragma once
// A path's extension in lower case (".png", ".gltf"), which decides how a file is read or written.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace triview {

inline std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::ranges::transform(extension, extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

}  // namespace triview
