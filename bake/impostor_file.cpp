#include "bake/impostor_file.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "bake/edt_shared.h"
#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/image_header.hpp"
#include "host/core/input_file.hpp"

namespace triview {
namespace {

const std::vector<std::string>& channel_names() {
  static const std::vector<std::string> names = {
      "near",    "far",     "dist",           "cyl_front",      "cyl_back",       "front.R", "front.G",
      "front.B", "front.A", "front_normal.X", "front_normal.Y", "front_normal.Z", "back.R",  "back.G",
      "back.B",  "back.A",  "back_normal.X",  "back_normal.Y",  "back_normal.Z"};
  return names;
}

// Ambient occlusion, when baked: after the others, so that files without it read as before.
const std::vector<std::string>& occlusion_channel_names() {
  static const std::vector<std::string> names = {"front.occlusion", "back.occlusion"};
  return names;
}

std::vector<std::string> channels_of(const Impostor& impostor) {
  std::vector<std::string> names = channel_names();
  if (impostor.has_occlusion())
    names.insert(names.end(), occlusion_channel_names().begin(), occlusion_channel_names().end());
  return names;
}

// Per texel, the channels in channels_of() order.
void pack(const ImpostorView& view, bool occlusion, std::vector<float>& out) {
  const std::size_t c = channel_names().size() + (occlusion ? 2 : 0);
  out.resize(view.texels() * c);
  for (std::size_t t = 0; t < view.texels(); ++t) {
    float* p = &out[t * c];
    p[0] = view.near[t], p[1] = view.far[t], p[2] = view.dist[t], p[3] = view.cyl_front[t],
    p[4] = view.cyl_back[t];
    for (int k = 0; k < 4; ++k) p[5 + k] = view.front.albedo[t][k], p[12 + k] = view.back.albedo[t][k];
    for (int k = 0; k < 3; ++k) p[9 + k] = view.front.normal[t][k], p[16 + k] = view.back.normal[t][k];
    if (occlusion) p[19] = view.front.occlusion[t], p[20] = view.back.occlusion[t];
  }
}

OIIO::ImageSpec view_spec(const Impostor& impostor, int v) {
  const ImpostorView& view = impostor.views[v];
  OIIO::ImageSpec spec(view.width, view.height, int(channels_of(impostor).size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels_of(impostor);
  spec.alpha_channel = -1;
  // A multi-part file needs one display window for all parts: the largest view.
  for (const ImpostorView& other : impostor.views) {
    spec.full_width = std::max(spec.full_width, other.width);
    spec.full_height = std::max(spec.full_height, other.height);
  }
  spec.attribute("name", std::string("view_") + kViewNames[v]);
  spec.attribute("compression", "zip");
  // The writer would stamp the current time: same input, same bytes.
  spec.attribute("DateTime", "");
  spec.attribute("triview:view", kViewNames[v]);
  spec.attribute("triview:axis_d", view.axis_d);
  if (v == 0) {
    spec.attribute("triview:format_version", impostor.version);
    spec.attribute("triview:box_min", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::VEC3),
                   &impostor.box.min);
    spec.attribute("triview:box_max", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::VEC3),
                   &impostor.box.max);
    spec.attribute("triview:h", impostor.h);
    spec.attribute("triview:radius", impostor.parameters.radius);
    spec.attribute("triview:epsilon", impostor.parameters.epsilon);
    spec.attribute("triview:resolution", impostor.parameters.resolution);
    spec.attribute("triview:cube", int(impostor.parameters.cube));
    spec.attribute("triview:source", impostor.source);
    spec.attribute("triview:source_triangles", std::to_string(impostor.source_triangles));
  }
  return spec;
}

struct Reader {
  std::string file;
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file + ": " + what); }
};

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::vec4& v) { return finite(glm::vec3(v)) && std::isfinite(v.w); }

// What read_impostor would refuse for being out of range or not finite, or empty: checked
// before writing, so a bake of a hostile mesh is an error instead of a file nothing reads.
std::string unreadable(const Impostor& impostor) {
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(impostor.box.min[axis]) || !std::isfinite(impostor.box.max[axis]) ||
        !(impostor.box.min[axis] < impostor.box.max[axis]))
      return "the box is not finite or empty";
  if (!(impostor.h > 0) || !std::isfinite(impostor.h)) return "h is not a positive finite number";
  if (!std::isfinite(impostor.parameters.radius) || !std::isfinite(impostor.parameters.epsilon))
    return "radius or epsilon is not finite";
  for (const ImpostorView& view : impostor.views) {
    const std::string name = std::string("view_") + kViewNames[&view - impostor.views.data()];
    for (std::size_t t = 0; t < view.texels(); ++t)
      if (!std::isfinite(view.near[t]) || !std::isfinite(view.far[t]) || !std::isfinite(view.dist[t]) ||
          !std::isfinite(view.cyl_front[t]) || !std::isfinite(view.cyl_back[t]) ||
          !finite(view.front.albedo[t]) || !finite(view.back.albedo[t]) || !finite(view.front.normal[t]) ||
          !finite(view.back.normal[t]))
        return name + " texel " + std::to_string(t) + " is not finite";
    if (impostor.has_occlusion() &&
        (view.front.occlusion.size() != view.texels() || view.back.occlusion.size() != view.texels()))
      return name + " has occlusion for some views or sides only";
    for (std::size_t t = 0; t < view.front.occlusion.size() && t < view.back.occlusion.size(); ++t)
      if (!(view.front.occlusion[t] >= 0 && view.front.occlusion[t] <= 1 && view.back.occlusion[t] >= 0 &&
            view.back.occlusion[t] <= 1))
        return name + " texel " + std::to_string(t) + " has an occlusion outside [0, 1]";
  }
  return "";
}

}  // namespace

void write_impostor(const std::filesystem::path& path, const Impostor& impostor) {
  if (const std::string problem = unreadable(impostor); !problem.empty())
    throw InputError(path.string() + ": not written, " + problem + " (the mesh " + impostor.source +
                     " is too large or degenerate to bake)");
  AtomicOutput file(path);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw RuntimeError("OpenImageIO has no OpenEXR writer");
  OIIO::ImageSpec specs[3] = {view_spec(impostor, 0), view_spec(impostor, 1), view_spec(impostor, 2)};
  if (!out->open(file.temp_path().string(), 3, specs))
    throw RuntimeError(path.string() + ": " + out->geterror());
  std::vector<float> pixels;
  for (int v = 0; v < 3; ++v) {
    if (v > 0 && !out->open(file.temp_path().string(), specs[v], OIIO::ImageOutput::AppendSubimage))
      throw RuntimeError(path.string() + ": " + out->geterror());
    pack(impostor.views[v], impostor.has_occlusion(), pixels);
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()))
      throw RuntimeError(path.string() + ": " + out->geterror());
  }
  if (!out->close()) throw RuntimeError(path.string() + ": " + out->geterror());
  file.commit();
}

Impostor read_impostor(const std::filesystem::path& path) {
  const Reader reader{path.string()};
  // A device is never read; an EXR's headers must fit the file before OpenEXR reads them.
  if (check_image_file(path) != ImageFormat::openexr) reader.fail("not an OpenEXR file");
  auto in = open_image(path, ImageFormat::openexr);
  if (!in) reader.fail("not a readable image: " + OIIO::geterror());
  if (std::string(in->format_name()) != "openexr") reader.fail("not an OpenEXR file");

  Impostor impostor;
  const OIIO::ImageSpec& head = in->spec();
  impostor.version = head.get_int_attribute("triview:format_version", -1);
  if (impostor.version == -1) reader.fail("not a triview impostor (no triview:format_version)");
  if (impostor.version != kImpostorFormatVersion)
    reader.fail("format version " + std::to_string(impostor.version) + ", this build reads version " +
                std::to_string(kImpostorFormatVersion));
  auto vec3 = [&](const char* name) {
    const OIIO::ParamValue* p = head.find_attribute(name);
    if (!p || p->type().basetype != OIIO::TypeDesc::FLOAT || p->type().aggregate != OIIO::TypeDesc::VEC3)
      reader.fail(std::string("missing ") + name + " (three floats)");
    const float* f = static_cast<const float*>(p->data());
    return glm::vec3(f[0], f[1], f[2]);
  };
  auto number = [&](const char* name) {
    const OIIO::ParamValue* p = head.find_attribute(name, OIIO::TypeFloat);
    if (!p) reader.fail(std::string("missing ") + name);
    const float f = *static_cast<const float*>(p->data());
    if (!std::isfinite(f)) reader.fail(std::string(name) + " is not finite");
    return f;
  };
  impostor.box.min = vec3("triview:box_min");
  impostor.box.max = vec3("triview:box_max");
  impostor.h = number("triview:h");
  impostor.parameters.radius = number("triview:radius");
  impostor.parameters.epsilon = number("triview:epsilon");
  impostor.parameters.resolution = head.get_int_attribute("triview:resolution", 0);
  impostor.parameters.cube = head.get_int_attribute("triview:cube", 0) != 0;
  impostor.source = head.get_string_attribute("triview:source");
  const std::string triangles = head.get_string_attribute("triview:source_triangles", "x");
  if (const std::optional<std::uint64_t> count = parse_count(triangles))
    impostor.source_triangles = *count;
  else
    reader.fail("triview:source_triangles '" + triangles + "' is not a count");
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(impostor.box.min[axis]) || !std::isfinite(impostor.box.max[axis]) ||
        !(impostor.box.min[axis] < impostor.box.max[axis]))
      reader.fail("triview:box_min/box_max do not describe a box");
  if (!(impostor.h > 0)) reader.fail("triview:h must be positive");
  if (impostor.parameters.resolution < 1) reader.fail("triview:resolution must be at least 1");
  if (impostor.parameters.radius < 0 || impostor.parameters.epsilon < 0)
    reader.fail("triview:radius and triview:epsilon must not be negative");

  std::vector<float> pixels;
  std::uint64_t held = 0;
  for (int v = 0; v < 3; ++v) {
    const std::string part = std::string("view_") + kViewNames[v];
    if (!in->seek_subimage(v, 0)) reader.fail("part " + part + " is missing");
    const OIIO::ImageSpec& spec = in->spec();
    ImpostorView& view = impostor.views[v];
    if (spec.get_string_attribute("triview:view") != kViewNames[v])
      reader.fail("part " + std::to_string(v) + " is not " + part);
    // In double, so a tiny h cannot overflow the conversion; no bake makes a side longer than
    // the distance transform's limit.
    const double along_a = std::round(double(impostor.box.extent()[view.axis_a]) / impostor.h);
    const double along_b = std::round(double(impostor.box.extent()[view.axis_b]) / impostor.h);
    if (!(along_a <= TRIVIEW_EDT_MAX_SIDE && along_b <= TRIVIEW_EDT_MAX_SIDE))
      reader.fail("the box and h make " + part + " wider than the " + std::to_string(TRIVIEW_EDT_MAX_SIDE) +
                  " texels a bake makes");
    const int expected_w = int(along_a), expected_h = int(along_b);
    if (spec.width != expected_w || spec.height != expected_h)
      reader.fail(part + " is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                  ", the box and h say " + std::to_string(expected_w) + "x" + std::to_string(expected_h));
    view.width = spec.width;
    view.height = spec.height;
    // The file's pixels and the view's arrays, before either is allocated: all three views
    // together within the budget.
    held +=
        check_budget(view.texels(), sizeof(float) * std::uint64_t(std::max(0, spec.nchannels)) + (5 + 16) * 4,
                     path.string() + ": " + part);
    if (held > memory_budget())
      reader.fail("the three views together exceed the memory budget of " +
                  std::to_string(memory_budget() >> 20) + " MiB");
    std::vector<int> index;
    for (const std::string& name : channel_names()) {
      const int c = spec.channelindex(name);
      if (c < 0) reader.fail(part + " has no channel '" + name + "'");
      index.push_back(c);
    }
    // Occlusion: on every part or on none (the first part decides).
    const int front_occlusion = spec.channelindex(occlusion_channel_names()[0]);
    const int back_occlusion = spec.channelindex(occlusion_channel_names()[1]);
    if ((front_occlusion < 0) != (back_occlusion < 0))
      reader.fail(part + " has one of the channels front.occlusion and back.occlusion but not the other");
    if (v == 0) impostor.parameters.occlusion = front_occlusion >= 0;
    if ((front_occlusion >= 0) != impostor.parameters.occlusion)
      reader.fail(part + (impostor.parameters.occlusion ? " has no" : " has") +
                  " occlusion channels, unlike part view_z");
    pixels.resize(view.texels() * spec.nchannels);
    if (!in->read_image(v, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
      reader.fail(part + ": " + in->geterror());
    const std::size_t n = view.texels();
    view.near.resize(n), view.far.resize(n), view.dist.resize(n), view.cyl_front.resize(n),
        view.cyl_back.resize(n);
    view.front.albedo.resize(n), view.back.albedo.resize(n), view.front.normal.resize(n),
        view.back.normal.resize(n);
    if (impostor.parameters.occlusion) view.front.occlusion.resize(n), view.back.occlusion.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      const float* p = &pixels[t * spec.nchannels];
      auto at = [&](int k) {
        const float value = p[index[k]];
        if (!std::isfinite(value))
          reader.fail(part + " channel " + channel_names()[k] + " texel " + std::to_string(t) +
                      " is not finite");
        return value;
      };
      view.near[t] = at(0), view.far[t] = at(1), view.dist[t] = at(2), view.cyl_front[t] = at(3),
      view.cyl_back[t] = at(4);
      for (int k = 0; k < 4; ++k) view.front.albedo[t][k] = at(5 + k), view.back.albedo[t][k] = at(12 + k);
      for (int k = 0; k < 3; ++k) view.front.normal[t][k] = at(9 + k), view.back.normal[t][k] = at(16 + k);
      if (impostor.parameters.occlusion) {
        const float front = p[front_occlusion], back = p[back_occlusion];
        if (!(front >= 0 && front <= 1 && back >= 0 && back <= 1))
          reader.fail(part + " texel " + std::to_string(t) + " has an occlusion outside [0, 1]");
        view.front.occlusion[t] = front, view.back.occlusion[t] = back;
      }
      if (view.dist[t] < 0 || view.cyl_front[t] < 0 || view.cyl_back[t] < 0)
        reader.fail(part + " texel " + std::to_string(t) + " has a negative distance or cylinder variation");
      if (view.near[t] > view.far[t] &&
          (view.near[t] != impostor.box.max[view.axis_d] || view.far[t] != impostor.box.min[view.axis_d]))
        reader.fail(part + " texel " + std::to_string(t) + " has near > far but is not marked empty");
    }
  }
  return impostor;
}

}  // namespace triview
