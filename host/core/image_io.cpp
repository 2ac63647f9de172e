#include "host/core/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"

namespace triview {

namespace {

void write_8bit(const std::filesystem::path& path, int width, int height, int channels,
                const std::vector<std::uint8_t>& pixels) {
  AtomicOutput file(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out)
    throw InputError(path.string() + ": no image writer for extension '" + path.extension().string() + "'");
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  if (channels == 4) spec.alpha_channel = 3;
  if (!out->open(file.temp_path().string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw RuntimeError(path.string() + ": cannot write image: " + out->geterror());
  file.commit();
}

}  // namespace

void write_rgb8(const std::filesystem::path& path, int width, int height,
                const std::vector<std::uint8_t>& rgb) {
  write_8bit(path, width, height, 3, rgb);
}

void write_rgba8(const std::filesystem::path& path, int width, int height,
                 const std::vector<std::uint8_t>& rgba) {
  write_8bit(path, width, height, 4, rgba);
}

}  // namespace triview
