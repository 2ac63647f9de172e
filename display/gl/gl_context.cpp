#include "display/gl/gl_context.hpp"

// glcorearb.h first: it declares the whole 4.5 core API, and osmesa.h's GL/gl.h then adds
// nothing.
#include "display/gl/gl_api.hpp"
// clang-format off
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
// clang-format on

#include <cstdlib>
#include <cstring>
#include <vector>

#include "host/core/errors.hpp"

namespace triview {
namespace {

// Libraries stay loaded for the life of the process: Mesa does not like being unloaded.
void* open_library(const char* name) { return dlopen(name, RTLD_NOW | RTLD_LOCAL); }

template <class F>
F symbol(void* library, const char* name) {
  return reinterpret_cast<F>(dlsym(library, name));
}

struct Egl {
  void* library = nullptr;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  decltype(&eglQueryString) QueryString = nullptr;
  decltype(&eglInitialize) Initialize = nullptr;
  decltype(&eglTerminate) Terminate = nullptr;
  decltype(&eglBindAPI) BindAPI = nullptr;
  decltype(&eglChooseConfig) ChooseConfig = nullptr;
  decltype(&eglCreateContext) CreateContext = nullptr;
  decltype(&eglDestroyContext) DestroyContext = nullptr;
  decltype(&eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&eglGetError) GetError = nullptr;
};

Egl* egl_functions() {
  static Egl egl;
  if (egl.library) return &egl;
  void* library = open_library("libEGL.so.1");
  if (!library) return nullptr;
  egl.GetProcAddress = symbol<PFNEGLGETPROCADDRESSPROC>(library, "eglGetProcAddress");
  egl.QueryString = symbol<decltype(&eglQueryString)>(library, "eglQueryString");
  egl.Initialize = symbol<decltype(&eglInitialize)>(library, "eglInitialize");
  egl.Terminate = symbol<decltype(&eglTerminate)>(library, "eglTerminate");
  egl.BindAPI = symbol<decltype(&eglBindAPI)>(library, "eglBindAPI");
  egl.ChooseConfig = symbol<decltype(&eglChooseConfig)>(library, "eglChooseConfig");
  egl.CreateContext = symbol<decltype(&eglCreateContext)>(library, "eglCreateContext");
  egl.DestroyContext = symbol<decltype(&eglDestroyContext)>(library, "eglDestroyContext");
  egl.MakeCurrent = symbol<decltype(&eglMakeCurrent)>(library, "eglMakeCurrent");
  egl.GetError = symbol<decltype(&eglGetError)>(library, "eglGetError");
  if (!egl.GetProcAddress || !egl.Initialize || !egl.CreateContext || !egl.MakeCurrent) return nullptr;
  egl.library = library;
  return &egl;
}

void* egl_lookup(const char* name) { return reinterpret_cast<void*>(egl_functions()->GetProcAddress(name)); }

using OSMesaCreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using OSMesaMakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using OSMesaDestroyContextFn = void (*)(OSMesaContext);
using OSMesaGetProcAddressFn = void* (*)(const char*);
OSMesaGetProcAddressFn osmesa_get_proc = nullptr;
void* osmesa_lookup(const char* name) { return osmesa_get_proc(name); }

// Function pointers belong to the library that gave them: the table is refilled whenever a
// context of another backend is made current.
const GlContext* table_owner = nullptr;

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

}  // namespace

struct GlContext::Handles {
  Egl* egl = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  OSMesaContext osmesa = nullptr;
  OSMesaMakeCurrentFn osmesa_make_current = nullptr;
  OSMesaDestroyContextFn osmesa_destroy = nullptr;
  gl::ProcLookup lookup = nullptr;
  std::vector<unsigned char> osmesa_buffer = std::vector<unsigned char>(4);  // 1x1: FBOs do the work
};

namespace {

// A 4.5 core context on `display`, current, or a reason it could not be made.
std::string try_egl_display(Egl& egl, EGLDisplay display, GlContext::Handles& out) {
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY) return "no display";
  if (!egl.Initialize(display, &major, &minor)) return "eglInitialize failed";
  if (!egl.BindAPI(EGL_OPENGL_API)) {
    egl.Terminate(display);
    return "no desktop OpenGL API";
  }
  EGLConfig config = nullptr;
  if (!has_extension(egl.QueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                 EGL_NONE};
    EGLint count = 0;
    if (!egl.ChooseConfig(display, attributes, &config, 1, &count) || count < 1) {
      egl.Terminate(display);
      return "no OpenGL config";
    }
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       4,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       5,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = egl.CreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    egl.Terminate(display);
    return "no OpenGL 4.5 core context (EGL error " + std::to_string(egl.GetError()) + ")";
  }
  if (!egl.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    egl.DestroyContext(display, context);
    egl.Terminate(display);
    return "cannot make a surfaceless context current";
  }
  out.egl = &egl;
  out.display = display;
  out.context = context;
  return {};
}

// EGL: the surfaceless platform, then each EGL device. Returns the backend name or throws
// with the reason.
std::string create_egl(GlContext::Handles& out) {
  Egl* egl = egl_functions();
  if (!egl) throw RuntimeError("EGL: libEGL.so.1 not found (Debian: libegl1 libegl-mesa0)");
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl->GetProcAddress("eglGetPlatformDisplayEXT"));
  const char* client_extensions = egl->QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!get_platform_display || !client_extensions)
    throw RuntimeError(
        "EGL: no eglGetPlatformDisplayEXT (no EGL vendor library installed? Debian: libegl-mesa0)");
  std::string reasons;
  auto note = [&reasons](const std::string& what, const std::string& why) {
    reasons += (reasons.empty() ? "" : "; ") + what + ": " + why;
  };
  // Hardware EGL devices first (a GPU whose vendor is not Mesa, such as NVIDIA's, is reached
  // only this way), then Mesa's surfaceless platform (which itself takes a GPU render node
  // when it has a driver for one, llvmpipe otherwise), then software devices.
  std::vector<EGLDeviceEXT> hardware, software;
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(egl->GetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(egl->GetProcAddress("eglQueryDeviceStringEXT"));
  if (has_extension(client_extensions, "EGL_EXT_platform_device") && query_devices && query_device_string) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (query_devices(16, devices, &count))
      for (EGLint d = 0; d < count; ++d)
        (has_extension(query_device_string(devices[d], EGL_EXTENSIONS), "EGL_MESA_device_software")
             ? software
             : hardware)
            .push_back(devices[d]);
  }
  for (std::size_t d = 0; d < hardware.size(); ++d) {
    const std::string why =
        try_egl_display(*egl, get_platform_display(EGL_PLATFORM_DEVICE_EXT, hardware[d], nullptr), out);
    if (why.empty()) return "EGL device";
    note("hardware device " + std::to_string(d), why);
  }
  if (has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    const std::string why = try_egl_display(
        *egl, get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), out);
    if (why.empty()) return "EGL surfaceless";
    note("surfaceless platform", why);
  }
  for (std::size_t d = 0; d < software.size(); ++d) {
    const std::string why =
        try_egl_display(*egl, get_platform_display(EGL_PLATFORM_DEVICE_EXT, software[d], nullptr), out);
    if (why.empty()) return "EGL software device";
    note("software device " + std::to_string(d), why);
  }
  if (reasons.empty())
    reasons = "no EGL vendor offers the surfaceless platform or devices (Debian: libegl-mesa0 for Mesa)";
  throw RuntimeError("EGL: " + reasons);
}

std::string create_osmesa(GlContext::Handles& out) {
  // TRIVIEW_OSMESA_LIBRARY names another build of it (a Mesa of one's own, say).
  const char* chosen = std::getenv("TRIVIEW_OSMESA_LIBRARY");
  void* library = nullptr;
  if (chosen && *chosen) {
    library = open_library(chosen);
    if (!library)
      throw RuntimeError(std::string("OSMesa: ") + chosen + " not found (TRIVIEW_OSMESA_LIBRARY)");
  } else {
    library = open_library("libOSMesa.so.8");
    if (!library) library = open_library("libOSMesa.so.6");
    if (!library) throw RuntimeError("OSMesa: libOSMesa.so.8 not found (Debian: libosmesa6)");
  }
  auto create = symbol<OSMesaCreateContextAttribsFn>(library, "OSMesaCreateContextAttribs");
  out.osmesa_make_current = symbol<OSMesaMakeCurrentFn>(library, "OSMesaMakeCurrent");
  out.osmesa_destroy = symbol<OSMesaDestroyContextFn>(library, "OSMesaDestroyContext");
  osmesa_get_proc = symbol<OSMesaGetProcAddressFn>(library, "OSMesaGetProcAddress");
  if (!create || !out.osmesa_make_current || !out.osmesa_destroy || !osmesa_get_proc)
    throw RuntimeError("OSMesa: libOSMesa lacks OSMesaCreateContextAttribs (Mesa 12 or later needed)");
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  out.osmesa = create(attributes, nullptr);
  if (!out.osmesa) throw RuntimeError("OSMesa: no OpenGL 4.5 core context");
  if (!out.osmesa_make_current(out.osmesa, out.osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw RuntimeError("OSMesa: cannot make the context current");
  return "OSMesa";
}

}  // namespace

GlBackend parse_gl_backend(const std::string& text, const std::string& flag) {
  if (text == "auto" || text.empty()) return GlBackend::automatic;
  if (text == "egl") return GlBackend::egl;
  if (text == "osmesa") return GlBackend::osmesa;
  throw InputError(flag + ": must be auto, egl or osmesa, got '" + text + "'");
}

GlContext::GlContext(GlBackend backend) : handles_(std::make_unique<Handles>()) {
  std::string reasons;
  auto attempt = [&](auto create, gl::ProcLookup lookup) {
    try {
      backend_ = create(*handles_);
      gl::load_functions(lookup);
      table_owner = this;
      handles_->lookup = lookup;
      description_ = gl::describe_current_context();
      return true;
    } catch (const RuntimeError& error) {
      reasons += (reasons.empty() ? "" : "; ") + std::string(error.what());
      return false;
    }
  };
  if (backend != GlBackend::osmesa && attempt(create_egl, egl_lookup)) return;
  if (backend != GlBackend::egl && attempt(create_osmesa, osmesa_lookup)) return;
  throw RuntimeError("no OpenGL 4.5 core context: " + reasons);
}

GlContext::~GlContext() {
  if (table_owner == this) table_owner = nullptr;
  if (handles_->egl) {
    handles_->egl->MakeCurrent(handles_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    handles_->egl->DestroyContext(handles_->display, handles_->context);
    handles_->egl->Terminate(handles_->display);
  }
  if (handles_->osmesa) handles_->osmesa_destroy(handles_->osmesa);
}

void GlContext::make_current() {
  if (handles_->egl) {
    // Release first: EGL skips a make-current of the context it thinks is current, while an
    // OSMesa context of the same Mesa may have replaced it underneath.
    handles_->egl->MakeCurrent(handles_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    handles_->egl->MakeCurrent(handles_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, handles_->context);
  } else if (handles_->osmesa)
    handles_->osmesa_make_current(handles_->osmesa, handles_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
  if (table_owner != this) {
    gl::load_functions(handles_->lookup);
    table_owner = this;
  }
}

}  // namespace triview
