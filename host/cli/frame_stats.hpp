#pragma once
// `--stats` for every path: frames timed pass by pass, and one report of them.
#include <iosfwd>
#include <vector>

#include "display/gl/gl_context.hpp"
#include "host/render/renderer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

struct TimedFrames {
  std::vector<PassTimes> passes;  // per timed frame
  std::vector<double> frame_ms;   // per timed frame, the whole of render()
};

// Frames first + 1 ... first + repeat, each timed pass by pass, into `scratch`: after the
// warm-up that rendered `first`, the frames after it (a crowd moves on; a static scene draws
// the same picture again).
TimedFrames time_frames(Renderer& renderer, int first, int repeat, Framebuffer& scratch);

// The renderer, its variant, the GL context (when one drew), what the renderer describes,
// the march's iteration statistics (when `picture` has iterations), each pass's median, then
// the effects `scene` calls for (effects_table.hpp).
void print_stats(std::ostream& out, const Scene& scene, const Renderer& renderer, const TimedFrames& timed,
                 const GlContext* gl, const Framebuffer& picture);

}  // namespace triview
