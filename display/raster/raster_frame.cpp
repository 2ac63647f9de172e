#include "display/raster/raster_frame.hpp"

#include <cmath>
#include <cstddef>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "host/scene/frame_fields.hpp"

namespace triview {

GlslDefines raster_defines(const Scene& scene) {
  auto floats = [](std::size_t bytes) { return std::to_string(bytes / sizeof(float)); };
  return {
      {"INSTANCE_STRIDE", floats(sizeof(TraceInstance))},
      {"INSTANCE_POSITION", floats(offsetof(TraceInstance, position))},
      {"INSTANCE_PLACEMENT", floats(offsetof(TraceInstance, placement))},
      {"PLACEMENT_STRIDE", floats(sizeof(TracePlacement))},
      {"PLACEMENT_TO_WORLD", floats(offsetof(TracePlacement, to_world))},
      {"PLACEMENT_TO_OBJECT", floats(offsetof(TracePlacement, to_object))},
      {"PLACEMENT_NORMAL", floats(offsetof(TracePlacement, normal_to_world))},
      {"PLACEMENT_IMPOSTOR", floats(offsetof(TracePlacement, impostor))},
      {"IMPOSTOR_STRIDE", floats(sizeof(TraceImpostor))},
      {"IMPOSTOR_BOX_MIN", floats(offsetof(TraceImpostor, box_min))},
      {"IMPOSTOR_BOX_MAX", floats(offsetof(TraceImpostor, box_max))},
      {"IMPOSTOR_H", floats(offsetof(TraceImpostor, h))},
      {"IMPOSTOR_BIAS", floats(offsetof(TraceImpostor, bias))},
      {"IMPOSTOR_RADIUS", floats(offsetof(TraceImpostor, cylinder_radius))},
      {"IMPOSTOR_CELLS", floats(offsetof(TraceImpostor, cells))},
      {"IMPOSTOR_TEXEL_OFFSET", floats(offsetof(TraceImpostor, texel_offset))},
      {"IMPOSTOR_BILLBOARD", floats(offsetof(TraceImpostor, billboard))},
      {"IMPOSTOR_AVERAGE_ALBEDO", floats(offsetof(TraceImpostor, average_albedo))},
      {"IMPOSTOR_AVERAGE_OCCLUSION", floats(offsetof(TraceImpostor, average_occlusion))},
      {"BILLBOARD_STRIDE", floats(sizeof(TraceBillboard))},
      {"BILLBOARD_AXIS", floats(offsetof(TraceBillboard, axis))},
      {"BILLBOARD_HALF_WIDTH", floats(offsetof(TraceBillboard, half_width))},
      {"BILLBOARD_SLICES", floats(offsetof(TraceBillboard, slices))},
      {"BILLBOARD_CELL", floats(offsetof(TraceBillboard, cell))},
      {"BILLBOARD_TEXEL_OFFSET", floats(offsetof(TraceBillboard, texel_offset))},
      {"BILLBOARD_CELL_EXTENTS", floats(offsetof(TraceBillboard, cell_extents))},
      {"TRIVIEW_MODE_DF", std::to_string(TRIVIEW_MODE_DF)},
      {"TRIVIEW_MODE_CDF", std::to_string(TRIVIEW_MODE_CDF)},
      {"TRIVIEW_MODE_CYLINDER", std::to_string(TRIVIEW_MODE_CYLINDER)},
      {"TRIVIEW_BLOCK_TEXELS", std::to_string(TRIVIEW_BLOCK_TEXELS)},
      {"TRIVIEW_MAX_LIGHTS", std::to_string(TRIVIEW_MAX_LIGHTS)},
      {"TRIVIEW_NO_INSTANCE", std::to_string(TRIVIEW_NO_INSTANCE)},
      {"SHADING", std::to_string(int(scene.effects.shading))},
      {"TEXTURE", scene.effects.texture ? "1" : "0"},
      {"CROSSFADE", objects_fade_band(scene) > 0 ? "1" : "0"},  // the crowd's: crowd_fade_band
      {"OCCLUSION", scene.effects.occlusion ? "1" : "0"},
      {"TRIVIEW_TIER_THREEVIEW", std::to_string(TRIVIEW_TIER_THREEVIEW)},
      {"TRIVIEW_TIER_BILLBOARD", std::to_string(TRIVIEW_TIER_BILLBOARD)},
      {"TRIVIEW_TIER_GEOMETRY", std::to_string(TRIVIEW_TIER_GEOMETRY)},
      {"TRIVIEW_TIER_CROSSFADE", std::to_string(TRIVIEW_TIER_CROSSFADE)},
  };
}

std::string raster_variant(const Scene& scene) {
  return "-DSHADING=" + std::to_string(int(scene.effects.shading)) +
         " -DTEXTURE=" + (scene.effects.texture ? "1" : "0") +
         (objects_fade_band(scene) > 0 ? " -DCROSSFADE=1" : "") +
         (scene.effects.occlusion ? " -DOCCLUSION=1" : "");
}

void set_frame_uniforms(GLuint program, const Scene& scene) {
  const Camera& camera = scene.camera;
  // The same camera basis and pixel rays as the compute path.
  const auto [forward, right, up] = camera_axes(camera);
  const float tan_half = std::tan(glm::radians(camera.fov_y_deg) / 2);
  const float aspect = float(camera.width) / float(camera.height);
  const glm::mat4 view = glm::lookAt(camera.position, camera.target, camera.up);
  const glm::mat4 projection =
      glm::perspective(glm::radians(camera.fov_y_deg), aspect, camera.near_plane, camera.far_plane);
  const glm::mat4 view_projection = projection * view;
  auto location = [program](const char* name) { return gl::glGetUniformLocation(program, name); };
  gl::glProgramUniformMatrix4fv(program, location("view_projection"), 1, GL_FALSE,
                                glm::value_ptr(view_projection));
  gl::glProgramUniform3fv(program, location("camera_position"), 1, glm::value_ptr(camera.position));
  gl::glProgramUniform3fv(program, location("camera_forward"), 1, glm::value_ptr(forward));
  gl::glProgramUniform3fv(program, location("camera_right"), 1, glm::value_ptr(right));
  gl::glProgramUniform3fv(program, location("camera_up"), 1, glm::value_ptr(up));
  gl::glProgramUniform1f(program, location("tan_half_fov_y"), tan_half);
  gl::glProgramUniform1f(program, location("aspect"), aspect);
  gl::glProgramUniform1f(program, location("near_plane"), camera.near_plane);
  gl::glProgramUniform1f(program, location("far_plane"), camera.far_plane);
  gl::glProgramUniform1i(program, location("image_width"), camera.width);
  gl::glProgramUniform1i(program, location("image_height"), camera.height);
  gl::glProgramUniform1i(program, location("light_count"), int(scene.lights.size()));
  std::vector<glm::vec3> directions(TRIVIEW_MAX_LIGHTS, glm::vec3(0)),
      colors(TRIVIEW_MAX_LIGHTS, glm::vec3(0));
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    directions[l] = scene.lights[l].direction;
    colors[l] = scene.lights[l].color;
  }
  gl::glProgramUniform3fv(program, location("light_direction"), TRIVIEW_MAX_LIGHTS,
                          glm::value_ptr(directions[0]));
  gl::glProgramUniform3fv(program, location("light_color"), TRIVIEW_MAX_LIGHTS, glm::value_ptr(colors[0]));
  gl::glProgramUniform3fv(program, location("ambient"), 1, glm::value_ptr(scene.effects.ambient));
  gl::glProgramUniform1i(program, location("max_iterations"), scene.render.max_iterations);
  gl::glProgramUniform1f(program, location("min_step"), scene.render.min_step);
  gl::glProgramUniform1i(program, location("mode"), int(scene.render.mode));
}

}  // namespace triview
