// Writes the fuzz targets' seed corpora: small valid inputs of every kind, made the way the
// project's tests make theirs (the same glTF builder, the same PLY layouts) and by the
// project's own file writers. Usage: fuzz_make_seeds DIR (creates DIR/TARGET/ for each target).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/mesh/skinned_model.hpp"
#include "bake/true_impostor_file.hpp"
#include "tests/gltf_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace triview;

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string triangle_gltf() {
  test::GltfBuilder b;
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> uvs = {0, 0, 1, 0, 0, 1};
  const std::vector<std::uint16_t> indices = {0, 1, 2};
  b.add(positions, test::kFloat, "VEC3", 3);
  b.add(normals, test::kFloat, "VEC3", 3);
  b.add(uvs, test::kFloat, "VEC2", 2);
  b.add(indices, test::kUnsignedShort, "SCALAR", 1);
  return b.json(
      R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"translation": [0, 5, 0], "children": [1]},)"
      R"( {"scale": [2, 2, 2], "mesh": 0}], "materials": [{"pbrMetallicRoughness": {"baseColorFactor": )"
      R"([1, 0.5, 0.25, 1]}}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, )"
      R"("TEXCOORD_0": 2}, "indices": 3, "material": 0}]}])");
}

std::string animated_tetrahedron() {
  test::GltfBuilder b;
  const std::vector<float> times = {0, 0.5f, 1};
  const std::vector<float> rotations = {0, 0, 0, 1, 0, 0.7071f, 0, 0.7071f, 0, 0, 0, 1};
  const std::vector<float> bind = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0,  1,   // the joint
                                   1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1};  // the tip, at z = 1
  b.add(times, test::kFloat, "SCALAR", 1);
  b.add(rotations, test::kFloat, "VEC4", 4);
  b.add(bind, test::kFloat, "MAT4", 16);
  return test::skinned_tetrahedron(
      R"([{"name": "joint", "children": [2]}, {"mesh": 0, "skin": 0}, {"name": "tip"}])",
      R"([{"joints": [0, 2], "inverseBindMatrices": 2}])",
      R"(, "animations": [{"name": "spin", "channels": [{"sampler": 0, "target": )"
      R"({"node": 0, "path": "rotation"}}], "samplers": [{"input": 0, "output": 1, )"
      R"("interpolation": "LINEAR"}]}])",
      b);
}

std::string ply(bool binary) {
  const std::string header =
      std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
      " 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  if (!binary)
    return header +
           "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1 9 9 9\n3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3 1\n";
  std::string out = header;
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& v : p) {
    out.append(reinterpret_cast<const char*>(v), sizeof v);
    out += std::string{char(200), char(100), char(50)};
  }
  const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : faces) {
    out += char(3);
    out.append(reinterpret_cast<const char*>(f), sizeof f);
  }
  return out;
}

// A 3-view impostor of the unit box, 4 texels a side, its centre texels covered.
Impostor small_impostor() {
  Impostor imp;
  imp.box = Bounds{glm::vec3(0), glm::vec3(1)};
  imp.h = 0.25f;
  imp.parameters.resolution = 4;
  imp.source = "seed";
  imp.source_triangles = 12;
  for (ImpostorView& view : imp.views) {
    view.width = view.height = 4;
    const std::size_t n = view.texels();
    view.near.assign(n, imp.box.max[view.axis_d]);
    view.far.assign(n, imp.box.min[view.axis_d]);
    view.dist.assign(n, 0.25f);
    view.cyl_front.assign(n, 0), view.cyl_back.assign(n, 0);
    for (std::size_t t : {5u, 6u, 9u, 10u}) view.near[t] = 0.25f, view.far[t] = 0.75f, view.dist[t] = 0;
    view.front.normal.assign(n, glm::vec3(0, 0, 1)), view.back.normal.assign(n, glm::vec3(0, 0, -1));
    view.front.albedo.assign(n, glm::vec4(0.5f)), view.back.albedo.assign(n, glm::vec4(0.5f));
  }
  return imp;
}

TrueImpostor small_true_impostor() {
  TrueImpostor imp;
  imp.box = Bounds{glm::vec3(0), glm::vec3(1)};
  imp.h = 0.25f;
  imp.parameters.resolution = 4;
  imp.parameters.layers = 4;
  imp.width = imp.height = 4;
  imp.source = "seed";
  imp.source_triangles = 12;
  const std::size_t n = imp.texels() * 4;
  imp.depth.resize(n);
  for (std::size_t i = 0; i < n; i += 2)
    imp.depth[i] = TrueImpostor::kEmptyEnter, imp.depth[i + 1] = TrueImpostor::kEmptyLeave;
  imp.depth[5 * 4] = 0.25f, imp.depth[5 * 4 + 1] = 0.75f;
  imp.normal.assign(n, glm::vec3(0, 0, 1));
  imp.albedo.assign(n, glm::vec4(0));
  return imp;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* target : {"impostor", "true_impostor", "atlas", "atlas_png"})
    fs::create_directories(dir / target);
  const std::string triangle = triangle_gltf(), animated = animated_tetrahedron(),
                    skinned = test::skinned_tetrahedron();
  write(dir / "gltf/triangle.gltf", triangle);
  write(dir / "gltf/skinned.gltf", skinned);
  write(dir / "glb/triangle.glb", test::glb_file(triangle));
  write(dir / "glb/animated.glb", test::glb_file(animated));
  write(dir / "skinned/animated.gltf", animated);
  write(dir / "skinned/skinned.gltf", skinned);
  write(dir / "skinned_glb/animated.glb", test::glb_file(animated));
  write(dir / "ply/ascii.ply", ply(false));
  write(dir / "ply/binary.ply", ply(true));
  write(dir / "obj/tet.obj",
        "# a tetrahedron\nmtllib tet.mtl\no tet\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "vn 0 0 -1\nusemtl red\nf 1/1/1 3/3/1 2/2/1\nf 1/1 2/2 4/3\nf 1 4 3\nf 2 3 4\n");
  write_impostor(dir / "impostor/small.exr", small_impostor());
  Impostor occluded = small_impostor();  // with the optional occlusion channels
  for (ImpostorView& view : occluded.views)
    view.front.occlusion.assign(view.texels(), 0.75f), view.back.occlusion.assign(view.texels(), 1.0f);
  write_impostor(dir / "impostor/occluded.exr", occluded);
  write_true_impostor(dir / "true_impostor/small.exr", small_true_impostor());
  AtlasParameters p;
  p.slices = 3, p.stacks = 2, p.frames = 2, p.cell = 4;
  const SkinnedModel walker = walker_model();
  const BillboardAtlas atlas =
      bake_billboard_atlas(pose_cycle(walker, p.frames, 1.8f), p, walker.duration, "walker");
  write_billboard_atlas(dir / "atlas/small.exr", atlas);
  write_billboard_atlas(dir / "atlas_png/small.png", atlas);
  write(
      dir / "scene/objects.json",
      R"({"camera": {"position": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": 64,)"
      R"( "height": 48, "near": 0.1, "far": 100}, "lights": [{"type": "directional", "direction": [-1, -1, -1],)"
      R"( "color": [1, 1, 1]}], "effects": {"shading": "phong", "texture": true, "outputs": ["color", "depth"],)"
      R"( "ambient": [0.1, 0.1, 0.1], "occlusion": true}, "objects": [{"name": "a", "mesh":)"
      R"( "builtin:torus", "bake": {"res": 32,)"
      R"( "radius": 2, "epsilon": 0.001, "cube": false}, "transform": {"translate": [1, 0, 0], "rotate_deg":)"
      R"( [0, 90, 0], "scale": 2}, "instances": {"grid": {"count": [2, 1, 2], "spacing": [3, 3, 3]}}},)"
      R"( {"impostor": "x.exr", "instances": {"random": {"count": 3, "seed": 7, "min": [-1, 0, -1], "max": [1, 0, 1]}}}],)"
      R"( "render": {"technique": "threeview", "mode": "cdf", "max_iterations": 64, "min_step": 0.5,)"
      R"( "background": [0, 0, 0, 1]}})");
  write(
      dir / "scene/true_impostor.json",
      R"({"objects": [{"mesh": "builtin:sphere", "bake": {"layers": 8}}], "render": {"technique": "true_impostor",)"
      R"( "linear_steps": 16, "binary_steps": 4}})");
  write(
      dir / "scene/crowd_inline.json",
      R"({"crowd": {"count": 100, "area": {"min": [-10, -10], "max": [10, 10]}, "seed": 3, "color": true, "behavior":)"
      R"( "walk", "model": "builtin:walker", "animate": true, "animation": 0, "height": 1.8, "speed": 1.4, "fps": 30,)"
      R"( "lod": {"tiers": 2, "threshold": 0.9, "visibility": 0.1, "magnification": 1, "map_size": 64},)"
      R"( "ground": [0.3, 0.3, 0.3], "atlas": {"slices": 8, "stacks": 4, "frames": 4, "cell": 16}}})");
  write(dir / "batch/range.txt", "0-99\n1/4\nout/f_%04d.png");
  write(dir / "batch/single.txt", "7\n\nf%d.exr");
  write(dir / "batch/wide.txt", "0-999999999\n3/7\nframes/%099d.png");
  return 0;
}
