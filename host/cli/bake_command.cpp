#include "host/cli/bake_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/procedural.hpp"
#include "bake/true_impostor_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"

namespace triview {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The lines `info` prints for both kinds of impostor.
void print_source_and_box(const std::string& source, std::uint64_t triangles, const Bounds& box, bool cube,
                          float h, int resolution) {
  std::printf("  source      %s (%llu triangles)\n", source.c_str(),
              static_cast<unsigned long long>(triangles));
  std::printf("  box         (%g, %g, %g) to (%g, %g, %g)%s\n", box.min.x, box.min.y, box.min.z, box.max.x,
              box.max.y, box.max.z, cube ? " (cube)" : "");
  std::printf("  texel h     %g (resolution %d along the longest side)\n", h, resolution);
}

int run_true_impostor_bake(ClContext& cl, const BakeCommand& command) {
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
  std::printf(
      "baked %s (%zu triangles) into %s: True Impostors, %d layers of %dx%d texels of %.4g, load %.2f s, "
      "bake %.2f s\n",
      mesh.source.c_str(), mesh.triangle_count(), command.output.c_str(), parameters.layers, impostor.width,
      impostor.height, impostor.h, load_s, bake_s);
  return kExitOk;
}

int run_true_impostor_info(const std::filesystem::path& file) {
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
  std::printf("%s: True Impostors layers, format version %d\n", file.c_str(), impostor.version);
  print_source_and_box(impostor.source, impostor.source_triangles, impostor.box, impostor.parameters.cube,
                       impostor.h, impostor.parameters.resolution);
  std::printf("  layers      %d along z over %dx%d texels, silhouette %.1f%%\n", layers, impostor.width,
              impostor.height, 100.0 * covered / double(impostor.texels()));
  std::printf("  intervals   texels with at least k:");
  for (int k = 0; k < layers / 2; ++k) std::printf(" %zu", used[k]);
  std::printf("\n  saturated   %zu texels use every layer (deeper surfaces merged into the last interval)\n",
              full);
  std::printf("  memory      %s as float32\n", mebibytes(impostor.memory_bytes()).c_str());
  return kExitOk;
}

}  // namespace

int run_bake(ClContext& cl, const BakeCommand& command) {
  if (command.output.extension() != ".exr")
    throw InputError(command.output.string() + ": the impostor file must end in .exr");
  // Cheap checks first, before a large mesh is read.
  check_bake_parameters(command.parameters);
  if (command.true_impostor) return run_true_impostor_bake(cl, command);

  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = load_mesh_or_builtin(command.input);
  const double load_s = seconds_since(start);

  const bool show_progress = ::isatty(STDERR_FILENO);
  const Impostor impostor =
      bake_impostor(cl, mesh, command.parameters, [&](const std::string& stage, double done) {
        if (show_progress) std::fprintf(stderr, "\r[%3d%%] %-40s", int(done * 100), stage.c_str());
      });
  if (show_progress) std::fprintf(stderr, "\r%-48s\r", "");
  const double bake_s = seconds_since(start) - load_s;
  write_impostor(command.output, impostor);
  std::printf(
      "baked %s (%zu triangles) into %s: %dx%d, %dx%d, %dx%d texels of %.4g, load %.2f s, bake %.2f s\n",
      mesh.source.c_str(), mesh.triangle_count(), command.output.c_str(), impostor.views[0].width,
      impostor.views[0].height, impostor.views[1].width, impostor.views[1].height, impostor.views[2].width,
      impostor.views[2].height, impostor.h, load_s, bake_s);
  return kExitOk;
}

int run_info(const std::filesystem::path& file) {
  if (is_true_impostor_file(file)) return run_true_impostor_info(file);
  const Impostor impostor = read_impostor(file);
  std::printf("%s: 3-view impostor, format version %d\n", file.c_str(), impostor.version);
  print_source_and_box(impostor.source, impostor.source_triangles, impostor.box, impostor.parameters.cube,
                       impostor.h, impostor.parameters.resolution);
  std::printf("  radius      %g texels, epsilon %g texels\n", impostor.parameters.radius,
              impostor.parameters.epsilon);
  for (int v = 0; v < 3; ++v) {
    const ImpostorView& view = impostor.views[v];
    std::size_t covered = 0;
    for (std::size_t t = 0; t < view.texels(); ++t) covered += view.covered(t);
    std::printf("  view %s      %dx%d texels, silhouette %.1f%%\n", kViewNames[v], view.width, view.height,
                100.0 * covered / double(view.texels()));
  }
  std::printf("  memory      %s as float32\n", mebibytes(impostor.memory_bytes()).c_str());
  return kExitOk;
}

}  // namespace triview
