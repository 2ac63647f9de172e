#include "bench/field_bench.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <optional>

#include "bake/bake.hpp"
#include "bake/billboard_atlas.hpp"
#include "bake/mesh/mesh_loader.hpp"
#include "bench/bench_stats.hpp"
#include "bench/embree_peer.hpp"
#include "display/raster/raster_threeview.hpp"
#include "display/renderers.hpp"
#include "host/core/errors.hpp"
#include "host/core/frame_compare.hpp"
#include "host/core/strprintf.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"

namespace triview::bench {
namespace {

// N instances on the 4 km square (y = 0), placed as a scene's instances.random places them,
// seen from (0, 120, 2100) looking at the centre; every output the comparisons need.
Scene field_scene(long long count, const FieldBenchOptions& options) {
  Scene scene = parse_scene(strprintf(R"({
      "camera": {"position": [0, 120, 2100], "target": [0, 0, 0], "fov_y": 50, "width": %d, "height": %d,
                 "near": 0.5, "far": 10000},
      "effects": {"outputs": ["color", "depth", "instance_id"]},
      "objects": [{"mesh": "builtin:torus",
                   "instances": {"random": {"count": %lld, "seed": 1, "min": [-2000, 0, -2000],
                                            "max": [2000, 0, 2000]}}}]})",
                                      options.width, options.height, count),
                            "bench-field");
  return scene;
}

std::string number(double value) { return std::isfinite(value) ? strprintf("%.2f", value) : "inf"; }

}  // namespace

int run_field_bench(ClContext& cl, const FieldBenchOptions& options, std::ostream& out) {
  for (long long count : options.counts)
    if (count < 1 || count > (1 << 20))
      throw InputError("--counts: each must be in [1, 1048576], got " + std::to_string(count));
  const std::vector<std::filesystem::path> meshes =
      options.meshes.empty() ? shared_bench_models(out) : options.meshes;
  if (meshes.empty()) throw InputError("no meshes for the field: give one with --mesh");
#ifndef TRIVIEW_HAVE_EMBREE
  out << "Embree is missing from this build (install libembree-dev and reconfigure): no peer rows\n";
#endif
  std::optional<GlContext> gl;
  std::string no_raster;
  if (options.raster) try {
      gl.emplace(options.backend);
    } catch (const RuntimeError& error) {
      no_raster = error.what();
    }
  out << "field bench on " << cl.info().name << ", " << options.width << "x" << options.height
      << ", median of " << options.repeats << " frames after a warm-up; lod: splat below "
      << options.splat_below << " px, billboard below " << options.billboard_below
      << " px; iou and psnr of each image against every instance as 3-view\n";
  out << strprintf("%9s  %-18s %-17s %10s %10s %8s %9s %8s %8s %8s %8s\n", "count", "model", "path",
                   "median ms", "min ms", "3-view", "billboard", "splat", "culled", "iou", "psnr");
  CsvTable csv({"count", "model", "path", "median_ms", "min_ms", "repeats", "threeview", "billboard", "splat",
                "culled", "iou", "psnr"});
  for (const std::filesystem::path& file : meshes) {
    const Mesh mesh = load_mesh(file);
    BakeParameters parameters;
    parameters.resolution = options.resolution;
    TraceAssets assets = pack_assets({bake_impostor(cl, mesh, parameters)});
    {  // the billboard tier's atlas, as a scene's lod bakes it
      const Bounds box = bounds_of(mesh);
      const glm::vec3 axis(0.5f * (box.min.x + box.max.x), 0.0f, 0.5f * (box.min.z + box.max.z));
      Mesh centred = mesh;
      for (glm::vec3& p : centred.positions) p -= axis;
      add_billboard(assets, 0, bake_billboard_atlas({centred}, LevelOfDetail{}.atlas, 0.0f, mesh.source),
                    axis);
    }
    const std::string model = file.filename().string();
    for (long long count : options.counts) {
      Scene scene = field_scene(count, options);
      using Tiers = std::optional<std::array<long long, TRIVIEW_TIERS>>;
      auto row = [&](const std::string& path, const Timing& t, const Tiers& tiers, const std::string& iou,
                     const std::string& psnr) {
        auto tier = [&](int k) { return tiers ? std::to_string((*tiers)[k]) : std::string("-"); };
        out << strprintf("%9lld  %-18s %-17s %10.2f %10.2f %8s %9s %8s %8s %8s %8s\n", count, model.c_str(),
                         path.c_str(), t.median_ms, t.min_ms, tier(TRIVIEW_TIER_THREEVIEW).c_str(),
                         tier(TRIVIEW_TIER_BILLBOARD).c_str(), tier(TRIVIEW_TIER_SPLAT).c_str(),
                         tier(TRIVIEW_TIER_CULLED).c_str(), iou.c_str(), psnr.c_str())
            << std::flush;
        csv.add_row({std::to_string(count), model, path, format_ms(t.median_ms), format_ms(t.min_ms),
                     std::to_string(t.repeats), tier(TRIVIEW_TIER_THREEVIEW), tier(TRIVIEW_TIER_BILLBOARD),
                     tier(TRIVIEW_TIER_SPLAT), tier(TRIVIEW_TIER_CULLED), iou, psnr});
      };
      auto tier_counts = [&](ComputeThreeView& renderer) {
        std::array<long long, TRIVIEW_TIERS> n{};
        for (std::uint8_t t : renderer.tiers().tier) ++n[t];
        return Tiers(n);
      };
      // Every instance traced as 3-view: the reference image.
      Framebuffer reference, frame;
      {
        ComputeThreeView all(cl, scene, assets);
        const Timing t = time_runs(options.repeats, [&] { all.render(0, reference); });
        row("compute 3-view", t, tier_counts(all), "1", "inf");
      }
      {
        scene.lod.splat_below = options.splat_below;
        scene.lod.billboard_below = options.billboard_below;
        ComputeThreeView lod(cl, scene, assets);
        const Timing t = time_runs(options.repeats, [&] { lod.render(0, frame); });
        const FrameComparison c = compare_frames(frame, reference);
        row("compute lod", t, tier_counts(lod), strprintf("%.4f", c.iou), number(c.color_psnr));
        scene.lod.splat_below = scene.lod.billboard_below = 0;
      }
      if (gl) {
        {
          RasterThreeView raster(scene, assets);
          const Timing t = time_runs(options.repeats, [&] { raster.render(0, frame); });
          const FrameComparison c = compare_frames(frame, reference);
          row("raster 3-view", t, std::nullopt, strprintf("%.4f", c.iou), number(c.color_psnr));
        }
        scene.lod.splat_below = options.splat_below;
        scene.lod.billboard_below = options.billboard_below;
        RasterThreeView raster(scene, assets, &cl);
        const Timing t = time_runs(options.repeats, [&] { raster.render(0, frame); });
        const FrameComparison c = compare_frames(frame, reference);
        row("raster lod", t, std::nullopt, strprintf("%.4f", c.iou), number(c.color_psnr));
        scene.lod.splat_below = scene.lod.billboard_below = 0;
      } else if (options.raster) {
        out << strprintf("%9lld  %-18s %-17s (no GL context: %s)\n", count, model.c_str(), "raster 3-view",
                         no_raster.c_str());
      }
#ifdef TRIVIEW_HAVE_EMBREE
      {
        const EmbreePeer peer(mesh, scene.objects[0].instances);
        std::vector<std::uint8_t> hits;
        const Timing t = time_runs(options.repeats, [&] { hits = peer.cast(scene.camera); });
        std::size_t both = 0, either = 0;
        for (std::size_t i = 0; i < hits.size(); ++i) {
          const bool ours = reference.instance_id[i] >= 0;
          both += ours && hits[i];
          either += ours || hits[i];
        }
        row("embree meshes", t, std::nullopt, strprintf("%.4f", either ? double(both) / double(either) : 1.0),
            "-");
      }
#endif
      if (options.crowd > 0) {  // the instances with a walking crowd among them, one frame
        Scene mixed = scene;
        mixed.objects[0].mesh = file.string();
        mixed.objects[0].bake.resolution = options.resolution;
        mixed.lod.splat_below = options.splat_below;
        mixed.lod.billboard_below = options.billboard_below;
        CrowdSpec crowd;
        crowd.count = options.crowd;
        crowd.area_min = {-2000, -2000};
        crowd.area_max = {2000, 2000};
        crowd.behavior = CrowdBehavior::walk;
        mixed.crowd = crowd;
        SceneRenderers renderers(cl, mixed, {.backend = options.backend, .gl_current = true});
        for (RenderPath path : {RenderPath::compute, RenderPath::raster}) {
          if (path == RenderPath::raster && !gl) continue;
          const std::unique_ptr<Renderer> renderer = renderers.make(path);
          const Timing t = time_runs(options.repeats, [&] { renderer->render(0, frame); });
          row(std::string(path_name(path)) + " +crowd", t, std::nullopt, "-", "-");
        }
      }
    }
  }
  if (!options.csv.empty()) csv.write(options.csv);
  return kExitOk;
}

}  // namespace triview::bench
