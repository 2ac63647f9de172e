#pragma once
// Timing and reporting helpers shared by every `triview bench` command.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace triview::bench {

struct Timing {
  double median_ms = 0;
  double min_ms = 0;
  double max_ms = 0;
  int repeats = 0;
};

// Runs `work` once to warm up, then `repeats` times, and summarizes the wall-clock times.
Timing time_runs(int repeats, const std::function<void()>& work);

// The shared bunny and F-16 (../shared/models) that are present; each absent one is said on
// `out`, with the hint to name meshes with --mesh.
std::vector<std::filesystem::path> shared_bench_models(std::ostream& out);

// Rows of comma-separated values, written atomically at the end.
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);
  void add_row(std::vector<std::string> cells);
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

std::string format_ms(double ms);

}  // namespace triview::bench
