#pragma once
// The scene file: camera, lights, effects, objects with their instances, render settings.
// One Scene feeds every path, compute and raster. See README.md for every field.
#include <array>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bake/billboard_atlas.hpp"
#include "bake/impostor.hpp"
#include "host/core/outputs.hpp"
#include "host/scene/crowd_scene.hpp"

namespace triview {

struct Camera {
  glm::vec3 position{0, 0, 3};
  glm::vec3 target{0, 0, 0};
  glm::vec3 up{0, 1, 0};
  float fov_y_deg = 45;
  int width = 512;
  int height = 512;
  float near_plane = 0.01f;
  float far_plane = 1000;
  bool operator==(const Camera&) const = default;
};

struct DirectionalLight {
  glm::vec3 direction{-1, -1, -1};  // the way the light travels
  glm::vec3 color{1, 1, 1};
};

enum class Shading { none, lambert, phong };
enum class TraceMode { df, cdf, cylinder };
// What objects are drawn as: 3-view impostors, or the True Impostors baseline.
enum class Technique { threeview, true_impostor };

struct Effects {
  Shading shading = Shading::lambert;
  bool texture = true;  // albedo from the attribute maps; off: a uniform light grey
  Outputs outputs;
  glm::vec3 ambient{0.15f};
  // The dithered crossfade between an object's 3-view and billboard tiers and between a
  // character's geometry and billboard: the band's width about the bound (lod.billboard_below,
  // the crowd's geometry bound), as a fraction of it (0.2: from 0.9 to 1.1 times the bound).
  // 0: none, the tier changes at the bound.
  float crossfade = 0;
  // Ambient light scaled by the occlusion baked with the objects' 3-view impostors (`bake
  // --occlusion`; a mesh baked on the fly bakes it): creases and overhangs darken.
  bool occlusion = false;
};

struct Transform {
  glm::vec3 translate{0};
  glm::vec3 rotate_deg{0};  // applied x, then y, then z
  glm::vec3 scale{1};
  glm::mat4 matrix() const;
};

struct SceneObject {
  std::string name;                  // "objects[i]" unless the file names it
  std::filesystem::path impostor;    // empty: baked from `mesh`
  std::string mesh;                  // a file (resolved) or builtin:NAME; empty: none
  BakeParameters bake;               // for a mesh baked on the fly
  int layers = 16;                   // True Impostors layers, for a mesh baked on the fly
  std::vector<glm::mat4> instances;  // object-to-world, transform included; at least one
};

struct RenderSettings {
  Technique technique = Technique::threeview;
  TraceMode mode = TraceMode::cylinder;
  int linear_steps = 10;  // True Impostors: evenly spaced samples per ray and instance
  int binary_steps = 8;   // and the binary search after the first inside
  int max_iterations = 256;
  float min_step = 1.0f;  // texels
  glm::vec4 background{0, 0, 0, 0};
  // With an error budget (a FLIP mean in (0, 1); 0: none), `render` draws with the fastest
  // setting of the study table `study` (a `triview study` CSV; default: the scene's name with
  // .study.csv) whose FLIP mean stays within it.
  double error_budget = 0;
  std::filesystem::path study;
};

// Level of detail for objects: each instance's tier by its projected size, the diameter in
// pixels of its bounding sphere at its centre's depth, or by its LOD weight.
enum class LodMetric { pixels, weight };

struct LevelOfDetail {
  // What the bounds measure: the projected diameter in pixels, or the crowd paper's LOD weight
  // w = (far - z) / far of the instance's centre depth z (1 at the eye, 0 at the far plane).
  LodMetric metric = LodMetric::pixels;
  float splat_below = 0;  // below this, one pixel of the object's mean albedo (0: never)
  bool splats = true;     // false: below splat_below an instance is not drawn at all
  // Below this (and from splat_below up), an object with a mesh is its view-atlas billboard,
  // baked from the mesh with `atlas` (one frame); 0: never.
  float billboard_below = 0;
  AtlasParameters atlas{.slices = 16, .stacks = 8, .frames = 1, .cell = 32, .hemisphere = false};
};

struct Scene {
  std::filesystem::path file;  // where it was read from; relative paths resolve against it
  Camera camera;
  std::vector<DirectionalLight> lights;
  Effects effects;
  std::vector<SceneObject> objects;
  std::optional<CrowdSpec> crowd;  // with or without objects: both are drawn in one frame
  RenderSettings render;
  LevelOfDetail lod;
};

// effects.crossfade where it applies, else 0: objects with a billboard tier, a crowd with near
// geometry.
inline float objects_fade_band(const Scene& scene) {
  return !scene.objects.empty() && scene.lod.billboard_below > 0 ? scene.effects.crossfade : 0;
}
inline float crowd_fade_band(const Scene& scene) {
  return scene.crowd && scene.crowd->tiers == 2 ? scene.effects.crossfade : 0;
}

// Reads and validates a scene; InputError names the file and the field, e.g.
// "scene.json: camera.fov_y: must be in (0, 180), got 190".
Scene read_scene(const std::filesystem::path& path);
Scene parse_scene(const std::string& json, const std::filesystem::path& path);

}  // namespace triview
