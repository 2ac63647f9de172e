// builtin:walker: the project's own skinned walking figure. Eleven bones in a human layout,
// each body part an ellipsoid bound to its bone and blended into the parent bone near the
// joint, so knees, elbows and shoulders bend smoothly; a one-second walk cycle as keyframes.
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bake/mesh/skinned_model.hpp"

namespace triview {
namespace {

enum Bone {
  hips,
  spine,
  head,
  l_thigh,
  l_shin,
  r_thigh,
  r_shin,
  l_arm,
  l_forearm,
  r_arm,
  r_forearm,
  bone_count
};

struct BoneDef {
  int parent;
  glm::vec3 offset;  // from the parent's joint, in the bind pose
};
// Heights in metres of a 1.8 m figure: hips at 0.95, shoulders at 1.5.
constexpr BoneDef kBones[bone_count] = {
    {-1, {0, 0.95f, 0}},        {hips, {0, 0.1f, 0}},      {spine, {0, 0.5f, 0}},
    {hips, {0.1f, 0, 0}},       {l_thigh, {0, -0.45f, 0}}, {hips, {-0.1f, 0, 0}},
    {r_thigh, {0, -0.45f, 0}},  {spine, {0.22f, 0.4f, 0}}, {l_arm, {0, -0.3f, 0}},
    {spine, {-0.22f, 0.4f, 0}}, {r_arm, {0, -0.3f, 0}}};

glm::vec3 bind_position(int bone) {
  glm::vec3 p(0);
  for (int b = bone; b >= 0; b = kBones[b].parent) p += kBones[b].offset;
  return p;
}

// An ellipsoid with semi-axes `radii` centred at `centre` (bind pose), skinned to `bone`;
// vertices above `blend_from` (a height fraction) blend towards the parent bone, up to half.
void add_part(SkinnedModel& model, int bone, glm::vec3 centre, glm::vec3 radii, glm::vec4 color,
              float blend_from = 2.0f) {
  constexpr int nu = 12, nv = 10;
  constexpr float pi = glm::pi<float>();
  Mesh& mesh = model.mesh;
  const auto base = std::uint32_t(mesh.positions.size());
  const int parent = kBones[bone].parent < 0 ? bone : kBones[bone].parent;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const float theta = pi * float(j) / nv, phi = 2 * pi * float(i) / nu;
      const glm::vec3 unit(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      mesh.positions.push_back(centre + radii * unit);
      mesh.normals.push_back(glm::normalize(unit / radii));
      mesh.uvs.emplace_back(float(i) / nu, float(j) / nv);
      mesh.colors.push_back(color);
      const float height = 0.5f * (unit.y + 1);  // 0 at the bottom, 1 at the top
      const float toward_parent =
          height <= blend_from ? 0.0f : 0.5f * std::min(1.0f, (height - blend_from) / (1 - blend_from));
      model.joints.emplace_back(bone, parent, 0, 0);
      model.weights.emplace_back(1 - toward_parent, toward_parent, 0, 0);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = base + j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
      // Facing out: theta grows downwards, phi around +y.
      mesh.triangles.emplace_back(a, d, b);
      mesh.triangles.emplace_back(a, c, d);
      mesh.triangle_material.push_back(0);
      mesh.triangle_material.push_back(0);
    }
}

SkinnedModel::Channel rotation_channel(int bone, glm::vec3 axis, const auto& angle_of_time) {
  SkinnedModel::Channel c;
  c.node = bone;
  c.path = SkinnedModel::Path::rotation;
  constexpr int keys = 16;
  for (int k = 0; k <= keys; ++k) {
    const float t = float(k) / keys;
    const glm::quat q = glm::angleAxis(angle_of_time(t), axis);
    c.times.push_back(t);
    c.values.emplace_back(q.x, q.y, q.z, q.w);
  }
  return c;
}

}  // namespace

SkinnedModel walker_model() {
  SkinnedModel model;
  model.mesh.source = "builtin:walker";
  for (int b = 0; b < bone_count; ++b) {
    SkinnedModel::Node node;
    node.parent = kBones[b].parent;
    node.translation = kBones[b].offset;
    model.nodes.push_back(node);
    model.joint_nodes.push_back(b);
    model.inverse_bind.push_back(glm::translate(glm::mat4(1), -bind_position(b)));
  }
  const glm::vec4 shirt(0.85f, 0.85f, 0.82f, 1), trousers(0.25f, 0.27f, 0.35f, 1),
      skin(0.87f, 0.68f, 0.55f, 1);
  const glm::vec3 neck = bind_position(head);
  add_part(model, spine, bind_position(spine) + glm::vec3(0, 0.22f, 0), {0.19f, 0.3f, 0.12f}, shirt);
  add_part(model, hips, bind_position(hips) + glm::vec3(0, 0.02f, 0), {0.17f, 0.12f, 0.11f}, trousers);
  add_part(model, head, neck + glm::vec3(0, 0.12f, 0), {0.1f, 0.13f, 0.11f}, skin, 0.85f);
  for (int side = 0; side < 2; ++side) {
    const int thigh = side ? r_thigh : l_thigh, shin = side ? r_shin : l_shin;
    const int arm = side ? r_arm : l_arm, forearm = side ? r_forearm : l_forearm;
    add_part(model, thigh, bind_position(thigh) - glm::vec3(0, 0.22f, 0), {0.075f, 0.26f, 0.08f}, trousers,
             0.8f);
    add_part(model, shin, bind_position(shin) - glm::vec3(0, 0.22f, 0), {0.06f, 0.25f, 0.065f}, trousers,
             0.75f);
    add_part(model, shin, bind_position(shin) - glm::vec3(0, 0.45f, -0.06f), {0.055f, 0.03f, 0.11f},
             trousers);
    add_part(model, arm, bind_position(arm) - glm::vec3(0, 0.14f, 0), {0.05f, 0.18f, 0.055f}, shirt, 0.75f);
    add_part(model, forearm, bind_position(forearm) - glm::vec3(0, 0.16f, 0), {0.042f, 0.18f, 0.045f}, skin,
             0.7f);
  }
  model.mesh.materials.push_back(Material{});
  finish_and_validate(model.mesh);

  // The walk cycle, one second: legs swing +-28 degrees, knees bend on the swing, arms swing
  // against the legs, the hips bob twice per cycle.
  constexpr float two_pi = glm::two_pi<float>();
  const glm::vec3 x_axis(1, 0, 0);
  for (int side = 0; side < 2; ++side) {
    const float s = side ? 0.5f : 0.0f;  // the right side half a cycle later
    model.channels.push_back(rotation_channel(side ? r_thigh : l_thigh, x_axis, [s](float t) {
      return -glm::radians(28.0f) * std::sin(two_pi * (t + s));
    }));
    model.channels.push_back(rotation_channel(side ? r_shin : l_shin, x_axis, [s](float t) {
      return glm::radians(45.0f) * std::max(0.0f, std::sin(two_pi * (t + s) + 1.2f));
    }));
    model.channels.push_back(rotation_channel(side ? r_arm : l_arm, x_axis, [s](float t) {
      return glm::radians(24.0f) * std::sin(two_pi * (t + s));
    }));
    model.channels.push_back(rotation_channel(side ? r_forearm : l_forearm, x_axis, [s](float t) {
      return -glm::radians(15.0f) - glm::radians(12.0f) * std::max(0.0f, std::sin(two_pi * (t + s)));
    }));
  }
  SkinnedModel::Channel bob;
  bob.node = hips;
  bob.path = SkinnedModel::Path::translation;
  for (int k = 0; k <= 16; ++k) {
    const float t = float(k) / 16;
    bob.times.push_back(t);
    bob.values.emplace_back(kBones[hips].offset + glm::vec3(0, 0.025f * std::cos(2 * two_pi * t), 0), 0);
  }
  model.channels.push_back(bob);
  model.start = 0;
  model.duration = 1;
  return model;
}

}  // namespace triview
