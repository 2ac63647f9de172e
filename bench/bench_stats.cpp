#include "bench/bench_stats.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "host/core/atomic_file.hpp"
#include "host/core/errors.hpp"
#include "host/core/median.hpp"

namespace triview::bench {

Timing time_runs(int repeats, const std::function<void()>& work) {
  work();
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  Timing timing;
  timing.repeats = repeats;
  const auto [fastest, slowest] = std::ranges::minmax(times);
  timing.min_ms = fastest;
  timing.max_ms = slowest;
  timing.median_ms = median(times);
  return timing;
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvTable::add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }

void CsvTable::write(const std::filesystem::path& path) const {
  AtomicOutput file(path);
  {
    std::ofstream out(file.temp_path());
    auto write_line = [&out](const std::vector<std::string>& cells) {
      for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << '\n';
    };
    write_line(columns_);
    for (const auto& row : rows_) write_line(row);
    if (!out.flush()) throw RuntimeError(path.string() + ": cannot write CSV");
  }
  file.commit();
}

std::string format_ms(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ms);
  return text;
}

std::vector<std::filesystem::path> shared_bench_models(std::ostream& out) {
  std::vector<std::filesystem::path> meshes;
  for (const char* name : {"stanford-bunny.obj", "f16.obj"}) {
    const std::filesystem::path file = std::filesystem::path("../shared/models") / name;
    if (std::filesystem::exists(file))
      meshes.push_back(file);
    else
      out << file.string() << " is absent: skipped (give meshes with --mesh)\n";
  }
  return meshes;
}

}  // namespace triview::bench
