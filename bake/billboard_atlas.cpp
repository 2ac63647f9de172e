#include "bake/billboard_atlas.hpp"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/file_extension.hpp"
#include "host/core/image_header.hpp"
#include "host/core/input_file.hpp"
#include "host/core/memory_budget.hpp"
#include "host/core/parallel_for.hpp"
#include "host/core/srgb.hpp"

namespace triview {
namespace {

constexpr int kSamples = 2;  // per texel side: coverage alpha from 4 samples

}  // namespace

void check_atlas_parameters(const AtlasParameters& p) {
  if (p.slices < 1 || p.slices > 256)
    throw InputError("--slices: must be in [1, 256], got " + std::to_string(p.slices));
  if (p.stacks < 1 || p.stacks > 256)
    throw InputError("--stacks: must be in [1, 256], got " + std::to_string(p.stacks));
  if (p.frames < 1 || p.frames > 1024)
    throw InputError("--frames: must be in [1, 1024], got " + std::to_string(p.frames));
  if (p.cell < 4 || p.cell > 1024)
    throw InputError("--cell: must be in [4, 1024], got " + std::to_string(p.cell));
  const std::uint64_t texels = std::uint64_t(p.slices) * p.cell * p.stacks * p.frames * p.cell;
  if (texels > (1ull << 28))
    throw InputError("the atlas would have " + std::to_string(texels) + " texels; at most 268435456");
}

float BillboardAtlas::elevation_min() const { return parameters.hemisphere ? 0.0f : -glm::half_pi<float>(); }
float BillboardAtlas::elevation_step() const {
  return (parameters.hemisphere ? glm::half_pi<float>() : glm::pi<float>()) / float(parameters.stacks);
}
glm::vec3 BillboardAtlas::view_direction(int slice, int stack) const {
  const float a = glm::two_pi<float>() * float(slice) / float(parameters.slices);
  const float e = elevation_min() + (float(stack) + 0.5f) * elevation_step();
  return glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
}

std::vector<glm::ivec4> opaque_cell_spans(const BillboardAtlas& atlas, const std::vector<bool>& opaque) {
  const int cell = atlas.parameters.cell, cells_per_row = atlas.parameters.slices;
  const std::size_t width = std::size_t(atlas.width());
  std::vector<glm::ivec4> spans(atlas.color.size() / std::size_t(cell * cell),
                                glm::ivec4(cell, -1, cell, -1));
  for (std::size_t t = 0; t < opaque.size(); ++t) {
    if (!opaque[t]) continue;
    const int x = int(t % width), y = int(t / width);
    glm::ivec4& b = spans[std::size_t((y / cell) * cells_per_row + x / cell)];
    b = glm::ivec4(std::min(b.x, x % cell), std::max(b.y, x % cell), std::min(b.z, y % cell),
                   std::max(b.w, y % cell));
  }
  return spans;
}

BillboardAtlas bake_billboard_atlas(const std::vector<Mesh>& poses, const AtlasParameters& parameters,
                                    float cycle_seconds, const std::string& source) {
  check_atlas_parameters(parameters);
  if (int(poses.size()) != parameters.frames) throw RuntimeError("one pose per atlas frame expected");
  BillboardAtlas atlas;
  atlas.parameters = parameters;
  atlas.cycle_seconds = cycle_seconds;
  atlas.source = source;
  float y_min = INFINITY, y_max = -INFINITY, radius = 0;
  for (const Mesh& m : poses)
    for (const glm::vec3& p : m.positions) {
      y_min = std::min(y_min, p.y);
      y_max = std::max(y_max, p.y);
      radius = std::max(radius, std::hypot(p.x, p.z));
    }
  atlas.half_width = radius * 1.02f;  // a little margin so the silhouette never touches the edge
  atlas.model_height = y_max - y_min;
  for (int j = 0; j < parameters.stacks; ++j) {
    const float e = atlas.elevation_min() + (float(j) + 0.5f) * atlas.elevation_step();
    const float slant = std::abs(std::tan(e)) * atlas.half_width;
    const float margin = 0.01f * atlas.model_height;
    atlas.stack_v.emplace_back(y_min - slant - margin, y_max + slant + margin);
  }
  const std::size_t texels = std::size_t(atlas.width()) * atlas.height();
  check_budget(texels, sizeof(glm::vec4) + sizeof(glm::vec3),
               "billboard atlas of " + std::to_string(atlas.width()) + " x " +
                   std::to_string(atlas.height()) + " texels");
  atlas.color.assign(texels, glm::vec4(0));
  atlas.normal.assign(texels, glm::vec3(0));

  const int cell = parameters.cell, n = cell * kSamples;
  const int cells = parameters.slices * parameters.stacks * parameters.frames;
  auto render = [&](int index) {
    const int slice = index % parameters.slices, stack = (index / parameters.slices) % parameters.stacks,
              frame = index / (parameters.slices * parameters.stacks);
    const Mesh& mesh = poses[frame];
    const float a = glm::two_pi<float>() * float(slice) / float(parameters.slices);
    const glm::vec3 d = atlas.view_direction(slice, stack);
    const glm::vec3 h(std::sin(a), 0, std::cos(a)), r(std::cos(a), 0, -std::sin(a));
    const float tan_e = d.y / std::max(1e-6f, std::hypot(d.x, d.z));
    const glm::vec2 v = atlas.stack_v[stack];
    // Sample grid coordinates of a model point, and its nearness to the viewer.
    auto project = [&](glm::vec3 p) {
      const float u = glm::dot(p, r), height = p.y - tan_e * glm::dot(p, h);
      return glm::vec3((u + atlas.half_width) / (2 * atlas.half_width) * n, (v.y - height) / (v.y - v.x) * n,
                       glm::dot(p, d));
    };
    std::vector<float> depth(std::size_t(n) * n, -INFINITY);
    std::vector<std::int32_t> hit(std::size_t(n) * n, -1);
    std::vector<glm::vec3> bary(std::size_t(n) * n);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const glm::uvec3 tri = mesh.triangles[t];
      const glm::vec3 p0 = project(mesh.positions[tri.x]), p1 = project(mesh.positions[tri.y]),
                      p2 = project(mesh.positions[tri.z]);
      const float area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
      if (area == 0) continue;
      const int x0 = std::max(0, int(std::floor(std::min({p0.x, p1.x, p2.x}))));
      const int x1 = std::min(n - 1, int(std::ceil(std::max({p0.x, p1.x, p2.x}))));
      const int y0 = std::max(0, int(std::floor(std::min({p0.y, p1.y, p2.y}))));
      const int y1 = std::min(n - 1, int(std::ceil(std::max({p0.y, p1.y, p2.y}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const float px = x + 0.5f, py = y + 0.5f;
          const float w0 = ((p1.x - px) * (p2.y - py) - (p2.x - px) * (p1.y - py)) / area;
          const float w1 = ((p2.x - px) * (p0.y - py) - (p0.x - px) * (p2.y - py)) / area;
          const float w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = w0 * p0.z + w1 * p1.z + w2 * p2.z;
          const std::size_t s = std::size_t(y) * n + x;
          if (z <= depth[s]) continue;  // nearer wins; equal keeps the earlier triangle
          depth[s] = z;
          hit[s] = std::int32_t(t);
          bary[s] = glm::vec3(w0, w1, w2);
        }
    }
    const int ox = slice * cell, oy = (frame * parameters.stacks + stack) * cell;
    for (int y = 0; y < cell; ++y)
      for (int x = 0; x < cell; ++x) {
        glm::vec3 color(0), normal(0);
        int covered = 0;
        for (int sy = 0; sy < kSamples; ++sy)
          for (int sx = 0; sx < kSamples; ++sx) {
            const std::size_t s = std::size_t(y * kSamples + sy) * n + x * kSamples + sx;
            if (hit[s] < 0) continue;
            ++covered;
            color += glm::vec3(mesh.albedo(std::size_t(hit[s]), bary[s]));
            normal += mesh.normal(std::size_t(hit[s]), bary[s]);
          }
        if (!covered) continue;
        const std::size_t texel = std::size_t(oy + y) * atlas.width() + ox + x;
        atlas.color[texel] = glm::vec4(color / float(covered), float(covered) / (kSamples * kSamples));
        atlas.normal[texel] = glm::length(normal) > 0 ? glm::normalize(normal) : glm::vec3(0, 0, 0);
      }
  };
  // Cells are independent: each written by exactly one thread.
  parallel_for(std::size_t(cells), [&](std::size_t c) { render(int(c)); });
  return atlas;
}

namespace {

const std::vector<std::string>& atlas_channels() {
  static const std::vector<std::string> names = {"R", "G", "B", "A", "N.X", "N.Y", "N.Z"};
  return names;
}

// The metadata, one list for both formats: typed attributes in OpenEXR, text in PNG (whose
// text chunks hold strings only). The reader accepts either form of each.
void set_metadata(OIIO::ImageSpec& spec, const BillboardAtlas& atlas, bool as_text) {
  const AtlasParameters& p = atlas.parameters;
  auto set_int = [&](const char* name, int v) {
    if (as_text)
      spec.attribute(name, std::to_string(v));
    else
      spec.attribute(name, v);
  };
  auto set_float = [&](const char* name, float v) {
    if (as_text)
      spec.attribute(name, OIIO::Strutil::fmt::format("{:.9g}", v));
    else
      spec.attribute(name, v);
  };
  set_int("triview:atlas_version", atlas.version);
  set_int("triview:slices", p.slices);
  set_int("triview:stacks", p.stacks);
  set_int("triview:frames", p.frames);
  set_int("triview:cell", p.cell);
  set_int("triview:hemisphere", int(p.hemisphere));
  set_float("triview:half_width", atlas.half_width);
  set_float("triview:model_height", atlas.model_height);
  set_float("triview:cycle_seconds", atlas.cycle_seconds);
  if (as_text) {
    std::string rows;
    for (const glm::vec2& v : atlas.stack_v)
      rows += OIIO::Strutil::fmt::format("{}{:.9g} {:.9g}", rows.empty() ? "" : " ", v.x, v.y);
    spec.attribute("triview:stack_v", rows);
  } else {
    spec.attribute("triview:stack_v", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, int(2 * atlas.stack_v.size())),
                   atlas.stack_v.data());
  }
  spec.attribute("triview:source", atlas.source);
}

// OpenEXR: float channels R G B A N.X N.Y N.Z.
void write_exr_atlas(const std::filesystem::path& temp, const std::string& name,
                     const BillboardAtlas& atlas) {
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw RuntimeError("OpenImageIO has no OpenEXR writer");
  OIIO::ImageSpec spec(atlas.width(), atlas.height(), int(atlas_channels().size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = atlas_channels();
  spec.alpha_channel = 3;
  spec.attribute("compression", "zip");
  spec.attribute("DateTime", "");  // same input, same bytes
  set_metadata(spec, atlas, false);
  std::vector<float> pixels(std::size_t(atlas.width()) * atlas.height() * 7);
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    for (int k = 0; k < 4; ++k) pixels[7 * t + k] = atlas.color[t][k];
    for (int k = 0; k < 3; ++k) pixels[7 * t + 4 + k] = atlas.normal[t][k];
  }
  if (!out->open(temp.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) ||
      !out->close())
    throw RuntimeError(name + ": cannot write the atlas: " + out->geterror());
}

// PNG, 16-bit RGBA, twice the atlas's width: the colour on the left (sRGB, alpha the
// coverage), the normals on the right (n * 0.5 + 0.5, the same alpha), so the file shows as
// it renders in any viewer.
constexpr float kPngMax = 65535;

void write_png_atlas(const std::filesystem::path& temp, const std::string& name,
                     const BillboardAtlas& atlas) {
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw RuntimeError("OpenImageIO has no PNG writer");
  const int w = atlas.width(), h = atlas.height();
  OIIO::ImageSpec spec(2 * w, h, 4, OIIO::TypeDesc::UINT16);
  spec.attribute("DateTime", "");
  spec.attribute("triview:layout", "color | normal");
  spec.attribute("oiio:UnassociatedAlpha", 1);  // colour as it is, not divided by alpha
  set_metadata(spec, atlas, true);
  std::vector<std::uint16_t> pixels(std::size_t(2 * w) * h * 4);
  auto quantize = [](float v) { return std::uint16_t(std::lround(std::clamp(v, 0.0f, 1.0f) * kPngMax)); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t t = std::size_t(y) * w + x;
      std::uint16_t* color = &pixels[(std::size_t(y) * 2 * w + x) * 4];
      std::uint16_t* normal = color + std::size_t(w) * 4;
      for (int k = 0; k < 3; ++k) {
        color[k] = quantize(srgb_encode(atlas.color[t][k]));
        normal[k] = quantize(atlas.normal[t][k] * 0.5f + 0.5f);
      }
      color[3] = normal[3] = quantize(atlas.color[t].a);
    }
  if (!out->open(temp.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT16, pixels.data()) ||
      !out->close())
    throw RuntimeError(name + ": cannot write the atlas: " + out->geterror());
}

}  // namespace

void write_billboard_atlas(const std::filesystem::path& path, const BillboardAtlas& atlas) {
  // What read_billboard_atlas would refuse as not finite: an error now, not a file nothing reads.
  std::string problem;
  if (!(atlas.half_width > 0) || !std::isfinite(atlas.half_width)) problem = "the half width is not finite";
  if (!(atlas.model_height > 0) || !std::isfinite(atlas.model_height))
    problem = "the model height is not finite";
  if (!(atlas.cycle_seconds >= 0) || !std::isfinite(atlas.cycle_seconds))
    problem = "the animation cycle is not finite";
  for (const glm::vec2& v : atlas.stack_v)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !(v.x < v.y)) problem = "a stack's span is not finite";
  for (std::size_t t = 0; t < atlas.color.size() && problem.empty(); ++t)
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(atlas.color[t][k]) || (k < 3 && !std::isfinite(atlas.normal[t][k])))
        problem = "texel " + std::to_string(t) + " is not finite";
  if (!problem.empty())
    throw InputError(path.string() + ": not written, " + problem + " (the model " + atlas.source +
                     " is too large or its animation too long)");
  AtomicOutput file(path);
  if (lower_extension(path) == ".png")
    write_png_atlas(file.temp_path(), path.string(), atlas);
  else
    write_exr_atlas(file.temp_path(), path.string(), atlas);
  file.commit();
}

BillboardAtlas read_billboard_atlas(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto fail = [&](const std::string& what) -> void { throw InputError(file + ": " + what); };
  // A device is never read; an EXR's headers or a PNG's chunks must fit the file before the
  // library reads them.
  const ImageFormat format = check_image_file(path);
  if (format == ImageFormat::other) fail("not a triview billboard atlas (neither OpenEXR nor PNG)");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // PNG colour as written, not multiplied by alpha
  auto in = open_image(path, format, &config);
  if (!in) fail("not a readable image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const bool png = format == ImageFormat::png;
  BillboardAtlas atlas;
  atlas.version = spec.get_int_attribute("triview:atlas_version", -1);
  if (atlas.version == -1) fail("not a triview billboard atlas (no triview:atlas_version)");
  if (atlas.version != kAtlasFormatVersion)
    fail("atlas format version " + std::to_string(atlas.version) + ", this build reads version " +
         std::to_string(kAtlasFormatVersion));
  AtlasParameters& p = atlas.parameters;
  p.slices = spec.get_int_attribute("triview:slices", 0);
  p.stacks = spec.get_int_attribute("triview:stacks", 0);
  p.frames = spec.get_int_attribute("triview:frames", 0);
  p.cell = spec.get_int_attribute("triview:cell", 0);
  p.hemisphere = spec.get_int_attribute("triview:hemisphere", 0) != 0;
  try {
    check_atlas_parameters(p);
  } catch (const InputError& e) {
    fail(std::string("metadata: ") + e.what());
  }
  atlas.half_width = spec.get_float_attribute("triview:half_width", -1);
  atlas.model_height = spec.get_float_attribute("triview:model_height", -1);
  atlas.cycle_seconds = spec.get_float_attribute("triview:cycle_seconds", -1);
  atlas.source = spec.get_string_attribute("triview:source");
  if (!(atlas.half_width > 0) || !std::isfinite(atlas.half_width))
    fail("triview:half_width must be positive");
  if (!(atlas.model_height > 0) || !std::isfinite(atlas.model_height))
    fail("triview:model_height must be positive");
  if (!(atlas.cycle_seconds >= 0) || !std::isfinite(atlas.cycle_seconds))
    fail("triview:cycle_seconds must not be negative");
  std::vector<float> rows;
  if (const OIIO::ParamValue* v = spec.find_attribute("triview:stack_v")) {
    if (v->type() == OIIO::TypeDesc::STRING)
      rows = OIIO::Strutil::extract_from_list_string<float>(v->get_string(), 0, 0.0f, " ");
    else if (v->type().basetype == OIIO::TypeDesc::FLOAT)
      rows.assign(static_cast<const float*>(v->data()),
                  static_cast<const float*>(v->data()) + v->type().numelements() * v->type().aggregate);
  }
  if (rows.size() != 2u * p.stacks) fail("triview:stack_v must hold two floats per stack");
  for (int j = 0; j < p.stacks; ++j) {
    atlas.stack_v.emplace_back(rows[2 * j], rows[2 * j + 1]);
    if (!(atlas.stack_v.back().x < atlas.stack_v.back().y))
      fail("triview:stack_v: stack " + std::to_string(j) + " is empty");
  }
  const int file_width = png ? 2 * atlas.width() : atlas.width();
  if (spec.width != file_width || spec.height != atlas.height())
    fail("is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", the metadata says " +
         std::to_string(file_width) + "x" + std::to_string(atlas.height()));
  const std::size_t n = std::size_t(atlas.width()) * atlas.height();
  // The file's pixels and the atlas's texels, before either is allocated.
  check_budget(
      std::uint64_t(spec.width) * std::uint64_t(spec.height),
      sizeof(float) * std::uint64_t(std::max(spec.nchannels, 4)) + sizeof(glm::vec4) + sizeof(glm::vec3),
      file + ": the atlas");
  atlas.color.resize(n);
  atlas.normal.resize(n);
  if (png) {
    if (spec.nchannels != 4) fail("a PNG atlas has 4 channels (colour | normal side by side)");
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * 4);
    if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data())) fail(in->geterror());
    const int w = atlas.width();
    for (std::size_t t = 0; t < n; ++t) {
      const std::size_t y = t / std::size_t(w), x = t % std::size_t(w);
      const float* color = &pixels[(y * 2 * w + x) * 4];
      const float* normal = color + std::size_t(w) * 4;
      atlas.color[t] =
          glm::vec4(srgb_decode(color[0]), srgb_decode(color[1]), srgb_decode(color[2]), color[3]);
      const glm::vec3 m = glm::vec3(normal[0], normal[1], normal[2]) * 2.0f - 1.0f;
      atlas.normal[t] = color[3] > 0 && glm::length(m) > 0 ? glm::normalize(m) : glm::vec3(0);
    }
    return atlas;
  }
  std::vector<int> index;
  for (const std::string& name : atlas_channels()) {
    const int c = spec.channelindex(name);
    if (c < 0) fail("has no channel '" + name + "'");
    index.push_back(c);
  }
  std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) fail(in->geterror());
  for (std::size_t t = 0; t < n; ++t) {
    const float* px = &pixels[t * spec.nchannels];
    for (int k = 0; k < 7; ++k)
      if (!std::isfinite(px[index[k]])) fail("texel " + std::to_string(t) + " is not finite");
    atlas.color[t] = glm::vec4(px[index[0]], px[index[1]], px[index[2]], px[index[3]]);
    atlas.normal[t] = glm::vec3(px[index[4]], px[index[5]], px[index[6]]);
    if (atlas.color[t].a < 0 || atlas.color[t].a > 1)
      fail("texel " + std::to_string(t) + " has alpha outside [0, 1]");
  }
  return atlas;
}

}  // namespace triview
