#include <string_view>
#include <vector>

#include "host/core/input_file.hpp"
#include "host/scene/scene_field.hpp"

namespace triview {
namespace {

// Builds the document through nlohmann's SAX interface, knowing at every moment which field
// it is in: a number nlohmann cannot hold (1e400) or a syntax error is reported with the file
// and the field, as every other scene error is.
class SceneSax {
 public:
  SceneSax(Json& root, const std::string& file) : root_(root), file_(file) {}

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(Json::number_integer_t v) { return put(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return put(v); }
  bool number_float(Json::number_float_t v, const Json::string_t&) { return put(v); }
  bool string(Json::string_t& v) { return put(std::move(v)); }
  bool binary(Json::binary_t& v) { return put(Json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(Json::string_t& k) {
    frames_.back().key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string& token, const Json::exception& e) {
    const std::string where = path();
    if (e.id == 406)  // out_of_range: number overflow
      throw InputError(file_ + ": " + (where.empty() ? "" : where + ": ") + "the number " + token +
                       " is beyond what a double holds");
    const std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    throw InputError(file_ + ": not valid JSON" + (where.empty() ? "" : " in " + where) + ": " +
                     (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }

 private:
  struct Frame {
    Json* value;
    std::string key;        // in an object: the member being read
    std::size_t index = 0;  // in an array: the element being read
  };

  // Where the next value goes.
  Json& slot() {
    if (frames_.empty()) return root_;
    Frame& top = frames_.back();
    if (top.value->is_array()) {
      top.value->push_back(nullptr);
      return top.value->back();
    }
    return (*top.value)[top.key];
  }
  template <class V>
  bool put(V&& v) {
    slot() = Json(std::forward<V>(v));
    advance();
    return true;
  }
  bool open(Json&& container) {
    if (frames_.size() >= kMaxJsonNesting)
      throw InputError(file_ + ": " + path() + ": JSON nested deeper than " +
                       std::to_string(kMaxJsonNesting) + " levels");
    Json& s = slot();
    s = std::move(container);
    frames_.push_back(Frame{&s, "", 0});
    return true;
  }
  bool close() {
    frames_.pop_back();
    advance();
    return true;
  }
  void advance() {
    if (!frames_.empty() && frames_.back().value->is_array()) ++frames_.back().index;
  }
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.value->is_array())
        out += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        out += (out.empty() ? "" : ".") + f.key;
    }
    return out;
  }

  Json& root_;
  const std::string& file_;
  std::vector<Frame> frames_;
};

}  // namespace

Json parse_scene_json(const std::string& text, const std::string& file) {
  Json root;
  SceneSax sax(root, file);
  Json::sax_parse(text, &sax);
  return root;
}

}  // namespace triview
