// The PLY reader against Assimp's, the reader the project used before it had its own: the same
// files, in every layout and with every attribute, must give the same triangles corner for
// corner. And the files that broke the old check-then-Assimp pair, refused by name.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <bit>
#include <cstring>
#include <random>

#include "bake/mesh/mesh_loader.hpp"
#include "bake/mesh/ply_reader.hpp"
#include "host/core/errors.hpp"
#include "host/core/memory_budget.hpp"
#include "tests/test_support.hpp"

namespace triview::test {
namespace {

// One value of a PLY scalar type, as text or as bytes in the file's order.
struct Writer {
  std::string format;  // ascii, binary_little_endian or binary_big_endian
  std::string body;

  void put(const std::string& type, double x) {
    if (format == "ascii") {
      char text[64];
      std::snprintf(text, sizeof text, "%.9g ", x);
      body += text;
      return;
    }
    std::uint64_t raw = 0;
    int size = 0;
    if (type == "float") {
      raw = std::bit_cast<std::uint32_t>(float(x)), size = 4;
    } else if (type == "double") {
      raw = std::bit_cast<std::uint64_t>(x), size = 8;
    } else if (type == "uchar") {
      raw = std::uint8_t(x), size = 1;
    } else if (type == "ushort") {
      raw = std::uint16_t(x), size = 2;
    } else if (type == "int") {
      raw = std::uint32_t(std::int32_t(x)), size = 4;
    } else {
      raw = std::uint32_t(x), size = 4;  // uint
    }
    for (int k = 0; k < size; ++k) {
      const int shift = format == "binary_big_endian" ? 8 * (size - 1 - k) : 8 * k;
      body += char((raw >> shift) & 0xff);
    }
  }
  void end_element() {
    if (format == "ascii") body += "\n";
  }
};

// A grid of `n` x `n` vertices in the plane z = 0 with jittered positions, normals, colours and texture
// coordinates; faces alternate between one convex quad and its two triangles.
struct PlyLayout {
  std::string format, position = "float", color = "uchar", count = "uchar", index = "int";
  bool alpha = false;
};

std::string grid_ply(const PlyLayout& layout, int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2), unit(0.0, 1.0);
  const double color_max = layout.color == "uchar" ? 255 : layout.color == "ushort" ? 65535 : 1;
  Writer w{layout.format, ""};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      w.put(layout.position, i + jitter(random));
      w.put(layout.position, j + jitter(random));
      w.put(layout.position, 0.0);  // planar: Assimp fans a bent quad from a corner of its choosing
      const double nx = jitter(random), ny = jitter(random), nz = 1.0 / std::sqrt(1 + nx * nx + ny * ny);
      w.put("float", nx * nz), w.put("float", ny * nz), w.put("float", nz);
      for (int c = 0; c < (layout.alpha ? 4 : 3); ++c)
        w.put(layout.color, color_max == 1 ? unit(random) : std::floor(unit(random) * color_max));
      w.put("float", unit(random)), w.put("float", unit(random));
      w.end_element();
    }
  int faces = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const double a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      if ((i + j) % 2 == 0) {
        w.put(layout.count, 4), w.put(layout.index, a), w.put(layout.index, b), w.put(layout.index, c);
        w.put(layout.index, d), w.end_element(), faces += 1;
      } else {
        w.put(layout.count, 3), w.put(layout.index, a), w.put(layout.index, b), w.put(layout.index, c);
        w.end_element();
        w.put(layout.count, 3), w.put(layout.index, a), w.put(layout.index, c), w.put(layout.index, d);
        w.end_element(), faces += 2;
      }
    }
  std::string header =
      "ply\nformat " + layout.format + " 1.0\ncomment grid\nelement vertex " + std::to_string(n * n) + "\n";
  for (const char* axis : {"x", "y", "z"}) header += "property " + layout.position + " " + axis + "\n";
  for (const char* axis : {"nx", "ny", "nz"}) header += std::string("property float ") + axis + "\n";
  for (const char* channel : {"red", "green", "blue", "alpha"})
    if (layout.alpha || std::string(channel) != "alpha")
      header += "property " + layout.color + " " + channel + "\n";
  header += "property float s\nproperty float t\nelement face " + std::to_string(faces) + "\nproperty list " +
            layout.count + " " + layout.index + " vertex_indices\nend_header\n";
  return header + w.body;
}

// The triangles Assimp reads, with the flags the project's loader gave it for PLY files.
const aiMesh* assimp_mesh(Assimp::Importer& importer, const std::string& path) {
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_FlipUVs |
                                                     aiProcess_ValidateDataStructure);
  if (!scene || scene->mNumMeshes != 1) return nullptr;
  return scene->mMeshes[0];
}

TEST(PlyReader, MatchesAssimpCornerForCornerInEveryLayout) {
  const std::string dir = temp_dir("ply-layouts");
  const PlyLayout layouts[] = {
      {"ascii"},
      {"binary_little_endian"},
      {"binary_big_endian"},
      {"ascii", "double", "ushort", "ushort", "uint", true},
      {"binary_little_endian", "double", "float", "ushort", "uint", true},
      {"binary_big_endian", "float", "ushort", "uchar", "uint", false},
  };
  int file = 0;
  for (const PlyLayout& layout : layouts) {
    const std::string path = dir + "/grid" + std::to_string(file++) + ".ply";
    write_file(path, grid_ply(layout, 7, 11 + file));
    SCOPED_TRACE(path + " (" + layout.format + ", " + layout.position + " positions, " + layout.color +
                 " colours)");
    const Mesh mesh = read_ply(read_file(path), path);
    Assimp::Importer importer;
    const aiMesh* reference = assimp_mesh(importer, path);
    ASSERT_NE(reference, nullptr) << importer.GetErrorString();
    ASSERT_EQ(mesh.triangles.size(), reference->mNumFaces);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.colors.size(), mesh.positions.size());
    ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
    ASSERT_TRUE(reference->mNormals && reference->mColors[0] && reference->mTextureCoords[0]);
    int differences[4] = {};
    const float tolerance = 1e-6f;
    auto position = [&](std::uint32_t v) {
      const aiVector3D p = reference->mVertices[v];
      return glm::vec3(p.x, p.y, p.z);
    };
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      // Assimp may start a triangle at another corner: the same triangle, facing the same way.
      const aiFace& face = reference->mFaces[t];
      int turn = 0;
      for (int r = 0; r < 3; ++r)
        if (glm::distance(mesh.positions[mesh.triangles[t][0]], position(face.mIndices[r])) <= tolerance)
          turn = r;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t ours = mesh.triangles[t][k], theirs = face.mIndices[(k + turn) % 3];
        const aiVector3D n = reference->mNormals[theirs], uv = reference->mTextureCoords[0][theirs];
        const aiColor4D c = reference->mColors[0][theirs];
        differences[0] += glm::distance(mesh.positions[ours], position(theirs)) > tolerance;
        differences[1] += glm::distance(mesh.normals[ours], glm::vec3(n.x, n.y, n.z)) > tolerance;
        differences[2] += glm::distance(mesh.colors[ours], glm::vec4(c.r, c.g, c.b, c.a)) > tolerance;
        differences[3] += glm::distance(mesh.uvs[ours], glm::vec2(uv.x, uv.y)) > tolerance;
      }
    }
    EXPECT_EQ(differences[0], 0) << "positions";
    EXPECT_EQ(differences[1], 0) << "normals";
    EXPECT_EQ(differences[2], 0) << "colours";
    EXPECT_EQ(differences[3], 0) << "texture coordinates";
  }
}

// A polygon is a fan about its first corner; vertices no face uses stay (the bounds skip them).
TEST(PlyReader, PolygonsAreFansAboutTheirFirstCorner) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n9 9 9\n5 0 1 2 3 4\n";
  const Mesh mesh = read_ply(ply, "pentagon.ply");
  ASSERT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(mesh.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(mesh.triangles[2], glm::uvec3(0, 3, 4));
  EXPECT_EQ(mesh.positions.size(), 6u);
  EXPECT_TRUE(mesh.normals.empty() && mesh.colors.empty() && mesh.uvs.empty());
}

void expect_ply_refused(const std::string& bytes, const std::string& part) {
  try {
    read_ply(bytes, "hostile.ply");
    ADD_FAILURE() << "expected InputError mentioning '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "hostile.ply: ")) << e.what();
    EXPECT_TRUE(contains(e.what(), part)) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

const std::string kTriangleHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "property float red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

// Found by fuzzing (fuzz_ply): a NUL inside a property name. The check read one header, Assimp
// another, and its triangulation asserted on faces it had not expected.
TEST(HostilePly, ControlCharacterInTheHeaderIsRefused) {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar \t";
  header += '\0';
  header += "red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_ply_refused(header + std::string(3 * 13 + 13, '\0'), "control character (byte 0)");
}

TEST(HostilePly, ValuesThatAreNotNumbersAreRefused) {
  expect_ply_refused(kTriangleHeader + "0 0 0 1\n1 0 0 1\n0 1 zero 1\n3 0 1 2\n",
                     "vertex 2 has z 'zero', not a number");
  expect_ply_refused(kTriangleHeader + "0 0 0 1\n1 0 0 1\n0 1 0 1e400\n3 0 1 2\n",
                     "vertex 2 has red '1e400', beyond the range of a double");
  expect_ply_refused(kTriangleHeader + "0 0 0 1\n1 0 0 nan\n0 1 0 1\n3 0 1 2\n",
                     "vertex 1 has a red that is not finite");
  expect_ply_refused(kTriangleHeader + "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1.5 2\n",
                     "face 0 uses vertex 1.5 but there are 3");
}

TEST(HostilePly, AnElementDeclaredTwiceIsRefused) {
  expect_ply_refused(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "element vertex 1\nproperty float x\nend_header\n0 0 0\n0\n",
      "element vertex is declared twice");
}

// Faces of 255 corners make 253 triangles from 1,021 bytes: the triangles are counted against
// the budget before any is stored.
TEST(HostilePly, PolygonsPastTheMemoryBudgetAreRefusedBeforeTheyAreStored) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1000\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float vertices[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(vertices), sizeof vertices);
  for (int f = 0; f < 1000; ++f) {
    ply += char(255);
    for (int k = 0; k < 255; ++k) {
      const std::int32_t index = k % 3;
      ply.append(reinterpret_cast<const char*>(&index), 4);
    }
  }
  const std::uint64_t budget = memory_budget();
  set_memory_budget(1 << 20);  // 253,000 triangles of 16 bytes do not fit 1 MiB
  expect_ply_refused(ply, "the mesh's triangles");
  set_memory_budget(budget);
  EXPECT_EQ(read_ply(ply, "hostile.ply").triangles.size(), 253000u);
}

}  // namespace
}  // namespace triview::test
