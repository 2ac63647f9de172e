#pragma once
// The crowd scenes' share of `triview render --path raster` (one frame or a batch) and of
// `triview compare` (the compute path against the raster path).
#include <iosfwd>

#include "host/cl/cl_context.hpp"
#include "host/cli/compare_command.hpp"
#include "host/cli/gl_render_command.hpp"
#include "host/cli/render_command.hpp"
#include "host/scene/scene.hpp"

namespace triview {

int run_crowd_render_raster(ClContext& cl, const Scene& scene, const RenderCommand& command,
                            const GlRenderOptions& options);

int run_crowd_compare(ClContext& cl, const Scene& scene, const CompareCommand& command, std::ostream& out);

}  // namespace triview
