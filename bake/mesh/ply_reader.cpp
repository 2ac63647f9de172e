#include "bake/mesh/ply_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "host/core/errors.hpp"
#include "host/core/input_file.hpp"

namespace triview {
namespace {

enum class Format { ascii, little, big };

// What a vertex property gives the mesh, by its name.
enum Role { kNone = -1, kX, kY, kZ, kNx, kNy, kNz, kRed, kGreen, kBlue, kAlpha, kU, kV, kRoles };

Role role_of(std::string_view name) {
  struct Name {
    const char* name;
    Role role;
  };
  static constexpr Name kNames[] = {{"x", kX},
                                    {"y", kY},
                                    {"z", kZ},
                                    {"nx", kNx},
                                    {"ny", kNy},
                                    {"nz", kNz},
                                    {"red", kRed},
                                    {"green", kGreen},
                                    {"blue", kBlue},
                                    {"alpha", kAlpha},
                                    {"r", kRed},
                                    {"g", kGreen},
                                    {"b", kBlue},
                                    {"a", kAlpha},
                                    {"diffuse_red", kRed},
                                    {"diffuse_green", kGreen},
                                    {"diffuse_blue", kBlue},
                                    {"diffuse_alpha", kAlpha},
                                    {"s", kU},
                                    {"t", kV},
                                    {"u", kU},
                                    {"v", kV},
                                    {"texture_u", kU},
                                    {"texture_v", kV},
                                    {"texture_s", kU},
                                    {"texture_t", kV}};
  for (const Name& n : kNames)
    if (name == n.name) return n.role;
  return kNone;
}

struct Property {
  bool list = false;
  int count_size = 0;  // bytes of a list's count
  bool count_signed = false;
  int size = 0;  // bytes of a value (or of each list item)
  bool is_signed = false, is_float = false;
  std::string name;
  Role role = kNone;  // for a scalar of the vertex element
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

// Bytes of a PLY scalar type, 0 for an unknown one; `is_signed` is set for signed integers.
int type_size(std::string_view type, bool& is_signed) {
  is_signed = false;
  struct Type {
    const char* name;
    int size;
    bool is_signed;
  };
  static constexpr Type kTypes[] = {
      {"char", 1, true},   {"int8", 1, true},     {"uchar", 1, false},  {"uint8", 1, false},
      {"short", 2, true},  {"int16", 2, true},    {"ushort", 2, false}, {"uint16", 2, false},
      {"int", 4, true},    {"int32", 4, true},    {"uint", 4, false},   {"uint32", 4, false},
      {"float", 4, false}, {"float32", 4, false}, {"double", 8, false}, {"float64", 8, false}};
  for (const Type& t : kTypes)
    if (type == t.name) {
      is_signed = t.is_signed;
      return t.size;
    }
  return 0;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_count(std::string_view text, std::uint64_t& value) {
  const std::optional<std::uint64_t> count = triview::parse_count(text);
  if (count) value = *count;
  return count.has_value();
}

// Walks the body as the header lays it out, decoding every value. ASCII: one element a line,
// its values exactly. Faces: every vertex_indices list holds at least 3 vertices, each one the
// file declares. With a mesh to fill, vertices and triangles go into it; without, the walk
// checks the file and counts its triangles, so that the mesh can be sized against the budget
// before anything is allocated.
class Body {
 public:
  Body(std::string_view bytes, Format format, const std::string& file, std::uint64_t vertices)
      : bytes_(bytes), format_(format), file_(file), vertices_(vertices) {}

  // Walks the whole body; returns the triangles its faces make.
  std::uint64_t walk(const std::vector<Element>& elements, Mesh* mesh) {
    at_ = 0;
    std::uint64_t triangles = 0;
    for (const Element& element : elements) {
      const bool vertices = element.name == "vertex", faces = element.name == "face";
      bool has[kRoles] = {};
      for (const Property& p : element.properties)
        if (vertices && p.role != kNone) has[p.role] = true;
      const bool normals = has[kNx] && has[kNy] && has[kNz], colors = has[kRed] && has[kGreen] && has[kBlue],
                 uvs = has[kU] && has[kV];
      for (std::uint64_t i = 0; i < element.count; ++i) {
        if (format_ == Format::ascii) next_line(element, i);
        double vertex[kRoles] = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0};
        for (const Property& p : element.properties) {
          if (!p.list) {
            const double x = value(p, element, i);
            if (!vertices || p.role == kNone) continue;
            if (p.role >= kRed && !std::isfinite(x))
              fail("vertex " + std::to_string(i) + " has a " + p.name + " that is not finite");
            vertex[p.role] = p.role >= kRed && p.role <= kAlpha && !p.is_float ? x / unit(p) : x;
            continue;
          }
          const bool indices = faces && (p.name == "vertex_indices" || p.name == "vertex_index");
          const std::uint64_t items = list_count(p, element, i);
          if (indices && items < 3)
            fail("face " + std::to_string(i) + " has " + std::to_string(items) + " vertices; a face needs 3");
          corners_.clear();
          for (std::uint64_t k = 0; k < items; ++k) {
            const double x = value(p, element, i);
            if (!indices) continue;
            if (!(x >= 0 && x < double(vertices_) && x == std::floor(x)))
              fail("face " + std::to_string(i) + " uses vertex " + number(x) + " but there are " +
                   std::to_string(vertices_));
            if (mesh) corners_.push_back(std::uint32_t(x));
          }
          if (indices) triangles += items - 2;
          if (mesh && indices)  // a fan about the first corner
            for (std::size_t k = 1; k + 1 < corners_.size(); ++k)
              mesh->triangles.emplace_back(corners_[0], corners_[k], corners_[k + 1]);
        }
        if (format_ == Format::ascii && !word().empty())
          fail(element.name + " " + std::to_string(i) + " has more values than its properties");
        if (mesh && vertices) {
          const double* q = vertex;
          mesh->positions.emplace_back(q[kX], q[kY], q[kZ]);
          if (normals) mesh->normals.emplace_back(q[kNx], q[kNy], q[kNz]);
          if (colors) mesh->colors.emplace_back(q[kRed], q[kGreen], q[kBlue], q[kAlpha]);
          if (uvs) mesh->uvs.emplace_back(q[kU], 1.0 - q[kV]);
        }
      }
    }
    // Bytes after the last element: the header undercounts them, or the file is not what it says.
    if (format_ != Format::ascii && at_ < bytes_.size())
      fail(std::to_string(bytes_.size() - at_) + " bytes follow the last element the header declares");
    if (format_ == Format::ascii &&
        bytes_.substr(std::min(at_, bytes_.size())).find_first_not_of(" \t\r\n") != std::string_view::npos)
      fail("text follows the last element the header declares");
    return triangles;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  [[noreturn]] void short_of(const Element& element, std::uint64_t i) const {
    fail("the header declares " + std::to_string(element.count) + " " + element.name +
         " elements but the file ends inside element " + std::to_string(i));
  }
  static std::string number(double x) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, x).ptr;
    return std::string(text, end);
  }
  // The largest value of an integer property's type: what a colour of that type is scaled by.
  static double unit(const Property& p) { return std::ldexp(1.0, 8 * p.size - (p.is_signed ? 1 : 0)) - 1.0; }

  // ASCII: the next non-empty line becomes the element's words.
  void next_line(const Element& element, std::uint64_t i) {
    for (;;) {
      if (at_ >= bytes_.size()) short_of(element, i);
      const std::size_t end = std::min(bytes_.find('\n', at_), bytes_.size());
      line_ = bytes_.substr(at_, end - at_);
      at_ = end + 1;
      if (line_.find_first_not_of(" \t\r") != std::string_view::npos) return;
    }
  }
  // The line's next word; empty at its end.
  std::string_view word() {
    std::size_t i = 0;
    while (i < line_.size() && std::strchr(" \t\r", line_[i])) ++i;
    const std::size_t start = i;
    while (i < line_.size() && !std::strchr(" \t\r", line_[i])) ++i;
    const std::string_view w = line_.substr(start, i - start);
    line_.remove_prefix(i);
    return w;
  }

  // One value (a list item when the property is a list).
  double value(const Property& p, const Element& element, std::uint64_t i) {
    if (format_ == Format::ascii) {
      const std::string_view w = word();
      if (w.empty()) fail(element.name + " " + std::to_string(i) + " has fewer values than its properties");
      double x = 0;
      const std::string_view digits = w.front() == '+' ? w.substr(1) : w;
      const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
      if (error == std::errc::result_out_of_range)
        fail(element.name + " " + std::to_string(i) + " has " + p.name + " '" + std::string(w) +
             "', beyond the range of a double");
      if (error != std::errc() || end != digits.data() + digits.size())
        fail(element.name + " " + std::to_string(i) + " has " + p.name + " '" + std::string(w) +
             "', not a number");
      return x;
    }
    const std::uint64_t raw = integer(p.size, element, i);
    if (p.is_float && p.size == 4) {
      const auto bits = std::uint32_t(raw);
      float x;
      std::memcpy(&x, &bits, sizeof x);
      return x;
    }
    if (p.is_float) {
      double x;
      std::memcpy(&x, &raw, sizeof x);
      return x;
    }
    const std::uint64_t sign = std::uint64_t(1) << (8 * p.size - 1);
    return p.is_signed && (raw & sign) ? double(std::int64_t(raw) - std::int64_t(sign << 1)) : double(raw);
  }

  std::uint64_t integer(int size, const Element& element, std::uint64_t i) {
    if (bytes_.size() - at_ < std::size_t(size)) short_of(element, i);
    std::uint64_t raw = 0;
    for (int k = 0; k < size; ++k) {
      const int shift = format_ == Format::little ? 8 * k : 8 * (size - 1 - k);
      raw |= std::uint64_t(std::uint8_t(bytes_[at_ + std::size_t(k)])) << shift;
    }
    at_ += std::size_t(size);
    return raw;
  }

  std::uint64_t list_count(const Property& p, const Element& element, std::uint64_t i) {
    std::uint64_t count = 0;
    if (format_ == Format::ascii) {
      const std::string_view w = word();
      if (w.empty()) fail(element.name + " " + std::to_string(i) + " has fewer values than its properties");
      if (!parse_count(w, count))
        fail(element.name + " " + std::to_string(i) + " has a list length of '" + std::string(w) +
             "', not a count");
      // Each item is a word of at least one character and a space.
      if (count > line_.size())
        fail(element.name + " " + std::to_string(i) + " has fewer values than its list");
      return count;
    }
    const std::uint64_t raw = integer(p.count_size, element, i);
    const std::uint64_t sign = std::uint64_t(1) << (8 * p.count_size - 1);
    if (p.count_signed && (raw & sign))
      fail(element.name + " " + std::to_string(i) + " has a negative list length");
    count = raw;
    // Each item takes at least one byte: a count beyond the bytes left cannot be there.
    if (count > bytes_.size() - at_) short_of(element, i);
    return count;
  }

  std::string_view bytes_;
  Format format_;
  const std::string& file_;
  std::uint64_t vertices_;
  std::size_t at_ = 0;
  std::string_view line_;
  std::vector<std::uint32_t> corners_;  // the current face's vertices
};

}  // namespace

Mesh read_ply(std::string_view bytes, const std::string& file) {
  auto fail = [&](const std::string& what) -> void { throw InputError(file + ": " + what); };
  std::size_t at = 0;
  auto next_line = [&](std::string_view& line) {
    if (at >= bytes.size()) return false;
    const std::size_t end = bytes.find('\n', at);
    line = bytes.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at);
    at = end == std::string_view::npos ? bytes.size() : end + 1;
    return true;
  };
  std::string_view line;
  if (!next_line(line) || words(line).size() != 1 || words(line)[0] != "ply") fail("not a PLY file");
  // Without an end_header line there is no body: say so, rather than what the body is not.
  bool terminated = false;
  for (std::size_t from = at; !terminated;) {
    const std::size_t found = bytes.find("end_header", from);
    if (found == std::string_view::npos) break;
    const std::size_t end = found + 10;
    terminated = (found == 0 || bytes[found - 1] == '\n') &&
                 (end == bytes.size() || bytes[end] == '\n' || bytes[end] == '\r' || bytes[end] == ' ');
    from = end;
  }
  if (!terminated) fail("the header has no end_header line");
  bool have_format = false, ended = false;
  Format format = Format::ascii;
  std::vector<Element> elements;
  while (next_line(line)) {
    // Names are printed in messages: a header is text.
    for (const char c : line)
      if (std::uint8_t(c) < 0x20 && c != '\t' && c != '\r')
        fail("the header holds a control character (byte " + std::to_string(std::uint8_t(c)) + ")");
    const std::vector<std::string_view> w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (w.size() != 3) fail("the format line must be 'format TYPE 1.0'");
      if (w[1] == "ascii")
        format = Format::ascii;
      else if (w[1] == "binary_little_endian")
        format = Format::little;
      else if (w[1] == "binary_big_endian")
        format = Format::big;
      else
        fail("unknown format '" + std::string(w[1]) + "'");
      have_format = true;
    } else if (w[0] == "element") {
      Element element;
      if (w.size() != 3 || !parse_count(w[2], element.count))
        fail("an element line must be 'element NAME COUNT', got '" + std::string(line) + "'");
      element.name = std::string(w[1]);
      if (std::any_of(elements.begin(), elements.end(),
                      [&](const Element& e) { return e.name == element.name; }))
        fail("element " + element.name + " is declared twice");
      elements.push_back(std::move(element));
    } else if (w[0] == "property") {
      if (elements.empty()) fail("a property comes before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.count_size = type_size(w[2], p.count_signed);
        p.size = type_size(w[3], p.is_signed);
        p.is_float = w[3].starts_with("f") || w[3] == "double";
        if (p.count_size == 0 || p.count_size == 8 || p.size == 0 || w[2].starts_with("f"))
          fail("property list '" + std::string(w[4]) + "' has a bad type");
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        p.size = type_size(w[1], p.is_signed);
        p.is_float = w[1].starts_with("f") || w[1] == "double";
        if (p.size == 0)
          fail("property '" + std::string(w[2]) + "' has an unknown type '" + std::string(w[1]) + "'");
        p.name = std::string(w[2]);
        p.role = role_of(p.name);
      } else {
        fail("a property line must be 'property TYPE NAME' or 'property list COUNT TYPE NAME'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      fail("unknown header line '" + std::string(line.substr(0, 40)) + "'");
    }
  }
  if (!ended) fail("the header has no end_header line");
  if (!have_format) fail("the header has no format line");
  for (const Element& element : elements)
    if (element.count > 0 && element.properties.empty())
      fail("element " + element.name + " declares " + std::to_string(element.count) +
           " entries but no properties");
  std::uint64_t vertices = 0;
  for (const Element& element : elements)
    if (element.name == "vertex") {
      vertices = element.count;
      // A vertex without one of x, y, z would be read with that coordinate 0.
      for (const char* axis : {"x", "y", "z"})
        if (std::none_of(element.properties.begin(), element.properties.end(),
                         [&](const Property& p) { return p.name == axis && !p.list; }))
          fail(std::string("element vertex has no property ") + axis);
    }
  // Counted first, so that the mesh is sized against the budget before it is filled.
  Body body(bytes.substr(at), format, file, vertices);
  const std::uint64_t triangles = body.walk(elements, nullptr);
  Mesh mesh;
  check_mesh_budget(mesh, vertices, triangles, file);
  mesh.positions.reserve(vertices);
  mesh.triangles.reserve(triangles);
  body.walk(elements, &mesh);
  return mesh;
}

}  // namespace triview
