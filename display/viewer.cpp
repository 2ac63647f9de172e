#include "display/viewer.hpp"

#include "display/gl/gl_api.hpp"
// clang-format off
#ifdef TRIVIEW_HAVE_GLFW
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#endif
// clang-format on

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "display/gl/hud_text.hpp"
#include "display/gl/presenter.hpp"
#include "display/renderers.hpp"
#include "host/core/errors.hpp"
#include "host/core/image_io.hpp"
#include "host/scene/scene.hpp"

namespace triview {

#ifndef TRIVIEW_HAVE_GLFW

ViewReport run_view(ClContext&, const ViewCommand&) {
  throw RuntimeError("view: this build has no window support (install libglfw3-dev and reconfigure)");
}

#else

namespace {

std::string glfw_error;
void on_glfw_error(int, const char* description) { glfw_error = description; }

// The camera as an orbit about its target: yaw about the up axis, pitch, distance.
struct Orbit {
  glm::vec3 target{0}, up{0, 1, 0};
  float yaw = 0, pitch = 0, distance = 1;

  explicit Orbit(const Camera& camera) : target(camera.target), up(glm::normalize(camera.up)) {
    const glm::vec3 offset = camera.position - camera.target;
    distance = glm::length(offset);
    const glm::vec3 side = glm::normalize(glm::abs(up.y) < 0.9f ? glm::cross(up, glm::vec3(0, 1, 0))
                                                                : glm::cross(up, glm::vec3(1, 0, 0)));
    const glm::vec3 front = glm::cross(side, up);
    pitch = std::asin(glm::clamp(glm::dot(offset, up) / distance, -1.0f, 1.0f));
    yaw = std::atan2(glm::dot(offset, side), glm::dot(offset, front));
  }
  void apply(Camera& camera) const {
    const glm::vec3 side = glm::normalize(glm::abs(up.y) < 0.9f ? glm::cross(up, glm::vec3(0, 1, 0))
                                                                : glm::cross(up, glm::vec3(1, 0, 0)));
    const glm::vec3 front = glm::cross(side, up);
    const glm::vec3 offset =
        distance * (std::cos(pitch) * (std::cos(yaw) * front + std::sin(yaw) * side) + std::sin(pitch) * up);
    camera.position = target + offset;
  }
};

struct Window {
  GLFWwindow* handle = nullptr;
  ~Window() {
    if (handle) glfwDestroyWindow(handle);
    glfwTerminate();
  }
};

void* glfw_lookup(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

}  // namespace

ViewReport run_view(ClContext& cl, const ViewCommand& command) {
  Scene scene = read_scene(command.scene);
  scene.effects.outputs = Outputs{};  // colour is all a window shows
  SceneRenderers renderers(cl, scene, {.gl_current = true});
  const RenderPath first = parse_render_path(command.path);
  if (const std::string why = renderers.unavailable(first); !why.empty())
    throw InputError("--path " + command.path + ": " + why);
  // What the paths draw, loaded before a window opens, so that a bad scene, model or crowd is
  // reported as such (exit 2) and not as whatever the display lacks.
  const std::vector<RenderPath> available = renderers.available();
  for (RenderPath path : available) renderers.load(path);

  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw RuntimeError("view: no display to open a window on (" + glfw_error + ")");
  Window window;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // every path renders at the scene's size
  window.handle = glfwCreateWindow(scene.camera.width, scene.camera.height, "triview", nullptr, nullptr);
  if (!window.handle) throw RuntimeError("view: cannot open an OpenGL 4.5 core window (" + glfw_error + ")");
  glfwMakeContextCurrent(window.handle);
  glfwSwapInterval(0);
  gl::load_functions(glfw_lookup);

  Presenter presenter;
  std::vector<std::unique_ptr<Renderer> > paths;
  int path = 0;
  for (RenderPath p : available) {
    if (p == first) path = int(paths.size());
    paths.push_back(renderers.make(p));
  }
  Orbit orbit(scene.camera);
  bool camera_moved = false;  // the scene's own camera until the view is moved
  double last_x = 0, last_y = 0;
  glfwGetCursorPos(window.handle, &last_x, &last_y);

  struct Input {
    int* path;
    int paths;
    Orbit* orbit;
    bool* moved;
  } input{&path, int(paths.size()), &orbit, &camera_moved};
  glfwSetWindowUserPointer(window.handle, &input);
  glfwSetKeyCallback(window.handle, [](GLFWwindow* w, int key, int, int action, int) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + in.paths) *in.path = key - GLFW_KEY_1;
  });
  glfwSetScrollCallback(window.handle, [](GLFWwindow* w, double, double dy) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    in.orbit->distance *= float(std::pow(0.9, dy));
    *in.moved = true;
  });

  ViewReport report;
  Framebuffer frame;
  for (int n = 0; !glfwWindowShouldClose(window.handle) && (command.frames == 0 || n < command.frames); ++n) {
    glfwPollEvents();
    double x = 0, y = 0;
    glfwGetCursorPos(window.handle, &x, &y);
    if (glfwGetMouseButton(window.handle, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS &&
        (x != last_x || y != last_y)) {
      orbit.yaw -= float(x - last_x) * 0.01f;
      orbit.pitch = glm::clamp(orbit.pitch + float(y - last_y) * 0.01f, -1.55f, 1.55f);
      camera_moved = true;
    }
    last_x = x;
    last_y = y;
    if (command.orbit_deg != 0 && n > 0) {
      orbit.yaw += glm::radians(command.orbit_deg);
      camera_moved = true;
    }
    if (camera_moved) {
      orbit.apply(scene.camera);
      camera_moved = false;
    }
    const auto start = std::chrono::steady_clock::now();
    Renderer& renderer = *paths[std::size_t(path)];
    renderer.set_camera(scene.camera);
    renderer.render(n, frame);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (command.hud) {
      char hud[64];
      std::snprintf(hud, sizeof hud, "%s %.1f ms", paths[std::size_t(path)]->name().c_str(), ms);
      stamp_text(frame, hud, 4, 4, frame.width >= 400 ? 2 : 1);
    }
    presenter.draw(frame, 0, true);
    std::string keys;
    for (std::size_t k = 0; k < paths.size(); ++k)
      keys += (k ? ", " : "") + std::to_string(k + 1) + " " + paths[k]->name();
    char title[256];
    std::snprintf(title, sizeof title, "triview: %s %.1f ms  (%s; drag to orbit, wheel to zoom)",
                  paths[std::size_t(path)]->name().c_str(), ms, keys.c_str());
    glfwSetWindowTitle(window.handle, title);
    const bool last = command.frames != 0 && n + 1 == command.frames;
    if (last && !command.screenshot.empty()) {
      // The back buffer just drawn: what the window shows after the swap.
      std::vector<std::uint8_t> rgba(std::size_t(frame.width) * frame.height * 4), flipped(rgba.size());
      gl::glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
      gl::glPixelStorei(GL_PACK_ALIGNMENT, 1);
      gl::glReadPixels(0, 0, frame.width, frame.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
      gl::check_errors("reading the window back");
      const std::size_t row = std::size_t(frame.width) * 4;
      for (int r = 0; r < frame.height; ++r)
        std::copy_n(rgba.begin() + std::ptrdiff_t(row * (frame.height - 1 - r)), row,
                    flipped.begin() + std::ptrdiff_t(row * r));
      write_rgba8(command.screenshot, frame.width, frame.height, flipped);
      report.screenshot_path = paths[std::size_t(path)]->name();
      report.screenshot_ms = ms;
    }
    glfwSwapBuffers(window.handle);
  }
  return report;
}

#endif

}  // namespace triview
