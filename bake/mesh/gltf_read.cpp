#include "bake/mesh/gltf_read.hpp"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace triview {

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& file) {
  const tinygltf::Accessor& accessor = model.accessors.at(index);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const tinygltf::Buffer& buffer = model.buffers.at(view.buffer);
  const int size = tinygltf::GetComponentSizeInBytes(accessor.componentType);
  const std::size_t stride = view.byteStride ? view.byteStride : size;
  const std::size_t start = view.byteOffset + accessor.byteOffset;
  if (accessor.count && start + stride * (accessor.count - 1) + size > buffer.data.size())
    throw InputError(file + ": index accessor " + std::to_string(index) +
                     " reaches past the end of its buffer");
  std::vector<std::uint32_t> out(accessor.count);
  for (std::size_t i = 0; i < accessor.count; ++i) {
    const unsigned char* p = buffer.data.data() + start + i * stride;
    if (size == 1)
      out[i] = *p;
    else if (size == 2)
      out[i] = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8;
    else
      std::memcpy(&out[i], p, 4);
  }
  return out;
}

glm::mat4 node_matrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::dmat4 m = glm::make_mat4(node.matrix.data());
    return glm::mat4(m);
  }
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3) m = glm::translate(m, glm::make_vec3(node.translation.data()));
  if (node.rotation.size() == 4)
    m *= glm::mat4_cast(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  if (node.scale.size() == 3) m = glm::scale(m, glm::make_vec3(node.scale.data()));
  return glm::mat4(m);
}

Texture texture_from_image(const tinygltf::Image& image) {
  Texture texture;
  if (image.width <= 0 || image.height <= 0 || image.image.empty() || image.bits != 8) return texture;
  texture.width = image.width;
  texture.height = image.height;
  texture.texels.resize(std::size_t(image.width) * image.height);
  const int c = image.component;
  for (std::size_t i = 0; i < texture.texels.size(); ++i) {
    const unsigned char* p = image.image.data() + i * c;
    texture.texels[i] =
        glm::vec4(p[0], c > 1 ? p[1] : p[0], c > 2 ? p[2] : p[0], c > 3 ? p[3] : 255) / 255.0f;
  }
  return texture;
}

tinygltf::Model read_gltf_model(const std::string& file, bool binary) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, file)
                         : loader.LoadASCIIFromFile(&model, &error, &warning, file);
  if (!ok) {
    std::string message = error.empty() ? warning : error;
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw InputError(file + ": not a valid glTF file: " + message);
  }
  return model;
}

void read_materials(const tinygltf::Model& model, Mesh& mesh) {
  for (const tinygltf::Image& image : model.images) mesh.textures.push_back(texture_from_image(image));
  for (const tinygltf::Material& m : model.materials) {
    Material material;
    const auto& factor = m.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() == 4) material.base_color = glm::vec4(factor[0], factor[1], factor[2], factor[3]);
    const int texture = m.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0 && texture < int(model.textures.size()))
      material.texture = model.textures[texture].source;
    mesh.materials.push_back(material);
  }
}

}  // namespace triview
