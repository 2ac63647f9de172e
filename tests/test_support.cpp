// The helpers of test_support.hpp, shared by every test executable.
#include "tests/test_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace triview::test {

ClContext& context() {
  static ClContext cl;
  return cl;
}

std::vector<std::int32_t> brute_force_dist2(const Mask& mask) {
  std::vector<std::pair<int, int>> sites;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.sites[std::size_t(y) * mask.width + x]) sites.emplace_back(x, y);
  std::vector<std::int32_t> dist2(mask.sites.size(), DistanceField::kNoSite);
  if (sites.empty()) return dist2;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      std::int64_t best = INT64_MAX;
      for (auto [sx, sy] : sites)
        best =
            std::min<std::int64_t>(best, std::int64_t(sx - x) * (sx - x) + std::int64_t(sy - y) * (sy - y));
      dist2[std::size_t(y) * mask.width + x] = std::int32_t(best);
    }
  return dist2;
}

Mask random_mask(int width, int height, double density, unsigned seed) {
  Mask mask{width, height, std::vector<std::uint8_t>(std::size_t(width) * height)};
  std::mt19937 random(seed);
  std::bernoulli_distribution site(density);
  for (std::uint8_t& value : mask.sites) value = site(random);
  return mask;
}

Process run_command(const std::string& command) {
  Process process;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return process;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) process.output.append(buffer, n);
  const int status = ::pclose(pipe);
  process.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return process;
}

Process run_triview(const std::string& arguments, const std::string& environment) {
  return run_command(environment + " " + TRIVIEW_EXE + " " + arguments);
}

void expect_same_render_at_one_and_two_threads(const std::string& scene, const std::string& dir) {
  for (const char* threads : {"1", "2"}) {
    const Process p = run_triview("render " + scene + " -o " + dir + "/threads-" + threads + ".exr",
                                  std::string("POCL_MAX_PTHREAD_COUNT=") + threads);
    ASSERT_EQ(p.exit_code, 0) << p.output;
  }
  EXPECT_EQ(read_file(dir + "/threads-1.exr"), read_file(dir + "/threads-2.exr"));
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string effect_row(const std::string& stats, const std::string& effect) {
  const std::size_t table = stats.find("\neffects ");
  if (table == std::string::npos) return "";
  std::size_t at = stats.find('\n', table + 1);
  while (at != std::string::npos && stats.compare(at + 1, 2, "  ") == 0) {
    const std::size_t end = stats.find('\n', at + 1);
    const std::string line =
        stats.substr(at + 3, end == std::string::npos ? std::string::npos : end - at - 3);
    if (line.starts_with(effect + " ")) {
      const std::size_t words = line.find_first_not_of(' ', effect.size());
      return words == std::string::npos ? "" : line.substr(words);
    }
    at = end;
  }
  return "";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::uint32_t png_crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (const unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = crc & 1 ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
  }
  return ~crc;
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string temp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("triview-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace triview::test
