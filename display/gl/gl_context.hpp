#pragma once
// A headless OpenGL 4.5 core context: EGL first (hardware EGL devices, where a GPU driver such
// as NVIDIA's lives; then Mesa's surfaceless platform, which takes a GPU render node when it
// has a driver for one and llvmpipe otherwise; then software devices), OSMesa second. Both libraries are
// opened at run time, so a machine without one still runs everything else, and the error says what is
// missing.
#include <memory>
#include <string>

namespace triview {

enum class GlBackend { automatic, egl, osmesa };

// "auto", "egl" or "osmesa"; InputError naming `flag` otherwise.
GlBackend parse_gl_backend(const std::string& text, const std::string& flag = "--gl");

class GlContext {
 public:
  // Creates the context and makes it current on this thread, with the GL functions loaded.
  // RuntimeError, naming what each backend lacked, when none works.
  explicit GlContext(GlBackend backend = GlBackend::automatic);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  const std::string& backend() const { return backend_; }          // "EGL surfaceless", "OSMesa", ...
  const std::string& description() const { return description_; }  // renderer and GL version

  struct Handles;

 private:
  std::unique_ptr<Handles> handles_;
  std::string backend_, description_;
};

}  // namespace triview
