#include "host/render/renderer.hpp"

#include "host/core/median.hpp"

namespace triview {

double pass_ms(const PassTimes& times, const std::string& name) {
  for (const PassTime& pass : times)
    if (pass.name == name) return pass.ms;
  return 0;
}

PassTimes median_passes(const std::vector<PassTimes>& frames) {
  if (frames.empty()) return {};
  PassTimes out = frames.front();
  for (std::size_t p = 0; p < out.size(); ++p) {
    std::vector<double> ms;
    for (const PassTimes& frame : frames)
      for (const PassTime& pass : frame)
        if (pass.name == out[p].name) ms.push_back(pass.ms);
    out[p].ms = median(ms);
  }
  return out;
}

}  // namespace triview
