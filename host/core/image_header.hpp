#pragma once
// The structure an image library parses before it reads a pixel, checked against the bytes
// the file holds: OpenEXR allocates each header attribute and its offset tables, and libpng
// each chunk, at the size the file states, so a 1 KB file can ask for gigabytes before it is
// found short. Readers of the project's own image files (impostors, True Impostors, atlases)
// and of textures call this first, then open the file with the library for its format.
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <memory>

namespace triview {

enum class ImageFormat { other, png, openexr };

// The file's format by its first bytes, after check_input_file; for PNG and OpenEXR, their
// structure checked too: InputError naming the file when an EXR attribute, an EXR part's
// offset table or a PNG chunk before the image data claims more bytes than the file holds.
ImageFormat check_image_file(const std::filesystem::path& path);

// The file opened by OpenImageIO's reader for `format` alone (PNG or OpenEXR; any reader for
// other), so no other format's reader guesses at the bytes; null when it cannot be opened.
std::unique_ptr<OIIO::ImageInput> open_image(const std::filesystem::path& path, ImageFormat format,
                                             const OIIO::ImageSpec* config = nullptr);

}  // namespace triview
