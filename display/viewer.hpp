#pragma once
// `triview view`: a window for people (GLFW). Orbit the camera with the left mouse button,
// zoom with the wheel; keys 1, 2, 3 switch between the paths that can draw the scene
// (compute, raster, and the real geometry where every object has a mesh; a crowd plays one
// scene frame per window frame); the top-left corner and the title show the path and its
// frame time.
#include <filesystem>
#include <string>

#include "host/cl/cl_context.hpp"

namespace triview {

struct ViewCommand {
  std::filesystem::path scene;
  std::string path = "compute";      // compute, raster or geometry: the first frame's path
  int frames = 0;                    // 0: until the window closes; else close after this many
  float orbit_deg = 0;               // turn the camera about the target by this much each frame
  std::filesystem::path screenshot;  // the last frame's window contents, as an image
  bool hud = true;                   // the path and its frame time in the top-left corner
};

struct ViewReport {
  std::string screenshot_path;  // the path the screenshot shows; empty: none taken
  double screenshot_ms = 0;     // and its frame time
};

// RuntimeError when there is no display (or GLFW is missing from the build); InputError for a
// bad scene or a --path that cannot draw it.
ViewReport run_view(ClContext& cl, const ViewCommand& command);

}  // namespace triview
