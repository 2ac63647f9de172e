#include "display/gl/gl_api.hpp"

#include "host/core/errors.hpp"

namespace triview::gl {

#define TRIVIEW_GL_DEFINE(name) decltype(&::name) name = nullptr;
TRIVIEW_GL_FUNCTIONS(TRIVIEW_GL_DEFINE)
#undef TRIVIEW_GL_DEFINE

void load_functions(ProcLookup lookup) {
#define TRIVIEW_GL_LOAD(fn)                         \
  fn = reinterpret_cast<decltype(fn)>(lookup(#fn)); \
  if (!fn) throw RuntimeError("the OpenGL context provides no " #fn " (OpenGL 4.5 core needed)");
  TRIVIEW_GL_FUNCTIONS(TRIVIEW_GL_LOAD)
#undef TRIVIEW_GL_LOAD
}

std::string describe_current_context() {
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return text(GL_RENDERER) + ", OpenGL " + text(GL_VERSION);
}

void check_errors(const std::string& what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  const char* name = "unknown GL error";
  switch (error) {
    case GL_INVALID_ENUM:
      name = "GL_INVALID_ENUM";
      break;
    case GL_INVALID_VALUE:
      name = "GL_INVALID_VALUE";
      break;
    case GL_INVALID_OPERATION:
      name = "GL_INVALID_OPERATION";
      break;
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      name = "GL_INVALID_FRAMEBUFFER_OPERATION";
      break;
    case GL_OUT_OF_MEMORY:
      name = "GL_OUT_OF_MEMORY";
      break;
    default:
      break;
  }
  while (glGetError() != GL_NO_ERROR) {
  }
  throw RuntimeError(what + ": " + name);
}

}  // namespace triview::gl
