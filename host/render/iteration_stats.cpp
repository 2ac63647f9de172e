#include "host/render/iteration_stats.hpp"

#include <algorithm>
#include <vector>

namespace triview {

IterationStats iteration_stats(const Framebuffer& frame) {
  IterationStats stats;
  std::vector<int> traced;
  for (std::size_t i = 0; i < frame.iterations.size(); ++i)
    if (frame.iterations[i] > 0) {
      traced.push_back(frame.iterations[i]);
      stats.hits += frame.instance_id[i] >= 0;
    }
  stats.traced = traced.size();
  if (traced.empty()) return stats;
  std::ranges::sort(traced);
  double sum = 0;
  for (int n : traced) sum += n;
  stats.average = sum / double(traced.size());
  stats.min = traced.front();
  stats.max = traced.back();
  stats.p90 = traced[std::min(traced.size() - 1, std::size_t(0.9 * double(traced.size())))];
  return stats;
}

}  // namespace triview
