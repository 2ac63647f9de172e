#include "tests/catalog_files.hpp"

#include <OpenImageIO/imageio.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/skinned_model.hpp"
#include "bake/true_impostor_file.hpp"
#include "tests/gltf_support.hpp"
#include "tests/impostor_fixtures.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

namespace fs = std::filesystem;

void put(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string get(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

template <class T>
std::string bytes_of(const T& value) {
  return std::string(reinterpret_cast<const char*>(&value), sizeof value);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("catalog generator: " + what);
}

// ---- OpenEXR: valid files read back part by part, changed, written again ------------------------

// One part of an EXR file: its header and its pixels as floats.
struct Part {
  OIIO::ImageSpec spec;
  std::vector<float> pixels;

  float& at(int x, int y, const std::string& channel) {
    const int c = spec.channelindex(channel);
    require(c >= 0, "no channel " + channel);
    return pixels[(std::size_t(y) * spec.width + x) * spec.nchannels + c];
  }
};
using Parts = std::vector<Part>;

Parts read_parts(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  require(bool(in), "cannot read back " + path.string());
  Parts parts;
  for (int s = 0; in->seek_subimage(s, 0); ++s) {
    Part part;
    part.spec = in->spec();
    part.pixels.resize(part.spec.image_pixels() * part.spec.nchannels);
    require(in->read_image(s, 0, 0, part.spec.nchannels, OIIO::TypeDesc::FLOAT, part.pixels.data()),
            "cannot read back " + path.string());
    part.spec.set_format(OIIO::TypeDesc::FLOAT);
    part.spec.channelformats.clear();
    parts.push_back(std::move(part));
  }
  return parts;
}

// Uncompressed, so that byte patches below find the header's fields and the pixels in place.
void write_parts(const fs::path& path, Parts parts) {
  fs::create_directories(path.parent_path());
  auto out = OIIO::ImageOutput::create("openexr");
  require(bool(out), "no OpenEXR writer");
  std::vector<OIIO::ImageSpec> specs;
  // A fresh header per part with the triview attributes and the part's name: what OpenImageIO
  // adds on reading (chunk counts, windows) would disagree with a changed size.
  for (Part& part : parts) {
    OIIO::ImageSpec spec(part.spec.width, part.spec.height, part.spec.nchannels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = part.spec.channelnames;
    // OpenEXR's parts share one display window; a part's own size is its data window.
    spec.full_width = parts[0].spec.full_width, spec.full_height = parts[0].spec.full_height;
    for (const OIIO::ParamValue& p : part.spec.extra_attribs)
      if (p.name().string().rfind("triview:", 0) == 0 || p.name() == "name")
        spec.attribute(p.name(), p.type(), p.data());
    spec.attribute("compression", "none");
    specs.push_back(spec);
  }
  const std::string what = "cannot write " + path.string() + ": ";
  require(out->open(path.string(), int(specs.size()), specs.data()), what + out->geterror());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0)
      require(out->open(path.string(), specs[i], OIIO::ImageOutput::AppendSubimage), what + out->geterror());
    require(out->write_image(OIIO::TypeDesc::FLOAT, parts[i].pixels.data()), what + out->geterror());
  }
  require(out->close(), what + out->geterror());
}

// The file at `from`, changed by `change`, written to `to`.
void variant(const fs::path& from, const fs::path& to, const std::function<void(Parts&)>& change) {
  Parts parts = read_parts(from);
  change(parts);
  write_parts(to, std::move(parts));
}

// The offset in an EXR header of attribute `name`'s 4-byte size (its value follows it).
std::size_t attribute_size_at(const std::string& bytes, const std::string& name, std::size_t from = 0) {
  const std::size_t at = bytes.find(name + '\0', from);
  require(at != std::string::npos, "no attribute " + name);
  const std::size_t type_end = bytes.find('\0', at + name.size() + 1);
  return type_end + 1;
}

void patch_u32(std::string& bytes, std::size_t at, std::uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

void write_impostor_files(const fs::path& dir) {
  const fs::path ok = dir / "ok_impostor.exr";
  write_impostor(ok, four_texel_impostor("catalog"));
  auto head = [](Parts& p) -> OIIO::ImageSpec& { return p[0].spec; };
  variant(ok, dir / "impostor_uncompressed.exr", [](Parts&) {});
  variant(ok, dir / "impostor_version_2.exr",
          [&](Parts& p) { head(p).attribute("triview:format_version", 2); });
  variant(ok, dir / "impostor_no_version.exr",
          [&](Parts& p) { head(p).erase_attribute("triview:format_version"); });
  variant(ok, dir / "impostor_no_box.exr", [&](Parts& p) { head(p).erase_attribute("triview:box_min"); });
  variant(ok, dir / "impostor_box_float.exr", [&](Parts& p) { head(p).attribute("triview:box_max", 1.0f); });
  variant(ok, dir / "impostor_box_empty.exr", [&](Parts& p) {
    const float max[3] = {0, 1, 1};
    head(p).attribute("triview:box_max", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::VEC3), max);
  });
  variant(ok, dir / "impostor_h_zero.exr", [&](Parts& p) { head(p).attribute("triview:h", 0.0f); });
  variant(ok, dir / "impostor_h_nan.exr",
          [&](Parts& p) { head(p).attribute("triview:h", std::numeric_limits<float>::quiet_NaN()); });
  variant(ok, dir / "impostor_h_tiny.exr", [&](Parts& p) { head(p).attribute("triview:h", 1e-9f); });
  variant(ok, dir / "impostor_no_h.exr", [&](Parts& p) { head(p).erase_attribute("triview:h"); });
  variant(ok, dir / "impostor_resolution_zero.exr",
          [&](Parts& p) { head(p).attribute("triview:resolution", 0); });
  variant(ok, dir / "impostor_radius_negative.exr",
          [&](Parts& p) { head(p).attribute("triview:radius", -1.0f); });
  variant(ok, dir / "impostor_triangles_word.exr",
          [&](Parts& p) { head(p).attribute("triview:source_triangles", "twelve"); });
  variant(ok, dir / "impostor_triangles_negative.exr",
          [&](Parts& p) { head(p).attribute("triview:source_triangles", "-12"); });
  // One view a row short of the others: its size no longer follows from the box and h.
  variant(ok, dir / "impostor_view_short.exr", [](Parts& p) {
    Part& x = p[1];
    x.spec.height -= 1;
    x.pixels.resize(x.spec.image_pixels() * x.spec.nchannels);
  });
  variant(ok, dir / "impostor_channel_missing.exr", [](Parts& p) {
    for (std::string& name : p[2].spec.channelnames)
      if (name == "cyl_back") name = "cylinder_back";
  });
  variant(ok, dir / "impostor_texel_nan.exr",
          [](Parts& p) { p[0].at(2, 1, "dist") = std::numeric_limits<float>::quiet_NaN(); });
  variant(ok, dir / "impostor_texel_inf.exr",
          [](Parts& p) { p[1].at(1, 1, "front_normal.Y") = std::numeric_limits<float>::infinity(); });
  variant(ok, dir / "impostor_near_after_far.exr", [](Parts& p) {
    p[0].at(1, 1, "near") = 0.9f;
    p[0].at(1, 1, "far") = 0.1f;
  });
  variant(ok, dir / "impostor_dist_negative.exr", [](Parts& p) { p[2].at(0, 0, "dist") = -1.0f; });
  variant(ok, dir / "impostor_two_parts.exr", [](Parts& p) { p.pop_back(); });
  variant(ok, dir / "impostor_views_swapped.exr", [](Parts& p) { p[1].spec.attribute("triview:view", "y"); });

  // Damage to the file's structure, in an uncompressed copy: what check_image_file reads.
  const std::string plain = get(dir / "impostor_uncompressed.exr");
  std::string b = plain;
  patch_u32(b, attribute_size_at(b, "triview:source"), 0x7fff0000u);
  put(dir / "exr_attribute_huge.exr", b);
  b = plain;
  patch_u32(b, attribute_size_at(b, "triview:source"), 0x80000010u);
  put(dir / "exr_attribute_negative.exr", b);
  b = plain;
  patch_u32(b, attribute_size_at(b, "triview:h"), 8);
  put(dir / "exr_float_of_8.exr", b);
  b = plain;
  // The first channel's pixel type, then its x sampling.
  const std::size_t list = attribute_size_at(b, "channels") + 4;
  const std::size_t type_at = b.find('\0', list) + 1;
  patch_u32(b, type_at, 7);
  put(dir / "exr_pixel_type_7.exr", b);
  b = plain;
  patch_u32(b, type_at + 8, 0);
  put(dir / "exr_sampling_0.exr", b);
  b = plain;
  patch_u32(b, attribute_size_at(b, "chunkCount") + 4, 0x7fffffffu);
  put(dir / "exr_chunks_huge.exr", b);
  b = plain;
  // The first part's data window a million pixels wide (x1, after the size, x0 and y0): one
  // scanline chunk then decompresses to tens of megabytes.
  patch_u32(b, attribute_size_at(b, "dataWindow") + 4 + 8, 1048579);
  put(dir / "exr_window_wide.exr", b);
  put(dir / "exr_truncated.exr", plain.substr(0, plain.size() * 2 / 3));
  put(dir / "exr_magic_only.exr", plain.substr(0, 8));
  put(dir / "exr_header_cut.exr", plain.substr(0, 300));
  // The offset table's first entry (after the three headers) pointing far past the end.
  b = plain;
  const std::size_t last_name = b.rfind("view_y");
  std::size_t table = b.find(std::string("\0\0", 2), last_name);
  require(table != std::string::npos, "no end of the headers");
  table += 2;
  const std::uint64_t far = 1ull << 40;
  b.replace(table, 8, bytes_of(far));
  put(dir / "exr_offset_far.exr", b);
  put(dir / "text.exr", "this is not an image\n");
  put(dir / "empty.exr", "");

  // A plain image: an EXR of no triview kind.
  OIIO::ImageSpec rgba(4, 4, 4, OIIO::TypeDesc::FLOAT);
  Parts photo = {Part{rgba, std::vector<float>(64, 0.5f)}};
  write_parts(dir / "plain.exr", photo);
}

void write_true_impostor_files(const fs::path& dir) {
  const fs::path ok = dir / "ok_true_impostor.exr";
  write_true_impostor(ok, four_texel_true_impostor("catalog"));
  auto head = [](Parts& p) -> OIIO::ImageSpec& { return p[0].spec; };
  variant(ok, dir / "true_version_2.exr",
          [&](Parts& p) { head(p).attribute("triview:true_impostor_version", 2); });
  variant(ok, dir / "true_layers_6.exr", [&](Parts& p) { head(p).attribute("triview:layers", 6); });
  variant(ok, dir / "true_layers_128.exr", [&](Parts& p) { head(p).attribute("triview:layers", 128); });
  variant(ok, dir / "true_outside_box.exr", [](Parts& p) { p[0].at(1, 1, "layers0.G") = 5.0f; });
  variant(ok, dir / "true_interval_reversed.exr", [](Parts& p) {
    p[0].at(1, 1, "layers0.R") = 0.75f;
    p[0].at(1, 1, "layers0.G") = 0.25f;
  });
  variant(ok, dir / "true_layer_nan.exr",
          [](Parts& p) { p[0].at(2, 2, "layers0.R") = std::numeric_limits<float>::quiet_NaN(); });
  variant(ok, dir / "true_albedo_inf.exr",
          [](Parts& p) { p[0].at(0, 3, "albedo1.G") = std::numeric_limits<float>::infinity(); });
  variant(ok, dir / "true_channel_missing.exr", [](Parts& p) {
    for (std::string& name : p[0].spec.channelnames)
      if (name == "normal2.Z") name = "normal2.W";
  });
  variant(ok, dir / "true_h_half.exr", [&](Parts& p) { head(p).attribute("triview:h", 0.125f); });
  variant(ok, dir / "true_box_nan.exr", [&](Parts& p) {
    const float min[3] = {0, std::numeric_limits<float>::quiet_NaN(), 0};
    head(p).attribute("triview:box_min", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::VEC3), min);
  });
}

void write_atlas_files(const fs::path& dir, const fs::path& png_dir) {
  AtlasParameters p;
  p.slices = 3, p.stacks = 2, p.frames = 2, p.cell = 4;
  const SkinnedModel walker = walker_model();
  const BillboardAtlas atlas =
      bake_billboard_atlas(pose_cycle(walker, p.frames, 1.8f), p, walker.duration, "catalog walker");
  const fs::path ok = dir / "ok_atlas.exr";
  write_billboard_atlas(ok, atlas);
  auto head = [](Parts& parts) -> OIIO::ImageSpec& { return parts[0].spec; };
  variant(ok, dir / "atlas_version_2.exr", [&](Parts& q) { head(q).attribute("triview:atlas_version", 2); });
  variant(ok, dir / "atlas_slices_0.exr", [&](Parts& q) { head(q).attribute("triview:slices", 0); });
  variant(ok, dir / "atlas_stacks_300.exr", [&](Parts& q) { head(q).attribute("triview:stacks", 300); });
  variant(ok, dir / "atlas_cell_2.exr", [&](Parts& q) { head(q).attribute("triview:cell", 2); });
  variant(ok, dir / "atlas_texels_huge.exr", [&](Parts& q) {
    head(q).attribute("triview:slices", 256);
    head(q).attribute("triview:stacks", 256);
    head(q).attribute("triview:frames", 1024);
    head(q).attribute("triview:cell", 1024);
  });
  variant(ok, dir / "atlas_half_width_negative.exr",
          [&](Parts& q) { head(q).attribute("triview:half_width", -0.5f); });
  variant(ok, dir / "atlas_height_nan.exr", [&](Parts& q) {
    head(q).attribute("triview:model_height", std::numeric_limits<float>::quiet_NaN());
  });
  variant(ok, dir / "atlas_cycle_negative.exr",
          [&](Parts& q) { head(q).attribute("triview:cycle_seconds", -1.0f); });
  variant(ok, dir / "atlas_stack_v_short.exr", [&](Parts& q) {
    const float rows[2] = {0, 1};
    head(q).attribute("triview:stack_v", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 2), rows);
  });
  variant(ok, dir / "atlas_stack_v_empty.exr", [&](Parts& q) {
    const float rows[4] = {0, 1, 1, 1};
    head(q).attribute("triview:stack_v", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 4), rows);
  });
  variant(ok, dir / "atlas_size.exr", [&](Parts& q) { head(q).attribute("triview:slices", 4); });
  variant(ok, dir / "atlas_texel_nan.exr",
          [](Parts& q) { q[0].at(3, 5, "N.Y") = std::numeric_limits<float>::quiet_NaN(); });
  variant(ok, dir / "atlas_alpha_2.exr", [](Parts& q) { q[0].at(0, 0, "A") = 2.0f; });
  variant(ok, dir / "atlas_channel_missing.exr", [](Parts& q) {
    for (std::string& name : q[0].spec.channelnames)
      if (name == "N.Z") name = "Z";
  });

  // PNG: the valid atlas, and copies with its metadata on other pixels.
  const fs::path ok_png = png_dir / "ok_atlas.png";
  fs::create_directories(png_dir);
  write_billboard_atlas(ok_png, atlas);
  auto in = OIIO::ImageInput::open(ok_png.string());
  require(bool(in), "cannot read back the PNG atlas");
  const OIIO::ImageSpec spec = in->spec();
  std::vector<std::uint16_t> pixels(spec.image_pixels() * 4);
  require(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT16, pixels.data()), "PNG atlas: " + in->geterror());
  in.reset();
  auto write_png = [&](const fs::path& path, OIIO::ImageSpec s, const std::vector<std::uint16_t>& data) {
    auto out = OIIO::ImageOutput::create("png");
    s.set_format(OIIO::TypeDesc::UINT16);
    require(out && out->open(path.string(), s) && out->write_image(OIIO::TypeDesc::UINT16, data.data()) &&
                out->close(),
            "cannot write " + path.string());
  };
  OIIO::ImageSpec three = spec;
  three.nchannels = 3;
  three.channelnames = {"R", "G", "B"};
  three.alpha_channel = -1;
  std::vector<std::uint16_t> rgb;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if (i % 4 != 3) rgb.push_back(pixels[i]);
  write_png(png_dir / "atlas_3_channels.png", three, rgb);
  OIIO::ImageSpec narrow = spec;
  narrow.attribute("triview:slices", "2");
  write_png(png_dir / "atlas_size.png", narrow, pixels);
  OIIO::ImageSpec version = spec;
  version.attribute("triview:atlas_version", "7");
  write_png(png_dir / "atlas_version_7.png", version, pixels);
  OIIO::ImageSpec rows = spec;
  rows.attribute("triview:stack_v", "0 1 1");
  write_png(png_dir / "atlas_stack_v_odd.png", rows, pixels);
  const std::string png = get(ok_png);
  put(png_dir / "atlas_truncated.png", png.substr(0, png.size() / 2));
}

// ---- PNG chunks by hand -------------------------------------------------------------------------

std::string be32(std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }

std::string chunk(const std::string& type, const std::string& data) {
  return be32(std::uint32_t(data.size())) + type + data + be32(png_crc32(type + data));
}

const std::string kPngSignature = "\x89PNG\r\n\x1a\n";

void write_png_files(const fs::path& dir) {
  // A 65535 x 65535 RGBA header over a few bytes of data.
  const std::string ihdr = be32(65535) + be32(65535) + std::string{8, 6, 0, 0, 0};
  put(dir / "huge_ihdr.png",
      kPngSignature + chunk("IHDR", ihdr) + chunk("IDAT", std::string(16, '\0')) + chunk("IEND", ""));
  // A text chunk that claims 2 GiB.
  const std::string small = be32(4) + be32(4) + std::string{8, 6, 0, 0, 0};
  put(dir / "chunk_past_end.png", kPngSignature + chunk("IHDR", small) + be32(0x7fffff00u) + "tEXt" +
                                      "triview:atlas_version" + std::string(1, '\0'));
  // A header whose checksum is wrong.
  std::string bad = kPngSignature + chunk("IHDR", small) + chunk("IEND", "");
  bad[8 + 8 + 13] ^= 0x55;
  put(dir / "crc_bad.png", bad);
  put(dir / "signature_only.png", kPngSignature);
  put(dir / "text.png", "not a picture\n");
  // A small plain picture: a texture, and a PNG of no triview kind.
  auto out = OIIO::ImageOutput::create("png");
  OIIO::ImageSpec spec(4, 4, 4, OIIO::TypeDesc::UINT8);
  const std::vector<std::uint8_t> texels(64, 200);
  require(out && out->open((dir / "small.png").string(), spec) &&
              out->write_image(OIIO::TypeDesc::UINT8, texels.data()) && out->close(),
          "cannot write small.png");
}

// ---- meshes ---------------------------------------------------------------------------------------

std::string triangle_gltf(const std::string& buffer_uri_override = "") {
  GltfBuilder b;
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  b.add(positions, kFloat, "VEC3", 3);
  std::string json =
      b.json(R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}])");
  if (!buffer_uri_override.empty()) {
    const std::size_t at = json.find(R"("uri": ")");
    const std::size_t end = json.find('"', at + 8);
    json.replace(at, end + 1 - at, buffer_uri_override);
  }
  return json;
}

void write_glb_files(const fs::path& dir) {
  const std::string ok = glb_file(triangle_gltf());
  put(dir / "ok.glb", ok);
  std::string b = ok;
  b[3] = 'X';
  put(dir / "bad_magic.glb", b);
  b = ok;
  b[4] = 1;
  put(dir / "version_1.glb", b);
  b = ok;
  patch_u32(b, 8, std::uint32_t(ok.size() + 4096));
  put(dir / "length_past_end.glb", b);
  b = ok;
  patch_u32(b, 8, 12);
  put(dir / "length_short.glb", b);
  b = ok;
  patch_u32(b, 12, 0x7ffffff0u);
  put(dir / "json_past_end.glb", b);
  b = ok;
  b.replace(16, 4, std::string("BIN\0", 4));
  put(dir / "chunk_not_json.glb", b);
  b = ok;
  b.replace(20, 8, "!@#$%^&*");
  put(dir / "json_garbage.glb", b);
  put(dir / "truncated.glb", ok.substr(0, 15));
  put(dir / "header_only.glb", ok.substr(0, 12));
  put(dir / "empty.glb", "");
  // A buffer without a uri is the BIN chunk, which this file lacks; one that says it is longer
  // than the chunk.
  put(dir / "bin_missing.glb", glb_file(triangle_gltf(R"("x": 0)")));
  std::string json = triangle_gltf(R"("x": 0)");
  put(dir / "bin_short.glb", glb_file(json, std::string(8, '\0')));
  const std::string deep = std::string(20000, '[') + std::string(20000, ']');
  put(dir / "nested.glb", glb_file(R"({"asset": {"version": "2.0"}, "extras": )" + deep + "}"));
}

// Skinned, animated tetrahedra (tests/gltf_support.hpp), each with one fault in its skin or
// its animation: what `bake --billboard` and `crowd.model` read.
void write_skinned_files(const fs::path& dir) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  auto animated = [](std::vector<float> times, std::vector<float> translations, const std::string& channel,
                     const std::string& sampler) {
    GltfBuilder b;
    b.add(times, kFloat, "SCALAR", 1);
    b.add(translations, kFloat, "VEC3", 3);
    return skinned_tetrahedron(
        "", "", R"(, "animations": [{"channels": [)" + channel + R"(], "samplers": [)" + sampler + "]}]", b);
  };
  const std::string channel = R"({"sampler": 0, "target": {"node": 0, "path": "translation"}})";
  const std::string sampler = R"({"input": 0, "output": 1})";
  put(dir / "ok.gltf", animated({0, 1}, {0, 0, 0, 1, 0, 0}, channel, sampler));
  put(dir / "time_inf.gltf", animated({0, inf}, {0, 0, 0, 1, 0, 0}, channel, sampler));
  put(dir / "times_backwards.gltf", animated({1, 0}, {0, 0, 0, 1, 0, 0}, channel, sampler));
  put(dir / "key_huge.gltf", animated({0, 1}, {0, 0, 0, 3e38f, 0, 0}, channel, sampler));
  put(dir / "key_nan.gltf", animated({0, 1}, {0, nan, 0, 1, 0, 0}, channel, sampler));
  put(dir / "channel_sampler_missing.gltf",
      animated({0, 1}, {0, 0, 0, 1, 0, 0}, R"({"sampler": 4, "target": {"node": 0, "path": "translation"}})",
               sampler));
  put(dir / "channel_node_missing.gltf",
      animated({0, 1}, {0, 0, 0, 1, 0, 0}, R"({"sampler": 0, "target": {"node": 9, "path": "translation"}})",
               sampler));
  put(dir / "keys_fewer_than_times.gltf", animated({0, 0.5f, 1}, {0, 0, 0, 1, 0, 0}, channel, sampler));
  put(dir / "sampler_output_missing.gltf",
      animated({0, 1}, {0, 0, 0, 1, 0, 0}, channel, R"({"input": 0, "output": 7})"));
  put(dir / "joint_cycle.gltf",
      skinned_tetrahedron(R"([{"children": [2]}, {"mesh": 0, "skin": 0}, {"children": [0]}])",
                          R"([{"joints": [0, 2]}])"));
  put(dir / "joint_missing.gltf", skinned_tetrahedron("", R"([{"joints": [6]}])"));
  put(dir / "no_joints.gltf", skinned_tetrahedron("", R"([{"joints": []}])"));
  put(dir / "skin_missing.gltf", skinned_tetrahedron(R"([{"name": "joint"}, {"mesh": 0, "skin": 3}])"));
  put(dir / "node_far.gltf",
      skinned_tetrahedron(R"([{"translation": [3e38, 0, 0]}, {"mesh": 0, "skin": 0}])"));
  GltfBuilder b;
  std::vector<float> matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  matrix[12] = nan;
  b.add(matrix, kFloat, "MAT4", 16);
  put(dir / "bind_nan.gltf",
      skinned_tetrahedron("", R"([{"joints": [0], "inverseBindMatrices": 0}])", "", b));
  GltfBuilder two;
  two.add(std::vector<float>(16, 0.0f), kFloat, "MAT4", 16);
  put(dir / "bind_fewer_than_joints.gltf",
      skinned_tetrahedron(R"([{"name": "a"}, {"name": "b"}, {"mesh": 0, "skin": 0}])",
                          R"([{"joints": [0, 1], "inverseBindMatrices": 0}])", "", two));
}

std::string ply_header(const char* format, const std::string& vertices, int faces) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

void write_ply_files(const fs::path& dir) {
  const float vertices[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::string body = std::string(reinterpret_cast<const char*>(vertices), sizeof vertices);
  auto face = [](std::int32_t a, std::int32_t b, std::int32_t c, std::uint8_t n = 3) {
    const std::int32_t f[3] = {a, b, c};
    return std::string(1, char(n)) + std::string(reinterpret_cast<const char*>(f), sizeof f);
  };
  put(dir / "binary_ok.ply", ply_header("binary_little_endian", "3", 1) + body + face(0, 1, 2));
  put(dir / "binary_truncated.ply", ply_header("binary_little_endian", "3", 1) + body.substr(0, 20));
  put(dir / "binary_count_huge.ply",
      ply_header("binary_little_endian", "1099511627776", 1) + body + face(0, 1, 2));
  put(dir / "binary_face_past_last.ply", ply_header("binary_little_endian", "3", 1) + body + face(0, 1, 99));
  put(dir / "binary_face_255.ply", ply_header("binary_little_endian", "3", 1) + body + face(0, 1, 2, 255));
  put(dir / "binary_nan.ply", ply_header("binary_little_endian", "3", 1) +
                                  bytes_of(std::numeric_limits<float>::quiet_NaN()) + body.substr(4) +
                                  face(0, 1, 2));
  // A NUL inside a property name (found by fuzzing: the header read two ways).
  put(dir / "header_nul.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar \t" +
          std::string(1, '\0') + "red\nend_header\n");
  put(dir / "big_endian_truncated.ply", ply_header("binary_big_endian", "3", 1) + body.substr(0, 30));
  put(dir / "binary_extra.ply",
      ply_header("binary_little_endian", "3", 1) + body + face(0, 1, 2) + "trailing");
}

}  // namespace

void write_catalog_files(const fs::path& dir) {
  for (const char* sub : {"exr", "png", "glb", "ply", "obj"}) fs::create_directories(dir / sub);
  write_impostor_files(dir / "exr");
  write_true_impostor_files(dir / "exr");
  write_atlas_files(dir / "exr", dir / "png");
  write_png_files(dir / "png");
  write_glb_files(dir / "glb");
  write_ply_files(dir / "ply");
  write_skinned_files(dir / "skinned");
  // An OBJ of bytes that are no text.
  std::string noise;
  for (int i = 0; i < 4096; ++i) noise += char((i * 2654435761u) >> 24);
  put(dir / "obj/binary.obj", noise);
  // What is not a regular file: devices, a FIFO, directories named like inputs.
  fs::create_directories(dir / "dev");
  for (const char* name :
       {"zero.obj", "zero.ply", "zero.gltf", "zero.glb", "zero.exr", "zero.png", "zero.json", "zero.bin"})
    fs::create_symlink("/dev/zero", dir / "dev" / name);
  require(::mkfifo((dir / "dev/fifo.json").c_str(), 0600) == 0, "mkfifo");
  require(::mkfifo((dir / "dev/fifo.obj").c_str(), 0600) == 0, "mkfifo");
  for (const char* name : {"dir.obj", "dir.exr", "dir.json", "dir.glb", "dir.png"})
    fs::create_directories(dir / "dirs" / name);
  put(dir / "plainfile", "a file where a directory is expected\n");
  fs::create_directories(dir / "empty-icd");
  fs::create_directories(dir / "empty-kernels");
}

}  // namespace triview::test
