#include "display/gl/gl_objects.hpp"

#include <algorithm>
#include <vector>

#include "host/cl/kernel_source.hpp"
#include "host/core/errors.hpp"

namespace triview {

void delete_buffer(GLuint name) { gl::glDeleteBuffers(1, &name); }
void delete_texture(GLuint name) { gl::glDeleteTextures(1, &name); }
void delete_framebuffer(GLuint name) { gl::glDeleteFramebuffers(1, &name); }
void delete_vertex_array(GLuint name) { gl::glDeleteVertexArrays(1, &name); }
void delete_program(GLuint name) { gl::glDeleteProgram(name); }

GlBuffer make_buffer(const void* data, std::size_t bytes) {
  GLuint name = 0;
  gl::glCreateBuffers(1, &name);
  GlBuffer buffer(name);
  std::vector<unsigned char> padded;
  if (bytes < 16) {
    padded.assign(16, 0);
    if (bytes) std::copy_n(static_cast<const unsigned char*>(data), bytes, padded.begin());
    data = padded.data();
    bytes = 16;
  }
  gl::glNamedBufferStorage(name, GLsizeiptr(bytes), data, 0);
  gl::check_errors("allocating a GL buffer of " + std::to_string(bytes) + " bytes");
  return buffer;
}

GlTexture make_texture(GLenum internal_format, int width, int height) {
  GLuint name = 0;
  gl::glCreateTextures(GL_TEXTURE_2D, 1, &name);
  GlTexture texture(name);
  gl::glTextureStorage2D(name, 1, internal_format, width, height);
  gl::glTextureParameteri(name, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl::glTextureParameteri(name, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl::glTextureParameteri(name, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl::glTextureParameteri(name, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl::check_errors("allocating a " + std::to_string(width) + "x" + std::to_string(height) + " GL texture");
  return texture;
}

GlVertexArray make_vertex_array() {
  GLuint name = 0;
  gl::glCreateVertexArrays(1, &name);
  return GlVertexArray(name);
}

std::string glsl_source(const std::string& file, const GlslDefines& defines) {
  std::string text = "#version 450 core\n";
  for (const auto& [name, value] : defines) text += "#define " + name + " " + value + "\n";
  text += "#line 1\n";
  return text + kernel_source(file);
}

namespace {

GLuint compile(GLenum stage, const std::string& file, const GlslDefines& defines) {
  const std::string text = glsl_source(file, defines);
  const GLuint shader = gl::glCreateShader(stage);
  const char* source = text.c_str();
  gl::glShaderSource(shader, 1, &source, nullptr);
  gl::glCompileShader(shader);
  GLint ok = 0;
  gl::glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    gl::glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    gl::glGetShaderInfoLog(shader, length, nullptr, log.data());
    gl::glDeleteShader(shader);
    throw RuntimeError("compiling shader " + file + ":\n" + log);
  }
  return shader;
}

}  // namespace

GlProgram make_program(const std::string& vertex_file, const std::string& fragment_file,
                       const GlslDefines& defines) {
  const GLuint vertex = compile(GL_VERTEX_SHADER, vertex_file, defines);
  GLuint fragment = 0;
  try {
    fragment = compile(GL_FRAGMENT_SHADER, fragment_file, defines);
  } catch (...) {
    gl::glDeleteShader(vertex);
    throw;
  }
  GlProgram program(gl::glCreateProgram());
  gl::glAttachShader(program.get(), vertex);
  gl::glAttachShader(program.get(), fragment);
  gl::glLinkProgram(program.get());
  gl::glDeleteShader(vertex);
  gl::glDeleteShader(fragment);
  GLint ok = 0;
  gl::glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    gl::glGetProgramiv(program.get(), GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    gl::glGetProgramInfoLog(program.get(), length, nullptr, log.data());
    throw RuntimeError("linking shaders " + vertex_file + " + " + fragment_file + ":\n" + log);
  }
  return program;
}

}  // namespace triview
