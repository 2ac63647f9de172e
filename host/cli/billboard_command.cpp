#include "host/cli/billboard_command.hpp"

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cstdio>

#include "bake/mesh/skinned_model.hpp"
#include "host/core/errors.hpp"
#include "host/core/file_extension.hpp"
#include "host/core/units.hpp"

namespace triview {

int run_bake_billboard(const BillboardBakeCommand& command) {
  const std::string extension = lower_extension(command.output);
  if (extension != ".exr" && extension != ".png")
    throw InputError(command.output.string() + ": the atlas file must end in .exr or .png");
  check_atlas_parameters(command.parameters);
  if (!(command.height > 0)) throw InputError("--height: must be positive");
  const auto start = std::chrono::steady_clock::now();
  const SkinnedModel model = load_skinned_model(command.input, command.animation, "--animation");
  AtlasParameters p = command.parameters;
  if (!model.animated()) p.frames = 1;  // nothing moves: one frame says it all
  const std::vector<Mesh> poses = pose_cycle(model, p.frames, command.height);
  const BillboardAtlas atlas =
      bake_billboard_atlas(poses, p, model.animated() ? model.duration : 0.0f, model.mesh.source);
  write_billboard_atlas(command.output, atlas);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "baked %s (%zu triangles, %zu joints, %s) into %s: %dx%d views x %d frames of %d texels, %dx%d, "
      "%s as float32, %.2f s\n",
      model.mesh.source.c_str(), model.mesh.triangle_count(), model.joint_nodes.size(),
      model.animated() ? "animated" : "static", command.output.c_str(), p.slices, p.stacks, p.frames, p.cell,
      atlas.width(), atlas.height(), mebibytes(atlas.memory_bytes()).c_str(), seconds);
  return kExitOk;
}

bool is_billboard_atlas(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) return false;
  auto in = OIIO::ImageInput::open(file.string());
  return in && in->spec().get_int_attribute("triview:atlas_version", -1) != -1;
}

int run_atlas_info(const std::filesystem::path& file) {
  const BillboardAtlas atlas = read_billboard_atlas(file);
  const AtlasParameters& p = atlas.parameters;
  std::size_t covered = 0;
  for (const glm::vec4& c : atlas.color) covered += c.a >= 0.5f;
  std::printf("%s: billboard atlas, format version %d\n", file.c_str(), atlas.version);
  std::printf("  source      %s\n", atlas.source.c_str());
  std::printf("  views       %d slices x %d stacks (%s), %d frames over %.3g s\n", p.slices, p.stacks,
              p.hemisphere ? "upper hemisphere" : "full sphere", p.frames, atlas.cycle_seconds);
  std::printf("  cells       %d texels, atlas %dx%d, coverage %.1f%%\n", p.cell, atlas.width(),
              atlas.height(), 100.0 * double(covered) / double(atlas.color.size()));
  std::printf("  model       %.3g tall, half width %.3g\n", atlas.model_height, atlas.half_width);
  std::printf("  memory      %s as float32\n", mebibytes(atlas.memory_bytes()).c_str());
  return kExitOk;
}

}  // namespace triview
