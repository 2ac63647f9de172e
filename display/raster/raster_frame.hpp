#pragma once
// What both raster renderers share: the camera as GL matrices, the per-frame uniforms of
// kernels/glsl/raster_frame.glsl, the scene's instances in GL, and the layout of the host structs
// (kernels/threeview/trace_shared.h) given to GLSL as definitions, so GLSL reads the same bytes the
// OpenCL kernel reads without a second declaration of them.
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "display/gl/gl_objects.hpp"
#include "host/scene/scene.hpp"
#include "host/scene/trace_assets.hpp"
#include "threeview/trace_shared.h"

namespace triview {

// offsetof/stride of TraceInstance and TraceImpostor in floats, the mode constants, the
// scene's effect switches (SHADING, TEXTURE) and the light limit.
GlslDefines raster_defines(const Scene& scene);
// The scene's effect switches among them, as the compute path's variants print them.
std::string raster_variant(const Scene& scene);

// Sets the camera, lights and render settings uniforms of `program`.
void set_frame_uniforms(GLuint program, const Scene& scene);

}  // namespace triview
