#pragma once
// Skinned, animated models evaluated on the CPU: glTF skins and animations (through tinygltf)
// and the project's own walking figure (builtin:walker), one representation for both. A model
// without skin or animation is a skinned model with no joints: every pose is its mesh.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"

namespace triview {

struct SkinnedModel {
  struct Node {
    int parent = -1;
    glm::vec3 translation{0};
    glm::quat rotation{1, 0, 0, 0};
    glm::vec3 scale{1};
  };
  enum class Path { translation, rotation, scale };
  struct Channel {
    int node = 0;
    Path path = Path::rotation;
    bool step = false;         // STEP interpolation; else LINEAR (slerp for rotations)
    std::vector<float> times;  // ascending
    std::vector<glm::vec4> values;
  };

  Mesh mesh;                       // bind pose, with materials and textures
  std::vector<glm::uvec4> joints;  // per vertex: four indices into joint_nodes
  std::vector<glm::vec4> weights;  // per vertex: summing to 1
  std::vector<Node> nodes;         // rest transforms, parents before children
  std::vector<int> joint_nodes;
  std::vector<glm::mat4> inverse_bind;  // per joint
  std::vector<Channel> channels;
  float start = 0, duration = 0;  // the animation's time range; duration 0: none

  bool skinned() const { return !joint_nodes.empty(); }
  bool animated() const { return duration > 0 && !channels.empty(); }
  // The mesh posed at `time` seconds into the animation (wrapping), normals re-derived from
  // the skinning matrices.
  Mesh pose(float time) const;
};

// builtin:walker, a .gltf or .glb with skins and animations, or any other mesh (static). Every
// skin's meshes are posed together; `animation` names the one to play (its name or its index
// as digits; empty: the first; an unknown one is an InputError naming `field` and listing
// them). Throws InputError naming the file.
SkinnedModel load_skinned_model(const std::string& source, const std::string& animation = "",
                                const std::string& field = "animation");

// The project's procedural walking figure: eleven bones and a one-second walk cycle.
SkinnedModel walker_model();

// `frames` poses evenly over one animation cycle (all the same pose when not animated), scaled
// uniformly so the first is `height` tall, standing on y = 0 and centred on the y axis.
std::vector<Mesh> pose_cycle(const SkinnedModel& model, int frames, float height);

}  // namespace triview
