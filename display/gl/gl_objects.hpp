#pragma once
// Owning handles for GL objects (deleted with the context current) and shader programs
// built from kernels/ sources through the same include expander as the OpenCL kernels.
#include <map>
#include <string>
#include <utility>

#include "display/gl/gl_api.hpp"

namespace triview {

// One GL name and how to delete it.
template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint name) : name_(name) {}
  ~GlName() {
    if (name_) Delete(name_);
  }
  GlName(GlName&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
  GlName& operator=(GlName&& other) noexcept {
    std::swap(name_, other.name_);
    return *this;
  }
  GLuint get() const { return name_; }

 private:
  GLuint name_ = 0;
};

void delete_buffer(GLuint name);
void delete_texture(GLuint name);
void delete_framebuffer(GLuint name);
void delete_vertex_array(GLuint name);
void delete_program(GLuint name);
using GlBuffer = GlName<delete_buffer>;
using GlTexture = GlName<delete_texture>;
using GlFramebuffer = GlName<delete_framebuffer>;
using GlVertexArray = GlName<delete_vertex_array>;
using GlProgram = GlName<delete_program>;

// An immutable buffer holding `bytes` (at least 16, so an empty array still binds).
GlBuffer make_buffer(const void* data, std::size_t bytes);
// A 2D texture of `internal_format`, nearest filtering, clamped.
GlTexture make_texture(GLenum internal_format, int width, int height);
GlVertexArray make_vertex_array();

// Preprocessor definitions put before a shader's source, after its #version line.
using GlslDefines = std::map<std::string, std::string>;

// Links a program from kernels/`vertex_file` and kernels/`fragment_file` (includes expanded,
// "#version 450 core" first, then `defines`). RuntimeError with the compiler's log on failure.
GlProgram make_program(const std::string& vertex_file, const std::string& fragment_file,
                       const GlslDefines& defines = {});

// The text a shader stage is compiled from (for tests and error messages).
std::string glsl_source(const std::string& file, const GlslDefines& defines);

}  // namespace triview
