#include "bake/commands.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "bake/bake.hpp"
#include "bake/impostor_file.hpp"
#include "bake/procedural.hpp"
#include "host/errors.hpp"
#include "host/units.hpp"

namespace triview {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int run_bake(ClContext& cl, const BakeCommand& command) {
  if (command.output.extension() != ".exr")
    throw InputError(command.output.string() + ": the impostor file must end in .exr");
  // Cheap checks first, before a large mesh is read.
  check_bake_parameters(command.parameters);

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
  const Impostor impostor = read_impostor(file);
  std::printf("%s: 3-view impostor, format version %d\n", file.c_str(), impostor.version);
  std::printf("  source      %s (%llu triangles)\n", impostor.source.c_str(),
              static_cast<unsigned long long>(impostor.source_triangles));
  std::printf("  box         (%g, %g, %g) to (%g, %g, %g)%s\n", impostor.box.min.x, impostor.box.min.y,
              impostor.box.min.z, impostor.box.max.x, impostor.box.max.y, impostor.box.max.z,
              impostor.parameters.cube ? " (cube)" : "");
  std::printf("  texel h     %g (resolution %d along the longest side)\n", impostor.h,
              impostor.parameters.resolution);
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
