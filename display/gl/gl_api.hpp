#pragma once
// The OpenGL 4.5 core functions triview calls, loaded at run time from whichever context is
// current (EGL, OSMesa or a GLFW window), each through that platform's get-proc-address. A
// table of the functions used, typed by Khronos's glcorearb.h: libepoxy was the candidate
// loader, but it resolves only under GLX and EGL contexts, not OSMesa ones.
//
// Call them as gl::glClear(...); the unqualified prototypes are declared but never defined,
// so a call that bypasses the table fails to link instead of failing at run time.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>

// clang-format off
#define TRIVIEW_GL_FUNCTIONS(X) \
  X(glGetString) X(glGetIntegerv) X(glGetError) X(glViewport) \
  X(glEnable) X(glDisable) X(glCullFace) X(glFrontFace) X(glDepthFunc) \
  X(glDepthMask) X(glFinish) X(glReadPixels) X(glPixelStorei) \
  X(glClearBufferfv) X(glClearBufferiv) X(glCreateShader) X(glShaderSource) \
  X(glCompileShader) X(glGetShaderiv) X(glGetShaderInfoLog) X(glDeleteShader) \
  X(glCreateProgram) X(glAttachShader) X(glLinkProgram) X(glGetProgramiv) \
  X(glGetProgramInfoLog) X(glDeleteProgram) X(glUseProgram) X(glGetUniformLocation) \
  X(glProgramUniform1i) X(glProgramUniform1f) X(glProgramUniform1fv) X(glProgramUniform3fv) \
  X(glProgramUniform4fv) X(glProgramUniformMatrix4fv) X(glCreateBuffers) X(glNamedBufferStorage) \
  X(glBindBufferBase) X(glDeleteBuffers) X(glCreateVertexArrays) X(glBindVertexArray) \
  X(glDeleteVertexArrays) X(glCreateTextures) X(glTextureStorage2D) X(glTextureSubImage2D) \
  X(glTextureParameteri) X(glBindTextureUnit) X(glDeleteTextures) X(glCreateFramebuffers) \
  X(glNamedFramebufferTexture) X(glNamedFramebufferDrawBuffers) X(glNamedFramebufferReadBuffer) X(glCheckNamedFramebufferStatus) \
  X(glBindFramebuffer) X(glDeleteFramebuffers) X(glDrawArrays) X(glDrawArraysInstanced) \
  X(glBlitNamedFramebuffer) X(glDrawElementsInstanced) X(glVertexArrayVertexBuffer) X(glVertexArrayElementBuffer) \
  X(glVertexArrayAttribFormat) X(glVertexArrayAttribBinding) X(glEnableVertexArrayAttrib) X(glVertexArrayBindingDivisor) \
  X(glVertexArrayAttribIFormat) X(glDrawElementsInstancedBaseInstance)
// clang-format on

namespace triview::gl {

#define TRIVIEW_GL_DECLARE(name) extern decltype(&::name) name;
TRIVIEW_GL_FUNCTIONS(TRIVIEW_GL_DECLARE)
#undef TRIVIEW_GL_DECLARE

using ProcLookup = void* (*)(const char* name);

// Fills the table from `lookup` for the current context. Throws RuntimeError naming the
// first function the context does not provide.
void load_functions(ProcLookup lookup);

// glGetString(GL_RENDERER) and friends as one line: "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile)
// Mesa 22.3.6".
std::string describe_current_context();

// Throws RuntimeError "what: GL_INVALID_OPERATION" when glGetError reports something.
void check_errors(const std::string& what);

}  // namespace triview::gl
