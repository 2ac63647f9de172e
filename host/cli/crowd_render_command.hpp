#pragma once
// `triview render` of a crowd scene, one frame or a batch, and the batch flags shared with
// the 3-view scenes.
#include <optional>

#include "host/cl/cl_context.hpp"
#include "host/cli/render_command.hpp"
#include "host/render/batch.hpp"
#include "host/scene/scene.hpp"

namespace triview {

// The batch a command asks for (--frames, --shard), checked; none without --frames.
std::optional<BatchOptions> batch_options(const RenderCommand& command);
// Prints the batch's summary; exit code 0, or 128 + signal when interrupted.
int finish_batch(const BatchReport& report);

int run_crowd_render(ClContext& cl, const Scene& scene, const RenderCommand& command,
                     const std::optional<BatchOptions>& batch);

}  // namespace triview
