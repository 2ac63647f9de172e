#include "host/cli/frame_stats.hpp"

#include <algorithm>
#include <ostream>

#include "host/cli/effects_table.hpp"
#include "host/core/clock.hpp"
#include "host/core/median.hpp"
#include "host/core/strprintf.hpp"
#include "host/render/iteration_stats.hpp"

namespace triview {

TimedFrames time_frames(Renderer& renderer, int first, int repeat, Framebuffer& scratch) {
  TimedFrames timed;
  for (int f = 1; f <= repeat; ++f) {
    PassTimes passes;
    const Clock::time_point start = Clock::now();
    renderer.render(first + f, scratch, &passes);
    timed.frame_ms.push_back(ms_since(start));
    timed.passes.push_back(std::move(passes));
  }
  return timed;
}

void print_stats(std::ostream& out, const Scene& scene, const Renderer& renderer, const TimedFrames& timed,
                 const GlContext* gl, const Framebuffer& picture) {
  out << "path        " << renderer.name() << "\n";
  out << "variant     " << renderer.variant() << "\n";
  if (gl) out << "gl          " << gl->backend() << ": " << gl->description() << "\n";
  for (const std::string& line : renderer.summary()) out << line << "\n";
  if (picture.outputs.iterations) {
    const IterationStats s = iteration_stats(picture);
    out << strprintf("pixels      %zu traced, %zu hit\n", s.traced, s.hits);
    out << strprintf("iterations  average %.2f  min %d  max %d  90th percentile %d\n", s.average, s.min,
                     s.max, s.p90);
  }
  out << "passes      median of " << timed.frame_ms.size() << " frames after a warm-up, ms:\n";
  const PassTimes passes = median_passes(timed.passes);
  int width = 14;  // names line up however long the longest is ("crowd/4 expansion")
  for (const PassTime& pass : passes) width = std::max(width, int(pass.name.size()));
  for (const PassTime& pass : passes)
    out << strprintf("  %-*s %9.3f%s\n", width, pass.name.c_str(), pass.ms,
                     pass.note.empty() ? "" : ("  (" + pass.note + ")").c_str());
  const double frame_ms = median(timed.frame_ms);
  out << strprintf("  %-*s %9.3f  (%.1f fps)\n", width, "frame", frame_ms,
                   frame_ms > 0 ? 1000 / frame_ms : 0.0);
  print_effects(out, scene_effects(scene, picture.outputs), passes);
}

}  // namespace triview
