#pragma once
// Reading glTF accessors, node transforms and images through tinygltf: shared by the mesh
// loader (bake/mesh/mesh_loader.cpp) and the skinned-model loader (bake/mesh/skinned_model.cpp).
#include <tiny_gltf.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"
#include "host/core/errors.hpp"

namespace triview {

// One accessor's elements as floats, N components each, honouring byte strides and
// normalized integer types.
template <int N>
std::vector<glm::vec<N, float>> read_floats(const tinygltf::Model& model, int index,
                                            const std::string& file) {
  const tinygltf::Accessor& accessor = model.accessors.at(index);
  std::vector<glm::vec<N, float>> out(accessor.count, glm::vec<N, float>(0.0f));
  if (accessor.bufferView < 0) return out;  // all zeros, as the specification says
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const tinygltf::Buffer& buffer = model.buffers.at(view.buffer);
  const int components = tinygltf::GetNumComponentsInType(accessor.type);
  const int component_size = tinygltf::GetComponentSizeInBytes(accessor.componentType);
  if (components < 1 || component_size < 1)
    throw InputError(file + ": accessor " + std::to_string(index) + " has an unknown type");
  const std::size_t stride = view.byteStride ? view.byteStride : std::size_t(components) * component_size;
  const std::size_t start = view.byteOffset + accessor.byteOffset;
  if (accessor.count &&
      start + stride * (accessor.count - 1) + std::size_t(components) * component_size > buffer.data.size())
    throw InputError(file + ": accessor " + std::to_string(index) + " reaches past the end of its buffer");
  for (std::size_t i = 0; i < accessor.count; ++i) {
    const unsigned char* element = buffer.data.data() + start + i * stride;
    for (int c = 0; c < std::min(N, components); ++c) {
      const unsigned char* p = element + c * component_size;
      float value = 0;
      switch (accessor.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
          std::memcpy(&value, p, 4);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          value = *p / 255.0f;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t v;
          std::memcpy(&v, p, 2);
          value = v / 65535.0f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE:
          value = std::max(*reinterpret_cast<const std::int8_t*>(p) / 127.0f, -1.0f);
          break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          std::int16_t v;
          std::memcpy(&v, p, 2);
          value = std::max(v / 32767.0f, -1.0f);
          break;
        }
        default:
          throw InputError(file + ": accessor " + std::to_string(index) +
                           " has an unsupported component type");
      }
      out[i][c] = value;
    }
  }
  return out;
}

// The whole model of a .gltf (binary false) or .glb file; InputError naming the file when
// tinygltf cannot read it.
tinygltf::Model read_gltf_model(const std::string& file, bool binary);

// One index accessor as 32-bit indices.
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& file);

// A node's local transform: its matrix, or translation * rotation * scale.
glm::mat4 node_matrix(const tinygltf::Node& node);

// An 8-bit image as RGBA in [0, 1]; empty when the image is not 8-bit.
Texture texture_from_image(const tinygltf::Image& image);

// The model's images as the mesh's textures and its materials' base colours and colour
// textures as the mesh's materials, in the model's order.
void read_materials(const tinygltf::Model& model, Mesh& mesh);

}  // namespace triview
