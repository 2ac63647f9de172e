#pragma once
// `triview render` through GL: --path raster (the scene drawn by the raster path) and
// --present (the compute path's frame shown through the display layer and read back).
#include "display/gl/gl_context.hpp"
#include "host/cli/render_command.hpp"

namespace triview {

struct GlRenderOptions {
  bool raster = false;   // --path raster
  bool present = false;  // --present
  GlBackend backend = GlBackend::automatic;
};

int run_render_gl(ClContext& cl, const RenderCommand& command, const GlRenderOptions& options);

}  // namespace triview
