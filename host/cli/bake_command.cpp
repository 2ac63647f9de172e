// `triview bake`: a mesh into a 3-view impostor, the True Impostors baseline, or (with
// --billboard) an animated billboard atlas for crowds, which needs no OpenCL.
#include <unistd.h>

#include <chrono>
#include <iostream>

#include "bake/bake.hpp"
#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/procedural.hpp"
#include "bake/mesh/skinned_model.hpp"
#include "bake/true_impostor_file.hpp"
#include "host/cli/cli.hpp"
#include "host/core/errors.hpp"
#include "host/core/file_extension.hpp"
#include "host/core/strprintf.hpp"
#include "host/core/units.hpp"

namespace triview {
namespace {

struct BakeCommand {
  std::string input;  // a mesh file, or builtin:NAME for a procedural mesh
  std::filesystem::path output;
  BakeParameters parameters;
  bool true_impostor = false;  // the True Impostors baseline instead of a 3-view impostor
  int layers = 16;             // its depth layers
};

struct BillboardBakeCommand {
  std::string input;  // .gltf/.glb (skinned and animated, or not), any mesh, or builtin:walker
  std::filesystem::path output;
  AtlasParameters parameters;
  float height = 1.8f;    // the model is scaled to this height, as a crowd does
  std::string animation;  // the model's animation: a name or index; empty: the first
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_true_impostor_bake(ClContext& cl, const BakeCommand& command, std::ostream& out) {
  TrueImpostorParameters parameters;
  parameters.resolution = command.parameters.resolution;
  parameters.cube = command.parameters.cube;
  parameters.layers = command.layers;
  check_true_impostor_parameters(parameters);
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = load_mesh_or_builtin(command.input);
  const double load_s = seconds_since(start);
  const TrueImpostor impostor = bake_true_impostor(mesh, parameters, cl.info());
  const double bake_s = seconds_since(start) - load_s;
  write_true_impostor(command.output, impostor);
  out << strprintf(
      "baked %s (%zu triangles) into %s: True Impostors, %d layers of %dx%d texels of %.4g, load %.2f s, "
      "bake %.2f s\n",
      mesh.source.c_str(), mesh.triangle_count(), command.output.c_str(), parameters.layers, impostor.width,
      impostor.height, impostor.h, load_s, bake_s);
  return kExitOk;
}

int run_bake(CliContext& context, const BakeCommand& command, std::ostream& out) {
  if (command.output.extension() != ".exr")
    throw InputError(command.output.string() + ": the impostor file must end in .exr");
  // Cheap checks first, before a large mesh is read.
  check_bake_parameters(command.parameters);
  ClContext& cl = context.cl();
  if (command.true_impostor) return run_true_impostor_bake(cl, command, out);

  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = load_mesh_or_builtin(command.input);
  const double load_s = seconds_since(start);

  const bool show_progress = ::isatty(STDERR_FILENO);
  const Impostor impostor =
      bake_impostor(cl, mesh, command.parameters, [&](const std::string& stage, double done) {
        if (show_progress) std::cerr << strprintf("\r[%3d%%] %-40s", int(done * 100), stage.c_str());
      });
  if (show_progress) std::cerr << strprintf("\r%-48s\r", "");
  const double bake_s = seconds_since(start) - load_s;
  write_impostor(command.output, impostor);
  out << strprintf(
      "baked %s (%zu triangles) into %s: %dx%d, %dx%d, %dx%d texels of %.4g, load %.2f s, bake %.2f s\n",
      mesh.source.c_str(), mesh.triangle_count(), command.output.c_str(), impostor.views[0].width,
      impostor.views[0].height, impostor.views[1].width, impostor.views[1].height, impostor.views[2].width,
      impostor.views[2].height, impostor.h, load_s, bake_s);
  return kExitOk;
}

int run_bake_billboard(const BillboardBakeCommand& command, std::ostream& out) {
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
  out << strprintf(
      "baked %s (%zu triangles, %zu joints, %s) into %s: %dx%d views x %d frames of %d texels, %dx%d, "
      "%s as float32, %.2f s\n",
      model.mesh.source.c_str(), model.mesh.triangle_count(), model.joint_nodes.size(),
      model.animated() ? "animated" : "static", command.output.c_str(), p.slices, p.stacks, p.frames, p.cell,
      atlas.width(), atlas.height(), mebibytes(atlas.memory_bytes()).c_str(), seconds);
  return kExitOk;
}

}  // namespace

void add_bake_command(CLI::App& app, CliContext& context) {
  CLI::App* bake = app.add_subcommand(
      "bake", "Bake a mesh (.gltf .glb .obj .ply, or builtin:NAME) into a 3-view impostor");
  auto command = std::make_shared<BakeCommand>();
  auto billboard_command = std::make_shared<BillboardBakeCommand>();
  auto billboard = std::make_shared<bool>(false);
  bake->add_option("input", command->input,
                   "Mesh file, or builtin:NAME (sphere, torus, interlocked_tori, "
                   "truncated_sphere, thin_plate, aircraft, tree; --billboard also walker)")
      ->required();
  bake->add_option("-o,--output", command->output, "Impostor file to write (.exr; an atlas also .png)")
      ->required();
  bake->add_option("--res", command->parameters.resolution, "Texels along the box's longest side")
      ->capture_default_str();
  bake->add_option("--radius", command->parameters.radius, "Cylinder radius r in texels")
      ->capture_default_str();
  bake->add_option("--epsilon", command->parameters.epsilon, "Bias of the interval tests, in texels")
      ->capture_default_str();
  bake->add_flag("--cube", command->parameters.cube, "Bake in the paper's cube instead of the tight box");
  bake->add_flag("--occlusion", command->parameters.occlusion,
                 "Bake ambient occlusion with the attributes (for effects.occlusion; 32 rays a texel)");
  bake->add_flag("--true-impostor", command->true_impostor,
                 "Bake the True Impostors baseline instead: depth-peeled layers along z");
  bake->add_option("--layers", command->layers, "Depth layers of --true-impostor, a multiple of 4")
      ->capture_default_str();
  AtlasParameters& atlas = billboard_command->parameters;
  bake->add_flag("--billboard", *billboard,
                 "Bake an animated billboard atlas (crowds) instead: the posed model from slices x stacks "
                 "directions for each frame");
  bake->add_option("--slices", atlas.slices, "--billboard: views around the vertical")->capture_default_str();
  bake->add_option("--stacks", atlas.stacks, "--billboard: views of elevation")->capture_default_str();
  bake->add_option("--frames", atlas.frames, "--billboard: frames over the animation cycle")
      ->capture_default_str();
  bake->add_option("--cell", atlas.cell, "--billboard: texels per view side")->capture_default_str();
  bake->add_flag("--hemisphere", atlas.hemisphere, "--billboard: stacks over the upper hemisphere only");
  bake->add_option("--height", billboard_command->height, "--billboard: the model is scaled to this height")
      ->capture_default_str();
  bake->add_option("--animation", billboard_command->animation,
                   "--billboard: the glTF animation to bake, by name or index (default: the first)");
  bake->callback([&context, command, billboard_command, billboard] {
    if (command->parameters.occlusion && (*billboard || command->true_impostor))
      throw InputError(std::string("--occlusion: bakes with a 3-view impostor, not with ") +
                       (*billboard ? "--billboard" : "--true-impostor"));
    if (*billboard) {
      billboard_command->input = command->input;
      billboard_command->output = command->output;
      context.exit_code = run_bake_billboard(*billboard_command, std::cout);
    } else {
      context.exit_code = run_bake(context, *command, std::cout);
    }
  });
}

}  // namespace triview
