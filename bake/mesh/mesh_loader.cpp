#include "bake/mesh/mesh_loader.hpp"

#include <OpenImageIO/imageio.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "bake/mesh/asset_folder.hpp"
#include "bake/mesh/gltf_read.hpp"
#include "bake/mesh/ply_reader.hpp"
#include "host/core/errors.hpp"
#include "host/core/file_extension.hpp"
#include "host/core/image_header.hpp"
#include "host/core/input_file.hpp"
#include "host/core/memory_budget.hpp"

namespace triview {
namespace {

// ---- glTF ------------------------------------------------------------------------------

void append_gltf_node(const tinygltf::Model& model, int node_index, const glm::mat4& parent, Mesh& mesh,
                      const std::string& file, int depth) {
  if (depth > 64) throw InputError(file + ": node hierarchy deeper than 64");
  const tinygltf::Node& node = model.nodes.at(node_index);
  const glm::mat4 world = parent * node_matrix(node, file);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
  if (node.mesh >= 0) {
    for (const tinygltf::Primitive& primitive : model.meshes.at(node.mesh).primitives) {
      if (primitive.mode != -1 && primitive.mode != TINYGLTF_MODE_TRIANGLES) continue;
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end()) continue;
      const auto base = std::uint32_t(mesh.positions.size());
      const auto positions = read_floats<3>(model, position->second, file);
      check_mesh_budget(mesh, positions.size(), 0, file);
      for (const glm::vec3& p : positions) mesh.positions.push_back(glm::vec3(world * glm::vec4(p, 1)));
      auto attribute = [&](const char* name) {
        auto it = primitive.attributes.find(name);
        return it == primitive.attributes.end() ? -1 : it->second;
      };
      if (int n = attribute("NORMAL"); n >= 0)
        for (const glm::vec3& v : read_floats<3>(model, n, file)) mesh.normals.push_back(normal_matrix * v);
      else
        mesh.normals.resize(mesh.positions.size(), glm::vec3(0));
      if (int t = attribute("TEXCOORD_0"); t >= 0)
        for (const glm::vec2& v : read_floats<2>(model, t, file)) mesh.uvs.push_back(v);
      else
        mesh.uvs.resize(mesh.positions.size(), glm::vec2(0));
      if (int c = attribute("COLOR_0"); c >= 0) {
        const bool rgb = model.accessors.at(c).type == TINYGLTF_TYPE_VEC3;
        for (glm::vec4 v : read_floats<4>(model, c, file))
          mesh.colors.push_back(rgb ? glm::vec4(glm::vec3(v), 1) : v);
      } else {
        mesh.colors.resize(mesh.positions.size(), glm::vec4(1));
      }
      if (mesh.normals.size() != mesh.positions.size() || mesh.uvs.size() != mesh.positions.size() ||
          mesh.colors.size() != mesh.positions.size())
        throw InputError(file + ": mesh " + std::to_string(node.mesh) +
                         " has attributes of different lengths");

      std::vector<std::uint32_t> indices;
      if (primitive.indices >= 0) {
        indices = read_indices(model, primitive.indices, file);
      } else {
        indices.resize(positions.size());
        for (std::uint32_t i = 0; i < indices.size(); ++i) indices[i] = i;
      }
      const int material = primitive.material >= 0 ? primitive.material : 0;
      check_mesh_budget(mesh, 0, indices.size() / 3, file);
      for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        for (int k = 0; k < 3; ++k)
          if (indices[i + k] >= positions.size())
            throw InputError(file + ": mesh " + std::to_string(node.mesh) + " index " +
                             std::to_string(indices[i + k]) + " is out of range (the primitive has " +
                             std::to_string(positions.size()) + " vertices)");
        mesh.triangles.emplace_back(base + indices[i], base + indices[i + 1], base + indices[i + 2]);
        mesh.triangle_material.push_back(material);
      }
    }
  }
  for (int child : node.children) append_gltf_node(model, child, world, mesh, file, depth + 1);
}

Mesh load_gltf(const std::filesystem::path& path, bool binary) {
  const std::string file = path.string();
  const tinygltf::Model model = read_gltf_model(file, binary);
  Mesh mesh;
  mesh.source = path.filename().string();
  read_materials(model, mesh);
  try {
    // Trees, each node reached once: a node listed twice as a child would double the paths
    // below it at every level.
    const std::vector<int> parents = node_parents(model, file);
    for (int n : root_nodes(model, parents, file)) append_gltf_node(model, n, glm::mat4(1), mesh, file, 0);
  } catch (const std::out_of_range&) {
    throw InputError(file + ": a node, mesh, accessor or buffer index is out of range");
  }
  return mesh;
}

// ---- OBJ through Assimp -----------------------------------------------------------------

Texture load_texture_file(const std::filesystem::path& path, const std::string& model_file) {
  ImageFormat format = ImageFormat::other;
  try {
    format = check_image_file(path);  // PNG chunks and EXR headers must fit the file
  } catch (const InputError& e) {
    throw InputError(model_file + ": texture " + e.what());
  }
  auto in = open_image(path, format);
  if (!in) throw InputError(model_file + ": cannot read texture " + path.string());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1)
    throw InputError(model_file + ": texture " + path.string() + " has no pixels");
  // The header's size is checked before anything is made for it: the decoded floats and the
  // texture's RGBA texels.
  const std::uint64_t texels = std::uint64_t(spec.width) * std::uint64_t(spec.height);
  check_budget(texels, sizeof(float) * std::uint64_t(spec.nchannels) + sizeof(glm::vec4),
               model_file + ": texture " + path.string() + " (" + std::to_string(spec.width) + "x" +
                   std::to_string(spec.height) + ")");
  std::vector<float> pixels(texels * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw InputError(model_file + ": cannot decode texture " + path.string());
  Texture texture;
  texture.width = spec.width;
  texture.height = spec.height;
  texture.texels.resize(std::size_t(spec.width) * spec.height);
  const int c = spec.nchannels;
  for (std::size_t i = 0; i < texture.texels.size(); ++i) {
    const float* p = pixels.data() + i * c;
    texture.texels[i] = glm::vec4(p[0], c > 1 ? p[1] : p[0], c > 2 ? p[2] : p[0], c > 3 ? p[3] : 1.0f);
  }
  return texture;
}

// Assimp's file access through the bounded reader's checks: an OBJ's mtllib naming a FIFO or
// a device is refused, not opened; so is one outside the model's folder (asset_folder.hpp),
// and the refusal is kept for the loader to report (Assimp would go on without the file).
class CheckedIOSystem : public Assimp::DefaultIOSystem {
 public:
  explicit CheckedIOSystem(std::filesystem::path folder) : folder_(std::move(folder)) {}
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    if (!outside_assets_allowed() && !inside_folder(file, folder_)) {
      if (refused.empty())
        refused = std::string("'") + file + "' lies outside the model's folder " + folder_.string() +
                  " (--allow-outside-assets reads it)";
      return nullptr;
    }
    try {
      check_input_file(file);
    } catch (const InputError&) {
      return nullptr;
    }
    return DefaultIOSystem::Open(file, mode);
  }
  std::string refused;

 private:
  std::filesystem::path folder_;
};

Mesh load_obj(const std::filesystem::path& path) {
  const std::string file = path.string();
  Assimp::Importer importer;
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  auto* io = new CheckedIOSystem(folder);
  importer.SetIOHandler(io);  // the importer owns and deletes it
  const aiScene* scene = importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_FlipUVs |
                                                     aiProcess_ValidateDataStructure);
  if (!io->refused.empty()) throw InputError(file + ": " + io->refused);
  if (!scene || !scene->mRootNode) {
    std::string message = importer.GetErrorString();
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw InputError(file + ": cannot parse: " + message);
  }
  Mesh mesh;
  mesh.source = path.filename().string();
  std::size_t vertices = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    vertices += scene->mMeshes[m]->mNumVertices, faces += scene->mMeshes[m]->mNumFaces;
  check_mesh_budget(mesh, vertices, faces, file);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    const aiMaterial* source = scene->mMaterials[m];
    Material material;
    aiColor4D diffuse;
    if (source->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
      material.base_color = glm::vec4(diffuse.r, diffuse.g, diffuse.b, 1.0f);
    aiString texture_path;
    if (source->GetTexture(aiTextureType_DIFFUSE, 0, &texture_path) == AI_SUCCESS &&
        texture_path.length > 0) {
      material.texture = int(mesh.textures.size());
      const std::filesystem::path texture = path.parent_path() / texture_path.C_Str();
      if (!outside_assets_allowed() && !inside_folder(texture, folder))
        throw InputError(file + ": texture '" + texture.string() + "' lies outside the model's folder " +
                         folder.string() + " (--allow-outside-assets reads it)");
      mesh.textures.push_back(load_texture_file(texture, file));
    }
    mesh.materials.push_back(material);
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* source = scene->mMeshes[m];
    const auto base = std::uint32_t(mesh.positions.size());
    for (unsigned v = 0; v < source->mNumVertices; ++v) {
      const aiVector3D& p = source->mVertices[v];
      mesh.positions.emplace_back(p.x, p.y, p.z);
      mesh.normals.push_back(
          source->mNormals ? glm::vec3(source->mNormals[v].x, source->mNormals[v].y, source->mNormals[v].z)
                           : glm::vec3(0));
      mesh.uvs.push_back(source->mTextureCoords[0]
                             ? glm::vec2(source->mTextureCoords[0][v].x, source->mTextureCoords[0][v].y)
                             : glm::vec2(0));
      mesh.colors.push_back(source->mColors[0] ? glm::vec4(source->mColors[0][v].r, source->mColors[0][v].g,
                                                           source->mColors[0][v].b, source->mColors[0][v].a)
                                               : glm::vec4(1));
    }
    for (unsigned f = 0; f < source->mNumFaces; ++f) {
      const aiFace& face = source->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (int k = 0; k < 3; ++k)
        if (face.mIndices[k] >= source->mNumVertices)
          throw InputError(file + ": face " + std::to_string(f) + " uses vertex " +
                           std::to_string(face.mIndices[k]) + " but there are " +
                           std::to_string(source->mNumVertices));
      mesh.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
      mesh.triangle_material.push_back(int(source->mMaterialIndex));
    }
  }
  return mesh;
}

Mesh load_ply(const std::filesystem::path& path) {
  Mesh mesh = read_ply(read_input_file(path), path.string());
  mesh.source = path.filename().string();
  return mesh;
}

}  // namespace

Mesh load_mesh(const std::filesystem::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  const std::string extension = lower_extension(path);
  if (extension != ".gltf" && extension != ".glb" && extension != ".obj" && extension != ".ply")
    throw InputError(file + ": unknown mesh format '" + extension + "' (expected .gltf, .glb, .obj or .ply)");
  // Errors name the path as given, not the file-name label the mesh keeps for metadata.
  try {
    Mesh mesh = extension == ".gltf" || extension == ".glb" ? load_gltf(path, extension == ".glb")
                : extension == ".obj"                       ? load_obj(path)
                                                            : load_ply(path);
    finish_and_validate(mesh);
    return mesh;
  } catch (const InputError& e) {
    const std::string what = e.what(), label = path.filename().string() + ": ";
    if (what.rfind(label, 0) != 0) throw;
    throw InputError(file + ": " + what.substr(label.size()));
  }
}

}  // namespace triview
