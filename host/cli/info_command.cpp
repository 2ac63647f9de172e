// `triview info`: what an impostor file (3-view or True Impostors) or a billboard atlas holds.
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <iostream>
#include <vector>

#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/true_impostor_file.hpp"
#include "host/cli/cli.hpp"
#include "host/core/errors.hpp"
#include "host/core/image_header.hpp"
#include "host/core/strprintf.hpp"
#include "host/core/units.hpp"

namespace triview {
namespace {

// The lines `info` prints for both kinds of impostor.
void print_source_and_box(std::ostream& out, const std::string& source, std::uint64_t triangles,
                          const Bounds& box, bool cube, float h, int resolution) {
  out << strprintf("  source      %s (%llu triangles)\n", source.c_str(),
                   static_cast<unsigned long long>(triangles));
  out << strprintf("  box         (%g, %g, %g) to (%g, %g, %g)%s\n", box.min.x, box.min.y, box.min.z,
                   box.max.x, box.max.y, box.max.z, cube ? " (cube)" : "");
  out << strprintf("  texel h     %g (resolution %d along the longest side)\n", h, resolution);
}

int run_true_impostor_info(const std::filesystem::path& file, std::ostream& out) {
  const TrueImpostor impostor = read_true_impostor(file);
  const int layers = impostor.parameters.layers;
  std::size_t covered = 0, full = 0;
  std::vector<std::size_t> used(layers / 2, 0);
  for (std::size_t t = 0; t < impostor.texels(); ++t) {
    int intervals = 0;
    for (int l = 0; l < layers; l += 2)
      intervals += impostor.depth[t * layers + l] <= impostor.depth[t * layers + l + 1];
    covered += intervals > 0;
    full += intervals == layers / 2;
    for (int k = 0; k < intervals; ++k) ++used[k];
  }
  out << strprintf("%s: True Impostors layers, format version %d\n", file.c_str(), impostor.version);
  print_source_and_box(out, impostor.source, impostor.source_triangles, impostor.box,
                       impostor.parameters.cube, impostor.h, impostor.parameters.resolution);
  out << strprintf("  layers      %d along z over %dx%d texels, silhouette %.1f%%\n", layers, impostor.width,
                   impostor.height, 100.0 * covered / double(impostor.texels()));
  out << strprintf("  intervals   texels with at least k:");
  for (int k = 0; k < layers / 2; ++k) out << " " << used[k];
  out << strprintf(
      "\n  saturated   %zu texels use every layer (deeper surfaces merged into the last interval)\n", full);
  out << strprintf("  memory      %s as float32\n", mebibytes(impostor.memory_bytes()).c_str());
  return kExitOk;
}

int run_impostor_info(const std::filesystem::path& file, std::ostream& out) {
  if (is_true_impostor_file(file)) return run_true_impostor_info(file, out);
  const Impostor impostor = read_impostor(file);
  out << strprintf("%s: 3-view impostor, format version %d\n", file.c_str(), impostor.version);
  print_source_and_box(out, impostor.source, impostor.source_triangles, impostor.box,
                       impostor.parameters.cube, impostor.h, impostor.parameters.resolution);
  out << strprintf("  radius      %g texels, epsilon %g texels\n", impostor.parameters.radius,
                   impostor.parameters.epsilon);
  out << "  occlusion   " << (impostor.has_occlusion() ? "baked (front.occlusion, back.occlusion)" : "none")
      << "\n";
  for (int v = 0; v < 3; ++v) {
    const ImpostorView& view = impostor.views[v];
    std::size_t covered = 0;
    for (std::size_t t = 0; t < view.texels(); ++t) covered += view.covered(t);
    out << strprintf("  view %s      %dx%d texels, silhouette %.1f%%\n", kViewNames[v], view.width,
                     view.height, 100.0 * covered / double(view.texels()));
  }
  out << strprintf("  memory      %s as float32\n", mebibytes(impostor.memory_bytes()).c_str());
  return kExitOk;
}

// The file's structure is checked before any image library reads it (a damaged PNG would
// otherwise reach libpng, which reports on stderr itself).
bool is_billboard_atlas(const std::filesystem::path& file) {
  const ImageFormat format = check_image_file(file);
  if (format == ImageFormat::other) return false;
  auto in = open_image(file, format);
  return in && in->spec().get_int_attribute("triview:atlas_version", -1) != -1;
}

int run_atlas_info(const std::filesystem::path& file, std::ostream& out) {
  const BillboardAtlas atlas = read_billboard_atlas(file);
  const AtlasParameters& p = atlas.parameters;
  std::size_t covered = 0;
  for (const glm::vec4& c : atlas.color) covered += c.a >= 0.5f;
  out << strprintf("%s: billboard atlas, format version %d\n", file.c_str(), atlas.version);
  out << strprintf("  source      %s\n", atlas.source.c_str());
  out << strprintf("  views       %d slices x %d stacks (%s), %d frames over %.3g s\n", p.slices, p.stacks,
                   p.hemisphere ? "upper hemisphere" : "full sphere", p.frames, atlas.cycle_seconds);
  out << strprintf("  cells       %d texels, atlas %dx%d, coverage %.1f%%\n", p.cell, atlas.width(),
                   atlas.height(), 100.0 * double(covered) / double(atlas.color.size()));
  out << strprintf("  model       %.3g tall, half width %.3g\n", atlas.model_height, atlas.half_width);
  out << strprintf("  memory      %s as float32\n", mebibytes(atlas.memory_bytes()).c_str());
  return kExitOk;
}

}  // namespace

void add_info_command(CLI::App& app, CliContext& context) {
  CLI::App* info = app.add_subcommand("info",
                                      "Describe an impostor file (3-view or True Impostors) or a billboard "
                                      "atlas: metadata, coverage, memory");
  auto file = std::make_shared<std::string>();
  info->add_option("file", *file, "Impostor or atlas file (.exr, .png)")->required();
  info->callback([&context, file] {
    if (is_billboard_atlas(*file)) {
      context.exit_code = run_atlas_info(*file, std::cout);
      return;
    }
    // Impostors are OpenEXR only; a PNG or anything else that is no atlas is said so here.
    if (check_image_file(*file) != ImageFormat::openexr)
      throw InputError(*file +
                       ": neither a triview impostor (OpenEXR) nor a billboard atlas (OpenEXR or PNG)");
    context.exit_code = run_impostor_info(*file, std::cout);
  });
}

}  // namespace triview
