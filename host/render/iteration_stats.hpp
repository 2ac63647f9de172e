#pragma once
// What the 3-view march did per pixel, summed up from a Framebuffer's iteration counts.
#include <cstddef>

#include "host/core/framebuffer.hpp"

namespace triview {

// Iteration statistics over the pixels whose rays were traced (iterations > 0): the paper's
// figure 14 columns.
struct IterationStats {
  std::size_t traced = 0, hits = 0;
  double average = 0;
  int min = 0, max = 0, p90 = 0;
};
IterationStats iteration_stats(const Framebuffer& frame);

}  // namespace triview
