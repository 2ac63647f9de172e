// `triview bake` and `triview info` from the outside: loaders, bad input, exit codes.
#include <OpenImageIO/strutil.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bake/mesh/mesh_loader.hpp"
#include "bake/mesh/procedural.hpp"
#include "host/core/errors.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

const char* kTetrahedronObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(BakeCli, BakesAndDescribes) {
  const std::string dir = temp_dir("bake-cli");
  write_file(dir + "/tet.obj", kTetrahedronObj);
  Process p = run_triview("bake " + dir + "/tet.obj -o " + dir + "/tet.exr --res 32");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_TRUE(contains(p.output, "4 triangles")) << p.output;
  p = run_triview("info " + dir + "/tet.exr");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* field : {"tet.obj (4 triangles)", "view z      32x32", "silhouette", "memory"})
    EXPECT_TRUE(contains(p.output, field)) << field << " in " << p.output;
}

// Every bad input: one line naming the file, exit 2, no output file.
TEST(BakeCli, BadInputsExitTwoAndLeaveNothing) {
  const std::string dir = temp_dir("bake-bad");
  write_file(dir + "/garbage.obj", "this is not an obj file\n\x01\x02\x03");
  write_file(dir + "/no_triangles.obj", "v 0 0 0\nv 1 0 0\n");
  write_file(dir + "/nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  write_file(
      dir + "/inf.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n");
  write_file(
      dir + "/bad_index.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  write_file(dir + "/broken.gltf", "{ \"asset\": {\"version\": \"2.0\"}, \"meshes\": [ ");
  write_file(dir + "/mesh.stl", "solid x\nendsolid x\n");
  write_file(dir + "/tet.obj", kTetrahedronObj);
  const std::pair<std::string, std::string> cases[] = {
      {"bake " + dir + "/missing.obj", "missing.obj"},
      {"bake " + dir + "/mesh.stl", "unknown mesh format"},
      {"bake " + dir + "/garbage.obj", "garbage.obj"},
      {"bake " + dir + "/no_triangles.obj", "no_triangles.obj"},
      {"bake " + dir + "/nan.obj", "not finite"},
      {"bake " + dir + "/inf.ply", "inf.ply"},
      {"bake " + dir + "/bad_index.ply", "bad_index.ply"},
      {"bake " + dir + "/broken.gltf", "broken.gltf"},
      {"bake builtin:teacup", "unknown built-in mesh"},
      {"bake " + dir + "/tet.obj --res 0", "--res 0"},
      {"bake " + dir + "/tet.obj --res 99999", "--res 99999"},
      {"bake " + dir + "/tet.obj --radius -1", "--radius"},
  };
  for (const auto& [arguments, expected] : cases) {
    const Process p = run_triview(arguments + " -o " + dir + "/out.exr");
    EXPECT_EQ(p.exit_code, 2) << arguments << ": " << p.output;
    EXPECT_TRUE(contains(p.output, expected)) << arguments << ": " << p.output;
    EXPECT_EQ(std::count(p.output.begin(), p.output.end(), '\n'), 1) << arguments << ": " << p.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.exr")) << arguments;
  }
  const Process p = run_triview("info " + dir + "/tet.obj");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp-")) << entry.path();
}

TEST(MeshLoader, PlyAsciiAndBinary) {
  const std::string dir = temp_dir("ply");
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  write_file(dir + "/a.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n2 0 0\n0 3 0\n3 0 1 2\n");
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header;
  const float vertices[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
  binary.append(reinterpret_cast<const char*>(vertices), sizeof vertices);
  const unsigned char count = 3;
  const std::int32_t face[3] = {0, 1, 2};
  binary.append(reinterpret_cast<const char*>(&count), 1);
  binary.append(reinterpret_cast<const char*>(face), sizeof face);
  write_file(dir + "/b.ply", binary);
  for (const char* name : {"/a.ply", "/b.ply"}) {
    const Mesh mesh = load_mesh(dir + name);
    ASSERT_EQ(mesh.triangle_count(), 1u) << name;
    const Bounds bounds = bounds_of(mesh);
    EXPECT_EQ(bounds.max, glm::vec3(2, 3, 0)) << name;
    EXPECT_NEAR(std::abs(mesh.normals[0].z), 1.0f, 1e-6f) << name;  // computed, as the file has none
  }
}

// One triangle (0,0,0) (1,0,0) (0,1,0), in a node translated by (10, 0, 0) and scaled by 2,
// itself the child of a node translated by (0, 5, 0); `buffer` is the glTF buffer object.
std::string triangle_gltf(const std::string& buffer) {
  return R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"translation": [0, 5, 0], "children": [1]},
              {"translation": [10, 0, 0], "scale": [2, 2, 2], "mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [)" +
         buffer + R"(],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}]
  })";
}

std::string triangle_positions() {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(positions), sizeof positions);
}

// A GLB container: 12-byte header, then a JSON and a BIN chunk, each padded to 4 bytes.
std::string glb(std::string json, std::string bin) {
  json.resize((json.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  std::string out;
  auto u32 = [&out](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  u32(2);
  u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  u32(std::uint32_t(json.size()));
  out += "JSON";
  out += json;
  u32(std::uint32_t(bin.size()));
  out += std::string("BIN\0", 4);
  out += bin;
  return out;
}

void expect_transformed_triangle(const Mesh& mesh) {
  ASSERT_EQ(mesh.triangle_count(), 1u);
  EXPECT_EQ(mesh.positions[0], glm::vec3(10, 5, 0));
  EXPECT_EQ(mesh.positions[1], glm::vec3(12, 5, 0));
  EXPECT_EQ(mesh.positions[2], glm::vec3(10, 7, 0));
}

TEST(MeshLoader, GltfWithExternalBufferAppliesNodeTransforms) {
  const std::string dir = temp_dir("gltf-external");
  write_file(dir + "/tri.bin", triangle_positions());
  write_file(dir + "/tri.gltf", triangle_gltf(R"({"uri": "tri.bin", "byteLength": 36})"));
  expect_transformed_triangle(load_mesh(dir + "/tri.gltf"));
}

TEST(MeshLoader, GltfWithEmbeddedBuffer) {
  const std::string dir = temp_dir("gltf-embedded");
  write_file(dir + "/tri.gltf",
             triangle_gltf(R"({"uri": "data:application/octet-stream;base64,)" +
                           OIIO::Strutil::base64_encode(triangle_positions()) + R"(", "byteLength": 36})"));
  expect_transformed_triangle(load_mesh(dir + "/tri.gltf"));
}

TEST(MeshLoader, BinaryGlb) {
  const std::string dir = temp_dir("glb");
  write_file(dir + "/tri.glb", glb(triangle_gltf(R"({"byteLength": 36})"), triangle_positions()));
  expect_transformed_triangle(load_mesh(dir + "/tri.glb"));
  // And a truncated one is refused with its name.
  write_file(dir + "/cut.glb", read_file(dir + "/tri.glb").substr(0, 40));
  try {
    load_mesh(dir + "/cut.glb");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "cut.glb")) << e.what();
  }
}

// Computed normals are smooth across a texture seam and sharp across a crease.
TEST(MeshLoader, ComputedNormalsSmoothSeamsKeepCreases) {
  const std::string dir = temp_dir("normals");
  // A shallow roof of two triangles (7 degrees between them) whose shared edge is a uv seam:
  // one normal on the ridge.
  write_file(dir + "/roof.obj",
             "v 0 0 0\nv 1 0 0.0625\nv 1 1 0.0625\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0\nvt 0.5 1\n"
             "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 2/5 5/2 6/3\nf 2/5 6/3 3/6\n");
  Mesh roof = load_mesh(dir + "/roof.obj");
  std::vector<glm::vec3> ridge;
  for (std::size_t i = 0; i < roof.vertex_count(); ++i)
    if (roof.positions[i] == glm::vec3(1, 0, 0.0625f)) ridge.push_back(roof.normals[i]);
  ASSERT_GE(ridge.size(), 2u) << "the seam should split the ridge vertex";
  const glm::vec3 left = glm::normalize(glm::vec3(-0.0625f, 0, 1)),
                  right = glm::normalize(glm::vec3(0.0625f, 0, 1));
  for (const glm::vec3& n : ridge) {
    EXPECT_NEAR(glm::length(n - ridge[0]), 0.0f, 1e-6f);  // one normal across the seam
    EXPECT_GT(glm::dot(n, left), glm::dot(left, right));  // between the two slopes
    EXPECT_GT(glm::dot(n, right), glm::dot(left, right));
  }
  // A cube's corners keep three distinct face normals.
  write_file(dir + "/cube.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
             "vn 0 0 0\n"  // present but unusable: computed instead
             "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\n"
             "f 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n");
  const Mesh cube = load_mesh(dir + "/cube.obj");
  for (std::size_t t = 0; t < cube.triangle_count(); ++t) {
    const glm::uvec3 tri = cube.triangles[t];
    const glm::vec3 face = glm::normalize(glm::cross(cube.positions[tri.y] - cube.positions[tri.x],
                                                     cube.positions[tri.z] - cube.positions[tri.x]));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(glm::dot(cube.normals[tri[k]], face), 1.0f, 1e-5f) << "triangle " << t;
  }
}

// Diffuse textures come with the mesh: an OBJ's MTL map and a glTF's external image.
TEST(MeshLoader, TexturesLoad) {
  for (const char* name : {"spot/spot.obj", "CesiumMan.gltf"}) {
    const std::filesystem::path file = std::filesystem::path(TRIVIEW_SHARED_MODELS) / name;
    if (!std::filesystem::exists(file))
      GTEST_SKIP() << file << " is absent: the shared test models are not beside this checkout";
    const Mesh mesh = load_mesh(file);
    ASSERT_EQ(mesh.textures.size(), 1u) << name;
    EXPECT_GT(mesh.textures[0].width, 0) << name;
    EXPECT_EQ(mesh.materials[mesh.triangle_material[0]].texture, 0) << name;
  }
}

}  // namespace
}  // namespace triview::test

namespace triview::test {
namespace {

// Every built-in mesh is closed and wound outward (positive signed volume), and its vertex
// normals point the way its triangles face.
TEST(ProceduralMesh, OutwardWindingAndNormals) {
  for (const std::string& name : procedural_names()) {
    const Mesh mesh = procedural_mesh(name);
    double volume = 0;
    int facing = 0, faces = 0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const glm::uvec3 tri = mesh.triangles[t];
      const glm::dvec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
      volume += glm::dot(a, glm::cross(b, c)) / 6;
      const glm::dvec3 face = glm::cross(b - a, c - a);
      // Slivers (a pole's zero-area triangles, up to rounding) face nowhere in particular.
      if (glm::length(face) < 1e-6 * (glm::dot(b - a, b - a) + glm::dot(c - a, c - a))) continue;
      ++faces;
      facing += glm::dot(glm::dvec3(mesh.normal(t, glm::vec3(1.0f / 3))), face) > 0;
    }
    EXPECT_GT(volume, 0) << name << " is wound inward";
    EXPECT_EQ(facing, faces) << name << ": vertex normals against the winding";
  }
}

}  // namespace
}  // namespace triview::test
