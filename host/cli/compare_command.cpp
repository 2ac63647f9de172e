#include "host/cli/compare_command.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <vector>

#include "bake/mesh/procedural.hpp"
#include "display/raster/raster_geometry.hpp"
#include "display/raster/raster_threeview.hpp"
#include "host/cli/raster_crowd_command.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/image_io.hpp"
#include "host/render/compute_renderer.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/scene_assets.hpp"

namespace triview {
namespace {

// Renders `repeat` + 1 frames, keeps the last, returns the median time of all but the first.
double timed(int repeat, Framebuffer& frame, const std::function<Framebuffer()>& render) {
  std::vector<double> ms;
  for (int f = 0; f <= repeat; ++f) {
    const auto start = std::chrono::steady_clock::now();
    frame = render();
    if (f > 0)
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::ranges::sort(ms);
  const std::size_t n = ms.size();
  return n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
}

std::string number(double value, const char* format) {
  if (std::isinf(value)) return "inf";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The three pictures next to each other, read back from the files just written.
void write_side_by_side(const std::filesystem::path& path, const std::vector<std::filesystem::path>& images) {
  std::vector<OIIO::ImageBuf> inputs;
  int width = 0, height = 0;
  for (const std::filesystem::path& image : images) {
    inputs.emplace_back(image.string());
    if (!inputs.back().read(0, 0, true, OIIO::TypeDesc::UINT8))
      throw RuntimeError(image.string() + ": cannot read back: " + inputs.back().geterror());
    width += inputs.back().spec().width;
    height = std::max(height, inputs.back().spec().height);
  }
  OIIO::ImageBuf row(OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::UINT8));
  int x = 0;
  for (const OIIO::ImageBuf& input : inputs) {
    OIIO::ImageBufAlgo::paste(row, x, 0, 0, 0, input);
    x += input.spec().width;
  }
  AtomicOutput file(path);
  if (!row.write(file.temp_path().string(), OIIO::TypeDesc::UINT8, "png"))
    throw RuntimeError(path.string() + ": cannot write image: " + row.geterror());
  file.commit();
}

}  // namespace

int run_compare(ClContext& cl, const CompareCommand& command, std::ostream& out) {
  Scene scene = read_scene(command.scene);
  if (scene.crowd) return run_crowd_compare(cl, scene, command, out);
  scene.effects.outputs.depth = scene.effects.outputs.normal = scene.effects.outputs.instance_id = true;
  // The ground truth first: a missing mesh is the user's to fix before any work is done.
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    if (scene.objects[o].mesh.empty())
      throw InputError(command.scene.string() + ": objects[" + std::to_string(o) + "].mesh: object '" +
                       scene.objects[o].name +
                       "' has no mesh to compare against (compare needs the geometry)");
  require_threeview(scene);
  const TraceAssets assets = load_scene_assets(cl, scene);
  std::vector<Mesh> meshes;
  for (const SceneObject& object : scene.objects) meshes.push_back(load_mesh_or_builtin(object.mesh));
  GlContext context(command.backend);

  Framebuffer compute, raster, geometry;
  ComputeRenderer compute_renderer(cl, scene, assets);
  const double compute_ms = timed(command.repeat, compute, [&] { return compute_renderer.render(); });
  RasterThreeView raster_renderer(scene, assets);
  const double raster_ms = timed(command.repeat, raster, [&] { return raster_renderer.render(); });
  RasterGeometry geometry_renderer(scene, meshes);
  const double geometry_ms = timed(command.repeat, geometry, [&] { return geometry_renderer.render(); });

  std::size_t triangles = 0;
  for (std::size_t o = 0; o < meshes.size(); ++o)
    triangles += meshes[o].triangle_count() * scene.objects[o].instances.size();
  out << "scene     " << command.scene.string() << " (" << scene.camera.width << "x" << scene.camera.height
      << ", " << triangles << " triangles drawn as geometry)\n";
  out << "gl        " << context.backend() << ": " << context.description() << "\n";
  out << "opencl    " << cl.info().name << "\n\n";
  out << "path              median ms (" << command.repeat << " frames after a warm-up)\n";
  out << "compute 3-view    " << number(compute_ms, "%.2f") << "\n";
  out << "raster 3-view     " << number(raster_ms, "%.2f") << "\n";
  out << "raster geometry   " << number(geometry_ms, "%.2f") << "\n\n";

  struct Pair {
    const char* name;
    const Framebuffer *a, *b;
    const char* diff_file;
  };
  const Pair pairs[] = {{"compute vs raster 3-view", &compute, &raster, "diff_compute_raster.png"},
                        {"compute vs geometry", &compute, &geometry, "diff_compute_geometry.png"},
                        {"raster vs geometry", &raster, &geometry, "diff_raster_geometry.png"}};
  out << "pair                        silhouette  IoU     depth RMSE  depth max   colour PSNR  colour max\n";
  for (const Pair& pair : pairs) {
    const FrameComparison c = compare_frames(*pair.a, *pair.b);
    char line[256];
    std::snprintf(line, sizeof line, "%-26s  %8.3f%%  %.4f  %10.3g  %10.3g  %8s dB  %10.4f\n", pair.name,
                  c.silhouette_mismatch_percent, c.iou, c.depth_rmse, c.depth_max,
                  number(c.color_psnr, "%.2f").c_str(), c.color_max_abs);
    out << line;
  }

  std::filesystem::create_directories(command.output_dir);
  const std::filesystem::path dir = command.output_dir;
  write_framebuffer(dir / "compute.png", compute);
  write_framebuffer(dir / "raster.png", raster);
  write_framebuffer(dir / "geometry.png", geometry);
  write_side_by_side(dir / "side_by_side.png",
                     {dir / "compute.png", dir / "raster.png", dir / "geometry.png"});
  for (const Pair& pair : pairs)
    write_rgb8(dir / pair.diff_file, pair.a->width, pair.a->height, difference_image(*pair.a, *pair.b));
  out << "\nwrote " << dir.string()
      << "/{compute,raster,geometry,side_by_side,diff_compute_raster,diff_compute_geometry,diff_raster_"
         "geometry}.png"
      << " (diffs: colour difference x4 where both cover, red only the first, blue only the second)\n";
  return kExitOk;
}

}  // namespace triview
