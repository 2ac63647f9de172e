#pragma once
// Reading glTF accessors, node transforms and images through tinygltf: shared by the mesh
// loader (bake/mesh/mesh_loader.cpp) and the skinned-model loader (bake/mesh/skinned_model.cpp).
// Every accessor is checked against the bytes its buffer view and buffer hold, with sums and
// products that cannot wrap, before anything is allocated for it.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "bake/mesh/mesh.hpp"
#include "host/core/errors.hpp"
#include "host/core/memory_budget.hpp"

namespace triview {

// Where one accessor's elements lie: element i starts at data + i * stride. data is null for
// an accessor without a buffer view (all zeros, as the specification says).
struct AccessorBytes {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
};

// Accessor `index` checked against its view and buffer for elements of `element_bytes`
// bytes; InputError naming `file` and `what` (e.g. "POSITION accessor 3") otherwise, and for
// a count whose `out_bytes`-byte elements would not fit the memory budget.
AccessorBytes accessor_bytes(const tinygltf::Model& model, int index, std::size_t element_bytes,
                             std::size_t out_bytes, const std::string& file, const std::string& what);

// One accessor's elements as floats, N components each, honouring byte strides and
// normalized integer types. InputError for an element that is not finite.
template <int N>
std::vector<glm::vec<N, float>> read_floats(const tinygltf::Model& model, int index,
                                            const std::string& file) {
  const std::string what = "accessor " + std::to_string(index);
  if (index < 0 || std::size_t(index) >= model.accessors.size())
    throw InputError(file + ": " + what + " does not exist");
  const tinygltf::Accessor& accessor = model.accessors[std::size_t(index)];
  const int components = tinygltf::GetNumComponentsInType(accessor.type);
  const int component_size = tinygltf::GetComponentSizeInBytes(accessor.componentType);
  if (components < 1 || component_size < 1) throw InputError(file + ": " + what + " has an unknown type");
  const AccessorBytes bytes = accessor_bytes(model, index, std::size_t(components) * component_size,
                                             sizeof(glm::vec<N, float>), file, what);
  std::vector<glm::vec<N, float>> out(bytes.count, glm::vec<N, float>(0.0f));
  if (!bytes.data) return out;
  for (std::size_t i = 0; i < bytes.count; ++i) {
    const unsigned char* element = bytes.data + i * bytes.stride;
    for (int c = 0; c < std::min(N, components); ++c) {
      const unsigned char* p = element + c * component_size;
      float value = 0;
      switch (accessor.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
          std::memcpy(&value, p, 4);
          if (!std::isfinite(value))
            throw InputError(file + ": " + what + " element " + std::to_string(i) + " is not finite");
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
          throw InputError(file + ": " + what + " has an unsupported component type");
      }
      out[i][c] = value;
    }
  }
  return out;
}

// The whole model of a .gltf (binary false) or .glb file, read through the bounded input
// reader (external buffers and images too); InputError naming the file when tinygltf cannot
// read it or its JSON nests deeper than kMaxJsonNesting.
tinygltf::Model read_gltf_model(const std::string& file, bool binary);

// One index accessor as 32-bit indices.
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& file);

// Each node's parent, -1 for a root, after checking that the nodes form trees as the
// specification requires: every child exists, no node is the child of two parents (or twice
// of one), and no chain of parents is a cycle. InputError naming `file` otherwise.
std::vector<int> node_parents(const tinygltf::Model& model, const std::string& file);

// The root nodes to walk: the default scene's (each a root, listed once) or, without scenes,
// every node without a parent.
std::vector<int> root_nodes(const tinygltf::Model& model, const std::vector<int>& parents,
                            const std::string& file);

// A node's local transform: its matrix, or translation * rotation * scale. InputError when a
// value is not finite or too large for float.
glm::mat4 node_matrix(const tinygltf::Node& node, const std::string& file);

// An 8-bit image as RGBA in [0, 1]; empty when the image is not 8-bit.
Texture texture_from_image(const tinygltf::Image& image);

// The model's images as the mesh's textures and its materials' base colours and colour
// textures as the mesh's materials, in the model's order.
void read_materials(const tinygltf::Model& model, Mesh& mesh);

}  // namespace triview
