#pragma once
// The crowd scenes' share of `triview render --path raster` (one frame or a batch) and of
// `triview compare` (the compute path against the raster path).
#include <iosfwd>

#include "display/compare_command.hpp"
#include "display/gl_render_command.hpp"
#include "host/cl_context.hpp"
#include "host/render_command.hpp"
#include "host/scene.hpp"

namespace triview {

int run_crowd_render_raster(ClContext& cl, const Scene& scene, const RenderCommand& command,
                            const GlRenderOptions& options);

int run_crowd_compare(ClContext& cl, const Scene& scene, const CompareCommand& command, std::ostream& out);

}  // namespace triview
