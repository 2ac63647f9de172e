#pragma once
// Wall-clock time for pass timings and benches.
#include <chrono>

namespace triview {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace triview
