#include "host/core/framebuffer.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/file_extension.hpp"
#include "host/core/image_io.hpp"
#include "host/core/srgb.hpp"

namespace triview {
namespace {

std::uint8_t to_srgb8(float linear) { return std::uint8_t(std::lround(srgb_encode(linear) * 255)); }

}  // namespace

void write_framebuffer(const std::filesystem::path& path, const Framebuffer& frame) {
  const std::size_t n = std::size_t(frame.width) * frame.height;
  if (lower_extension(path) != ".exr") {
    std::vector<std::uint8_t> rgba(n * 4);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) rgba[4 * i + k] = to_srgb8(frame.color[i][k]);
      rgba[4 * i + 3] = std::uint8_t(std::lround(std::clamp(frame.color[i].a, 0.0f, 1.0f) * 255));
    }
    write_rgba8(path, frame.width, frame.height, rgba);
    return;
  }
  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (frame.outputs.depth) names.insert(names.end(), {"Z", "gl_depth"});
  if (frame.outputs.normal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (frame.outputs.iterations) names.push_back("iterations");
  if (frame.outputs.instance_id) names.push_back("instance_id");
  if (frame.outputs.lod) names.push_back("lod");
  const std::size_t c = names.size();
  std::vector<float> pixels(n * c);
  for (std::size_t i = 0; i < n; ++i) {
    float* p = &pixels[i * c];
    for (int k = 0; k < 4; ++k) *p++ = frame.color[i][k];
    if (frame.outputs.depth) *p++ = frame.depth[i], *p++ = frame.gl_depth[i];
    if (frame.outputs.normal)
      for (int k = 0; k < 3; ++k) *p++ = frame.normal[i][k];
    if (frame.outputs.iterations) *p++ = float(frame.iterations[i]);
    if (frame.outputs.instance_id) *p++ = float(frame.instance_id[i]);
    if (frame.outputs.lod) *p++ = float(frame.lod[i]);
  }
  AtomicOutput file(path);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw RuntimeError("OpenImageIO has no OpenEXR writer");
  OIIO::ImageSpec spec(frame.width, frame.height, int(c), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.attribute("compression", "zip");
  spec.attribute("DateTime", "");  // same input, same bytes
  if (!out->open(file.temp_path().string(), spec) ||
      !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw RuntimeError(path.string() + ": cannot write image: " + out->geterror());
  file.commit();
}

std::vector<std::uint8_t> iteration_heat_map(const Framebuffer& frame, int max_iterations) {
  const std::size_t n = std::size_t(frame.width) * frame.height;
  std::vector<std::uint8_t> rgb(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    const float f = std::clamp(float(frame.iterations[i]) / float(std::max(1, max_iterations)), 0.0f, 1.0f);
    const float s = std::sqrt(f);  // spread the common low counts
    glm::vec3 c = frame.instance_id[i] >= 0 ? glm::vec3(1, 1 - s, 1 - s) : glm::vec3(0, 0, 1 - s);
    for (int k = 0; k < 3; ++k) rgb[3 * i + k] = std::uint8_t(std::lround(c[k] * 255));
  }
  return rgb;
}

}  // namespace triview
