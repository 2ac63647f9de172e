#include "bake/true_impostor_file.hpp"

#include <OpenImageIO/imageio.h>

#include <cmath>

#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/image_header.hpp"
#include "host/core/input_file.hpp"

namespace triview {
namespace {

constexpr const char* kVersionAttribute = "triview:true_impostor_version";

// Channels per texel, in file order: the depth groups, then normal and albedo of each layer.
std::vector<std::string> channel_names(int layers) {
  std::vector<std::string> names;
  for (int g = 0; g < layers / 4; ++g)
    for (const char* c : {"R", "G", "B", "A"}) names.push_back("layers" + std::to_string(g) + "." + c);
  for (int l = 0; l < layers; ++l) {
    for (const char* c : {"X", "Y", "Z"}) names.push_back("normal" + std::to_string(l) + "." + c);
    for (const char* c : {"R", "G", "B", "A"}) names.push_back("albedo" + std::to_string(l) + "." + c);
  }
  return names;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

// What read_true_impostor would refuse for being out of range or not finite: checked before
// writing, so a bake of a hostile mesh is an error instead of a file nothing reads.
std::string unreadable(const TrueImpostor& impostor) {
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(impostor.box.min[axis]) || !std::isfinite(impostor.box.max[axis]) ||
        !(impostor.box.min[axis] < impostor.box.max[axis]))
      return "the box is not finite or empty";
  if (!(impostor.h > 0) || !std::isfinite(impostor.h)) return "h is not a positive finite number";
  for (std::size_t i = 0; i < impostor.depth.size(); ++i) {
    const glm::vec3 n = impostor.normal[i];
    const glm::vec4 a = impostor.albedo[i];
    if (!std::isfinite(impostor.depth[i]) || !std::isfinite(n.x) || !std::isfinite(n.y) ||
        !std::isfinite(n.z) || !std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z) ||
        !std::isfinite(a.w))
      return "layer value " + std::to_string(i) + " is not finite";
  }
  return "";
}

}  // namespace

bool is_true_impostor_file(const std::filesystem::path& path) {
  try {
    // A device is never read; an EXR's headers must fit the file before OpenEXR reads them.
    if (check_image_file(path) != ImageFormat::openexr) return false;
  } catch (const InputError&) {
    return false;  // the reader that follows names what is wrong
  }
  auto in = open_image(path, ImageFormat::openexr);
  return in && in->spec().get_int_attribute(kVersionAttribute, -1) != -1;
}

void write_true_impostor(const std::filesystem::path& path, const TrueImpostor& impostor) {
  if (const std::string problem = unreadable(impostor); !problem.empty())
    throw InputError(path.string() + ": not written, " + problem + " (the mesh " + impostor.source +
                     " is too large or degenerate to bake)");
  const int layers = impostor.parameters.layers;
  const std::vector<std::string> names = channel_names(layers);
  OIIO::ImageSpec spec(impostor.width, impostor.height, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  spec.attribute("name", "true_impostor");
  spec.attribute("compression", "zip");
  spec.attribute("DateTime", "");  // the writer would stamp the time: same input, same bytes
  spec.attribute(kVersionAttribute, impostor.version);
  const OIIO::TypeDesc vec3(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::VEC3);
  spec.attribute("triview:box_min", vec3, &impostor.box.min);
  spec.attribute("triview:box_max", vec3, &impostor.box.max);
  spec.attribute("triview:h", impostor.h);
  spec.attribute("triview:resolution", impostor.parameters.resolution);
  spec.attribute("triview:cube", int(impostor.parameters.cube));
  spec.attribute("triview:layers", layers);
  spec.attribute("triview:source", impostor.source);
  spec.attribute("triview:source_triangles", std::to_string(impostor.source_triangles));

  std::vector<float> pixels(impostor.texels() * names.size());
  for (std::size_t t = 0; t < impostor.texels(); ++t) {
    float* p = &pixels[t * names.size()];
    const std::size_t base = t * layers;
    for (int l = 0; l < layers; ++l) *p++ = impostor.depth[base + l];
    for (int l = 0; l < layers; ++l) {
      for (int k = 0; k < 3; ++k) *p++ = impostor.normal[base + l][k];
      for (int k = 0; k < 4; ++k) *p++ = impostor.albedo[base + l][k];
    }
  }
  AtomicOutput file(path);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw RuntimeError("OpenImageIO has no OpenEXR writer");
  if (!out->open(file.temp_path().string(), spec) ||
      !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw RuntimeError(path.string() + ": " + out->geterror());
  file.commit();
}

TrueImpostor read_true_impostor(const std::filesystem::path& path) {
  if (check_image_file(path) != ImageFormat::openexr)
    fail(path, "not a True Impostors file (not an OpenEXR file)");
  auto in = open_image(path, ImageFormat::openexr);
  if (!in) fail(path, "not a readable image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  TrueImpostor impostor;
  impostor.version = spec.get_int_attribute(kVersionAttribute, -1);
  if (impostor.version == -1) fail(path, "not a True Impostors file (no triview:true_impostor_version)");
  if (impostor.version != kTrueImpostorFormatVersion)
    fail(path, "True Impostors format version " + std::to_string(impostor.version) +
                   ", this build reads version " + std::to_string(kTrueImpostorFormatVersion));
  auto vec3 = [&](const char* name) {
    const OIIO::ParamValue* p = spec.find_attribute(name);
    if (!p || p->type().basetype != OIIO::TypeDesc::FLOAT || p->type().aggregate != OIIO::TypeDesc::VEC3)
      fail(path, std::string("missing ") + name + " (three floats)");
    const float* f = static_cast<const float*>(p->data());
    return glm::vec3(f[0], f[1], f[2]);
  };
  impostor.box.min = vec3("triview:box_min");
  impostor.box.max = vec3("triview:box_max");
  impostor.h = spec.get_float_attribute("triview:h", 0.0f);
  impostor.parameters.resolution = spec.get_int_attribute("triview:resolution", 0);
  impostor.parameters.cube = spec.get_int_attribute("triview:cube", 0) != 0;
  impostor.parameters.layers = spec.get_int_attribute("triview:layers", 0);
  impostor.source = spec.get_string_attribute("triview:source");
  const std::string triangles = spec.get_string_attribute("triview:source_triangles", "x");
  if (const std::optional<std::uint64_t> count = parse_count(triangles))
    impostor.source_triangles = *count;
  else
    fail(path, "triview:source_triangles '" + triangles + "' is not a count");
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(impostor.box.min[axis]) || !std::isfinite(impostor.box.max[axis]) ||
        !(impostor.box.min[axis] < impostor.box.max[axis]))
      fail(path, "triview:box_min/box_max do not describe a box");
  if (!(impostor.h > 0) || !std::isfinite(impostor.h)) fail(path, "triview:h must be positive");
  if (impostor.parameters.resolution < 1) fail(path, "triview:resolution must be at least 1");
  const int layers = impostor.parameters.layers;
  if (layers < 4 || layers > 64 || layers % 4 != 0)
    fail(path, "triview:layers must be a multiple of 4 from 4 to 64");
  impostor.width = spec.width;
  impostor.height = spec.height;
  const double along_x = std::round(double(impostor.box.extent().x) / impostor.h);
  const double along_y = std::round(double(impostor.box.extent().y) / impostor.h);
  if (!(along_x <= 16384 && along_y <= 16384))
    fail(path, "the box and h make the layers wider than the 16384 texels a bake makes");
  const int expected_w = int(along_x), expected_h = int(along_y);
  if (spec.width != expected_w || spec.height != expected_h)
    fail(path, "the layers are " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                   ", the box and h say " + std::to_string(expected_w) + "x" + std::to_string(expected_h));

  const std::vector<std::string> names = channel_names(layers);
  std::vector<int> index;
  for (const std::string& name : names) {
    const int c = spec.channelindex(name);
    if (c < 0) fail(path, "no channel '" + name + "'");
    index.push_back(c);
  }
  // The file's pixels and the layers, before either is allocated.
  check_budget(impostor.texels(),
               sizeof(float) * std::uint64_t(spec.nchannels) + std::uint64_t(layers) * (1 + 3 + 4) * 4,
               path.string() + ": the layers");
  std::vector<float> pixels(impostor.texels() * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
    fail(path, in->geterror());
  const std::size_t n = impostor.texels() * layers;
  impostor.depth.resize(n);
  impostor.normal.resize(n);
  impostor.albedo.resize(n);
  for (std::size_t t = 0; t < impostor.texels(); ++t) {
    const float* p = &pixels[t * spec.nchannels];
    std::size_t c = 0;
    auto next = [&]() {
      const float value = p[index[c]];
      if (!std::isfinite(value))
        fail(path, "channel " + names[c] + " texel " + std::to_string(t) + " is not finite");
      ++c;
      return value;
    };
    const std::size_t base = t * layers;
    for (int l = 0; l < layers; ++l) impostor.depth[base + l] = next();
    for (int l = 0; l < layers; ++l) {
      for (int k = 0; k < 3; ++k) impostor.normal[base + l][k] = next();
      for (int k = 0; k < 4; ++k) impostor.albedo[base + l][k] = next();
    }
    for (int l = 0; l < layers; l += 2) {
      const float enter = impostor.depth[base + l], leave = impostor.depth[base + l + 1];
      const bool empty = enter == TrueImpostor::kEmptyEnter && leave == TrueImpostor::kEmptyLeave;
      if (!empty && !(impostor.box.min.z <= enter && enter <= leave && leave <= impostor.box.max.z))
        fail(path, "texel " + std::to_string(t) + " layers " + std::to_string(l) + "-" +
                       std::to_string(l + 1) + " are neither an interval in the box nor marked empty");
    }
  }
  return impostor;
}

}  // namespace triview
