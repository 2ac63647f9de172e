#pragma once
// Fills the fields every per-frame kernel struct shares (TV_FRAME_CAMERA_FIELDS and
// TV_FRAME_LIGHTING_FIELDS in trace_shared.h), for TraceFrame and CrowdFrame alike.
#include <cmath>
#include <glm/glm.hpp>

#include "host/scene/scene.hpp"
#include "threeview/trace_shared.h"

namespace triview {

// The camera's unit axes: forward to the target, right, and up completing them.
struct CameraAxes {
  glm::vec3 forward, right, up;
};

inline CameraAxes camera_axes(const Camera& camera) {
  CameraAxes a;
  a.forward = glm::normalize(camera.target - camera.position);
  a.right = glm::normalize(glm::cross(a.forward, camera.up));
  a.up = glm::cross(a.right, a.forward);
  return a;
}

// Returns the axes, which callers go on to use.
template <class Frame>
CameraAxes set_camera_fields(Frame& f, const Camera& camera) {
  const CameraAxes axes = camera_axes(camera);
  for (int k = 0; k < 3; ++k) {
    f.position[k] = camera.position[k];
    f.forward[k] = axes.forward[k];
    f.right[k] = axes.right[k];
    f.up[k] = axes.up[k];
  }
  f.tan_half_fov_y = std::tan(glm::radians(camera.fov_y_deg) / 2);
  f.aspect = float(camera.width) / float(camera.height);
  f.near_plane = camera.near_plane;
  f.far_plane = camera.far_plane;
  f.width = camera.width;
  f.height = camera.height;
  return axes;
}

template <class Frame>
void set_lighting_fields(Frame& f, const Scene& scene) {
  f.light_count = tv_int(scene.lights.size());
  for (std::size_t l = 0; l < scene.lights.size(); ++l)
    for (int k = 0; k < 3; ++k) {
      f.light_direction[l][k] = scene.lights[l].direction[k];
      f.light_color[l][k] = scene.lights[l].color[k];
    }
  for (int k = 0; k < 3; ++k) f.ambient[k] = scene.effects.ambient[k];
  for (int k = 0; k < 4; ++k) f.background[k] = scene.render.background[k];
}

}  // namespace triview
