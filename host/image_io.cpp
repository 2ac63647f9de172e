#include "host/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include "host/atomic_file.hpp"
#include "host/errors.hpp"

namespace triview {

void write_rgb8(const std::filesystem::path& path, int width, int height,
                const std::vector<std::uint8_t>& rgb) {
  AtomicOutput file(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out)
    throw InputError(path.string() + ": no image writer for extension '" + path.extension().string() + "'");
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(file.temp_path().string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) ||
      !out->close())
    throw RuntimeError(path.string() + ": cannot write image: " + out->geterror());
  file.commit();
}

}  // namespace triview
