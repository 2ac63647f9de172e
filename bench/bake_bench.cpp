#include "bench/bake_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "bake/bake.hpp"
#include "bake/mesh/mesh_loader.hpp"
#include "bench/bench_stats.hpp"
#include "host/core/errors.hpp"
#include "host/core/median.hpp"

namespace triview::bench {
namespace {

// The stage a progress message closes: "view z: intervals" -> "intervals".
std::string stage_of(const std::string& message) { return message.substr(message.find(": ") + 2); }

}  // namespace

int run_bake_bench(ClContext& cl, const BakeBenchOptions& options, std::ostream& out) {
  const std::filesystem::path file =
      options.mesh.empty() ? std::filesystem::path("../shared/models/stanford-bunny.obj") : options.mesh;
  if (!std::filesystem::exists(file))
    throw InputError(file.string() +
                     ": missing (give a mesh with --mesh; the default is the shared Stanford bunny)");
  const Mesh mesh = load_mesh(file);
  out << "mesh: " << mesh.source << " (" << mesh.triangle_count() << " triangles), device: " << cl.info().name
      << "\n";
  const std::vector<std::string> stages = {"intervals", "distances and cylinders", "attributes"};
  char line[256];
  std::snprintf(line, sizeof line, "%6s %10s %12s %14s %12s\n", "res", "total_ms", "intervals_ms",
                "dist_cyl_ms", "attrib_ms");
  out << line;
  CsvTable csv(
      {"case", "impl", "median_ms", "intervals_ms", "distances_cylinders_ms", "attributes_ms", "repeats"});
  for (int res : options.resolutions) {
    BakeParameters parameters;
    parameters.resolution = res;
    std::vector<double> totals;
    std::map<std::string, std::vector<double>> per_stage;
    for (int run = 0; run <= options.repeats; ++run) {  // run 0 warms up (kernel builds)
      std::map<std::string, double> stage_ms;
      auto last = std::chrono::steady_clock::now();
      const auto start = last;
      bake_impostor(cl, mesh, parameters, [&](const std::string& message, double) {
        const auto now = std::chrono::steady_clock::now();
        stage_ms[stage_of(message)] += std::chrono::duration<double, std::milli>(now - last).count();
        last = now;
      });
      if (run == 0) continue;
      totals.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      for (const std::string& stage : stages) per_stage[stage].push_back(stage_ms[stage]);
    }
    const double total = median(totals), intervals = median(per_stage["intervals"]),
                 distances = median(per_stage["distances and cylinders"]),
                 attributes = median(per_stage["attributes"]);
    std::snprintf(line, sizeof line, "%6d %10.1f %12.1f %14.1f %12.1f\n", res, total, intervals, distances,
                  attributes);
    out << line << std::flush;
    csv.add_row({"bake_" + std::to_string(res), "opencl", format_ms(total), format_ms(intervals),
                 format_ms(distances), format_ms(attributes), std::to_string(options.repeats)});
  }
  out << "median of " << options.repeats << " bakes after a warm-up; stages summed over the three views\n";
  if (!options.csv.empty()) {
    csv.write(options.csv);
    out << "wrote " << options.csv.string() << "\n";
  }
  return 0;
}

}  // namespace triview::bench
