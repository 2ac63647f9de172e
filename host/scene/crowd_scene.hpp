#pragma once
// The scene file's `crowd`: how many characters, where, how they move and look, and the
// levels of detail they are drawn with. See README.md, "Crowds".
#include <filesystem>
#include <glm/glm.hpp>
#include <string>

namespace triview {

class Field;

enum class CrowdBehavior { stand, spin, walk };  // values match CROWD_BEHAVIOR_*

struct CrowdAtlasSettings {
  std::filesystem::path file;  // a `triview bake --billboard` atlas; empty: baked from the model
  int slices = 16;
  int stacks = 8;
  int frames = 8;
  int cell = 32;  // texels per view side
  bool hemisphere = false;
};

struct CrowdSpec {
  long long count = 1024;
  glm::vec2 area_min{-50, -50};  // on the ground plane: x, z
  glm::vec2 area_max{50, 50};
  unsigned seed = 1;
  bool color = true;  // per-character tint
  CrowdBehavior behavior = CrowdBehavior::spin;
  std::string model = "builtin:walker";  // a file (resolved against the scene) or builtin:walker
  bool animate = true;                   // false: every character holds the first frame
  std::string animation;                 // the model's animation to play: a name or index; empty: the first
  float height = 1.8f;                   // the model is scaled to this height
  glm::vec2 scale{1, 1};                 // each character's size over that: in [min, max]
  float speed = 1.4f;                    // walk: units per second
  float fps = 30;                        // frames per second of scene time
  int tiers = 2;                         // 1: impostors only; 2: impostors and near geometry
  float threshold = 0.95f;               // LOD weight above which a character is geometry
  float visibility = 0;                  // LOD weight at or below which it is culled
  float magnification = 1;  // geometry only where an impostor texel would cover more pixels; 0: off
  int lod_size = 512;       // LOD map texels per side
  bool ground = true;
  glm::vec3 ground_color{0.35f, 0.36f, 0.33f};
  CrowdAtlasSettings atlas;

  bool moves() const { return behavior != CrowdBehavior::stand; }
  bool updates() const { return moves() || animate; }    // else no update pass runs
  bool scaled() const { return scale != glm::vec2(1); }  // else CROWD_SCALE=0
};

// Reads `crowd` (f is that field); paths resolve against `base`.
CrowdSpec read_crowd(const Field& f, const std::filesystem::path& base);

}  // namespace triview
