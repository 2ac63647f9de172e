#pragma once
// Small glTF files built in memory for the loader tests: one buffer embedded as base64, views
// and accessors added as the test needs them, the rest of the JSON given as text.
#include <OpenImageIO/strutil.h>

#include <cstdint>
#include <string>
#include <vector>

namespace triview::test {

class GltfBuilder {
 public:
  // Adds `bytes` as a buffer view (4-byte aligned) and an accessor over it; returns the
  // accessor's index. `extra` is more accessor JSON, e.g. R"("byteOffset": 4)".
  int add(const void* data, std::size_t size, int component_type, std::size_t count, const char* type,
          const std::string& extra = "") {
    while (bytes_.size() % 4) bytes_.push_back('\0');
    const std::size_t offset = bytes_.size();
    bytes_.append(static_cast<const char*>(data), size);
    views_.push_back(R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) + R"(, "byteLength": )" +
                     std::to_string(size) + "}");
    return add_accessor(int(views_.size() - 1), component_type, count, type, extra);
  }
  // An accessor over an existing view (-1: none), with any count.
  int add_accessor(int view, int component_type, std::size_t count, const char* type,
                   const std::string& extra = "") {
    std::string a = "{" + (view >= 0 ? R"("bufferView": )" + std::to_string(view) + ", " : std::string()) +
                    R"("componentType": )" + std::to_string(component_type) + R"(, "count": )" +
                    std::to_string(count) + R"(, "type": ")" + type + "\"";
    if (!extra.empty()) a += ", " + extra;
    accessors_.push_back(a + "}");
    return int(accessors_.size() - 1);
  }
  template <typename T>
  int add(const std::vector<T>& values, int component_type, const char* type, std::size_t components) {
    return add(values.data(), values.size() * sizeof(T), component_type, values.size() / components, type);
  }
  // The whole file: `rest` holds the other top-level members, without braces.
  std::string json(const std::string& rest) const {
    std::string out = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": )" +
                      std::to_string(bytes_.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
                      OIIO::Strutil::base64_encode(bytes_) + R"("}], "bufferViews": [)";
    for (std::size_t i = 0; i < views_.size(); ++i) out += (i ? ", " : "") + views_[i];
    out += R"(], "accessors": [)";
    for (std::size_t i = 0; i < accessors_.size(); ++i) out += (i ? ", " : "") + accessors_[i];
    return out + "], " + rest + "}";
  }

 private:
  std::string bytes_;
  std::vector<std::string> views_, accessors_;
};

inline constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;

// A GLB container around `json` (and an optional BIN chunk).
inline std::string glb_file(std::string json, std::string bin = "") {
  json.resize((json.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  std::string out;
  auto u32 = [&out](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  u32(2);
  u32(std::uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  u32(std::uint32_t(json.size()));
  out += "JSON";
  out += json;
  if (!bin.empty()) {
    u32(std::uint32_t(bin.size()));
    out += std::string("BIN\0", 4);
    out += bin;
  }
  return out;
}

// A tetrahedron, skinned to one joint (node 0) by a mesh node (node 1), without normals: every
// corner meets its neighbours at a crease, so computed normals split every vertex.
// `nodes` replaces the two default nodes; `skin` the default skin; `more` adds top-level
// members (", ..." first); accessors already in `b` keep their indices.
inline std::string skinned_tetrahedron(const std::string& nodes = "", const std::string& skin = "",
                                       const std::string& more = "", GltfBuilder b = {}) {
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::uint8_t> joints(16, 0);
  const std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  const std::vector<std::uint16_t> indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const int p = b.add(positions, kFloat, "VEC3", 3), j = b.add(joints, kUnsignedByte, "VEC4", 4),
            w = b.add(weights, kFloat, "VEC4", 4), i = b.add(indices, kUnsignedShort, "SCALAR", 1);
  return b.json(R"("meshes": [{"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) +
                R"(, "JOINTS_0": )" + std::to_string(j) + R"(, "WEIGHTS_0": )" + std::to_string(w) +
                R"(}, "indices": )" + std::to_string(i) + R"(}]}], "nodes": )" +
                (nodes.empty() ? R"([{"name": "joint"}, {"mesh": 0, "skin": 0}])" : nodes) +
                R"(, "skins": )" + (skin.empty() ? R"([{"joints": [0]}])" : skin) + more);
}

}  // namespace triview::test
