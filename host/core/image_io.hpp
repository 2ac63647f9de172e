#pragma once
// Image files through OpenImageIO, written atomically.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace triview {

// Writes 8-bit RGB pixels (row-major, top row first) to `path`; the format comes from the
// extension (png, jpg, exr, tif, ...). InputError for an extension no writer knows,
// RuntimeError when writing fails; either way nothing is left under `path`.
void write_rgb8(const std::filesystem::path& path, int width, int height,
                const std::vector<std::uint8_t>& rgb);

// The same with an alpha channel.
void write_rgba8(const std::filesystem::path& path, int width, int height,
                 const std::vector<std::uint8_t>& rgba);

}  // namespace triview
