#include "bench/trace_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "bake/bake.hpp"
#include "bake/mesh/mesh_loader.hpp"
#include "bake/true_impostor.hpp"
#include "bench/bench_stats.hpp"
#include "bench/embree_peer.hpp"
#include "host/core/errors.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/render/iteration_stats.hpp"
#include "host/scene/frame_fields.hpp"

namespace triview::bench {
namespace {

// Figure 14 of the paper, cylinder mode: average and 90th-percentile iterations.
const std::map<std::string, std::pair<double, int>> kPaperCylinder = {{"stanford-bunny.obj", {13.38, 29}},
                                                                      {"f16.obj", {5.54, 10}}};

// The same framing for every model: from above and to the side, the bounds filling the view.
Camera bench_camera(const Bounds& bounds, int size) {
  Camera camera;
  const glm::vec3 centre = 0.5f * (bounds.min + bounds.max);
  const float radius = 0.5f * glm::length(bounds.extent());
  camera.target = centre;
  camera.position = centre + 2.6f * radius * glm::normalize(glm::vec3(1.0f, 0.6f, 1.2f));
  camera.fov_y_deg = 40;
  camera.width = camera.height = size;
  camera.near_plane = 1e-3f * radius;
  camera.far_plane = 100 * radius;
  return camera;
}

}  // namespace

int run_trace_bench(ClContext& cl, const TraceBenchOptions& options, std::ostream& out) {
  const std::vector<std::filesystem::path> meshes =
      options.meshes.empty() ? shared_bench_models(out) : options.meshes;
  if (meshes.empty()) throw InputError("no meshes to trace: give one with --mesh");
#ifndef TRIVIEW_HAVE_EMBREE
  out << "Embree is missing from this build (install libembree-dev and reconfigure): no peer column\n";
#endif
  CsvTable csv({"case", "impl", "median_ms", "iterations_avg", "iterations_p90", "iterations_max",
                "hit_pixels", "silhouette_iou_vs_mesh"});
  char line[320];
  std::snprintf(line, sizeof line, "%-20s %5s %-9s %10s %8s %6s %6s %8s %9s\n", "model", "res", "mode", "ms",
                "avg", "p90", "max", "vs_mesh", "iou");
  out << "device: " << cl.info().name << ", frame " << options.size << "x" << options.size << "\n" << line;
  for (const std::filesystem::path& file : meshes) {
    const Mesh mesh = load_mesh(file);
    const std::string model = file.filename().string();
    const Camera camera = bench_camera(bounds_of(mesh), options.size);
    double peer_ms = 0;
    std::vector<std::uint8_t> peer_hits;
#ifdef TRIVIEW_HAVE_EMBREE
    const EmbreePeer peer(mesh);
    peer_ms = time_runs(options.repeats, [&] { peer_hits = peer.cast(camera); }).median_ms;
    std::snprintf(line, sizeof line, "%-20s %5s %-9s %10.3f %8s %6s %6s %8s %9s\n", model.c_str(), "-",
                  "embree", peer_ms, "-", "-", "-", "1.00x", "-");
    out << line << std::flush;
    csv.add_row({model, "embree_mesh", format_ms(peer_ms), "", "", "", "", ""});
#endif
    for (int res : options.resolutions) {
      BakeParameters parameters;
      parameters.resolution = res;
      parameters.radius = options.radius;
      Scene scene;
      scene.file = file;
      scene.camera = camera;
      scene.effects.outputs = Outputs{true, false, false, true, true};
      scene.objects.resize(1);
      scene.objects[0].name = model;
      scene.objects[0].instances.push_back(glm::mat4(1.0f));
      // One row: the trace kernel's median time, the iteration statistics and the agreement
      // with the mesh's silhouette.
      auto row = [&](const TraceAssets& assets, const std::string& technique, const std::string& label) {
        ComputeThreeView renderer(cl, scene, assets);
        Framebuffer frame;
        std::vector<double> trace_ms;
        for (int f = 0; f <= options.repeats; ++f) {
          PassTimes times;
          renderer.render(0, frame, &times);
          if (f > 0) trace_ms.push_back(pass_ms(times, "trace"));
        }
        std::ranges::sort(trace_ms);
        const double ms = trace_ms[trace_ms.size() / 2];
        const IterationStats s = iteration_stats(frame);
        std::string iou = "-", ratio = "-";
        if (!peer_hits.empty()) {
          std::size_t both = 0, either = 0;
          for (std::size_t i = 0; i < peer_hits.size(); ++i) {
            const bool ours = frame.instance_id[i] >= 0;
            both += ours && peer_hits[i];
            either += ours || peer_hits[i];
          }
          char text[32];
          std::snprintf(text, sizeof text, "%.4f", either ? double(both) / double(either) : 1.0);
          iou = text;
          std::snprintf(text, sizeof text, "%.2fx", ms / peer_ms);
          ratio = text;
        }
        std::snprintf(line, sizeof line, "%-20s %5d %-9s %10.3f %8.2f %6d %6d %8s %9s\n", model.c_str(), res,
                      label.c_str(), ms, s.average, s.p90, s.max, ratio.c_str(), iou.c_str());
        out << line << std::flush;
        csv.add_row({model + "_" + std::to_string(res), technique, format_ms(ms), std::to_string(s.average),
                     std::to_string(s.p90), std::to_string(s.max), std::to_string(s.hits), iou});
        return s;
      };

      const Impostor impostor = bake_impostor(cl, mesh, parameters);
      for (TraceMode mode : {TraceMode::df, TraceMode::cdf, TraceMode::cylinder}) {
        scene.render.mode = mode;
        const char* mode_name = mode == TraceMode::df ? "df" : mode == TraceMode::cdf ? "cdf" : "cylinder";
        const IterationStats s =
            row(pack_assets({impostor}), std::string("threeview_") + mode_name, mode_name);
        const auto paper = kPaperCylinder.find(model);
        if (mode == TraceMode::cylinder && res == 256 && paper != kPaperCylinder.end()) {
          std::snprintf(line, sizeof line,
                        "  paper figure 14 (cylinder): average %.2f, p90 %d; here %.2f, %d: %s\n",
                        paper->second.first, paper->second.second, s.average, s.p90,
                        s.average <= paper->second.first && s.p90 <= paper->second.second ? "target met"
                                                                                          : "target NOT met");
          out << line;
        }
      }

      // The baseline at the same texel size: True Impostors, 16 layers, 8 binary steps.
      TrueImpostorParameters layered;
      layered.resolution = res;
      const TraceAssets layers =
          pack_assets(std::vector<TrueImpostor>{bake_true_impostor(mesh, layered, cl.info())});
      scene.render.technique = Technique::true_impostor;
      for (int steps : options.linear_steps) {
        scene.render.linear_steps = steps;
        row(layers, "true_impostor_" + std::to_string(steps), "ti " + std::to_string(steps));
      }
      scene.render.technique = Technique::threeview;
    }
  }
  out << "ms: trace kernel, median of " << options.repeats
      << " frames after a warm-up; vs_mesh: time over Embree's for the same rays (all cores); iou: hit "
         "pixels "
         "against the mesh's; ti N: True Impostors (16 layers) with N linear and 8 binary steps\n";
  if (!options.csv.empty()) {
    csv.write(options.csv);
    out << "wrote " << options.csv.string() << "\n";
  }
  return 0;
}

}  // namespace triview::bench
