#pragma once
// The median the timing reports quote (the mean of the middle two for an even count).
#include <algorithm>
#include <vector>

namespace triview {

inline double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::ranges::sort(values);
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace triview
