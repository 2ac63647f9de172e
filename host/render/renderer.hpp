#pragma once
// One interface for every way triview draws a scene: the compute path (3-view impostors, the
// crowd) and the raster path (3-view impostors, real geometry, the crowd). A renderer is built
// once per scene (assets uploaded, kernels or shaders compiled); then any camera, any frame.
#include <string>
#include <vector>

#include "host/core/framebuffer.hpp"
#include "host/scene/scene.hpp"

namespace triview {

// One pass of a frame and its time. `note` says what is special about it this frame
// ("skipped", "3 batches: ...").
struct PassTime {
  std::string name;
  double ms = 0;
  std::string note;
};
using PassTimes = std::vector<PassTime>;

// The time of the pass named `name` in `times` (0 when there is none).
double pass_ms(const PassTimes& times, const std::string& name);

// Each pass's median over `frames` (passes matched by name; notes of the first frame).
PassTimes median_passes(const std::vector<PassTimes>& frames);

class Renderer {
 public:
  virtual ~Renderer() = default;

  // What draws, as a person reads it: "compute 3-view", "raster crowd", "geometry".
  virtual std::string name() const = 0;
  // What this scene compiled: the kernel build options or the shader variant.
  virtual std::string variant() const = 0;
  // Moves the camera; the image size stays the scene's.
  virtual void set_camera(const Camera& camera) = 0;
  // Frame `frame` of the scene's time into `fb`, reusing its storage. Frames may come in any
  // order; a static scene gives the same picture at every frame. With `times`, each pass is
  // waited for and timed (slower than untimed), in the order the passes run.
  virtual void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) = 0;
  // What --stats says beyond the passes, a line each: counts, memory, what the scene skips.
  virtual std::vector<std::string> summary() const { return {}; }

  Framebuffer render(int frame) {
    Framebuffer fb;
    render(frame, fb);
    return fb;
  }
};

}  // namespace triview
