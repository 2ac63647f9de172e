#include "bake/billboard_command.hpp"

#include <chrono>
#include <cstdio>

#include "bake/skinned_model.hpp"
#include "host/errors.hpp"
#include "host/units.hpp"

namespace triview {

int run_bake_billboard(const BillboardBakeCommand& command) {
  if (command.output.extension() != ".exr")
    throw InputError(command.output.string() + ": the atlas file must end in .exr");
  check_atlas_parameters(command.parameters);
  if (!(command.height > 0)) throw InputError("--height: must be positive");
  const auto start = std::chrono::steady_clock::now();
  const SkinnedModel model = load_skinned_model(command.input);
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

}  // namespace triview
