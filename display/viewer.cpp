#include "display/viewer.hpp"

#include "display/gl_api.hpp"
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
#include <optional>

#include "bake/procedural.hpp"
#include "display/hud_text.hpp"
#include "display/presenter.hpp"
#include "display/raster_geometry.hpp"
#include "display/raster_threeview.hpp"
#include "host/compute_renderer.hpp"
#include "host/errors.hpp"
#include "host/image_io.hpp"
#include "host/scene.hpp"
#include "host/scene_assets.hpp"

namespace triview {

#ifndef TRIVIEW_HAVE_GLFW

int run_view(ClContext&, const ViewCommand&) {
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

int run_view(ClContext& cl, const ViewCommand& command) {
  Scene scene = read_scene(command.scene);
  scene.effects.outputs = Outputs{};  // colour is all a window shows
  bool have_meshes = true;
  for (const SceneObject& object : scene.objects) have_meshes = have_meshes && !object.mesh.empty();
  if (command.path == "geometry" && !have_meshes)
    throw InputError(command.scene.string() + ": --path geometry needs a mesh on every object");
  require_threeview(scene);
  const TraceAssets assets = load_scene_assets(cl, scene);
  std::vector<Mesh> meshes;
  if (have_meshes)
    for (const SceneObject& object : scene.objects) meshes.push_back(load_mesh_or_builtin(object.mesh));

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
  std::optional<ComputeRenderer> compute;
  RasterThreeView raster(scene, assets);
  std::optional<RasterGeometry> geometry;
  if (have_meshes) geometry.emplace(scene, meshes);
  const char* names[] = {"compute 3-view", "raster 3-view", "geometry"};
  int path = command.path == "raster" ? 1 : command.path == "geometry" ? 2 : 0;
  Orbit orbit(scene.camera);
  bool camera_moved = true;
  double last_x = 0, last_y = 0;
  glfwGetCursorPos(window.handle, &last_x, &last_y);

  struct Input {
    int* path;
    bool have_meshes;
    Orbit* orbit;
    bool* moved;
  } input{&path, have_meshes, &orbit, &camera_moved};
  glfwSetWindowUserPointer(window.handle, &input);
  glfwSetKeyCallback(window.handle, [](GLFWwindow* w, int key, int, int action, int) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (key == GLFW_KEY_1) *in.path = 0;
    if (key == GLFW_KEY_2) *in.path = 1;
    if (key == GLFW_KEY_3 && in.have_meshes) *in.path = 2;
  });
  glfwSetScrollCallback(window.handle, [](GLFWwindow* w, double, double dy) {
    Input& in = *static_cast<Input*>(glfwGetWindowUserPointer(w));
    in.orbit->distance *= float(std::pow(0.9, dy));
    *in.moved = true;
  });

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
      compute.reset();  // the compute path takes its camera when built
      raster.set_camera(scene.camera);
      if (geometry) geometry->set_camera(scene.camera);
      camera_moved = false;
    }
    const auto start = std::chrono::steady_clock::now();
    if (path == 0) {
      if (!compute) compute.emplace(cl, scene, assets);
      frame = compute->render();
    } else if (path == 1) {
      frame = raster.render();
    } else {
      frame = geometry->render();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (command.hud) {
      char hud[64];
      std::snprintf(hud, sizeof hud, "%s %.1f ms", names[path], ms);
      stamp_text(frame, hud, 4, 4, frame.width >= 400 ? 2 : 1);
    }
    presenter.draw(frame, 0, true);
    char title[160];
    std::snprintf(title, sizeof title,
                  "triview: %s %.1f ms  (1 compute, 2 raster%s; drag to orbit, wheel to zoom)", names[path],
                  ms, have_meshes ? ", 3 geometry" : "");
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
      std::printf("wrote %s (%s, %.1f ms)\n", command.screenshot.c_str(), names[path], ms);
    }
    glfwSwapBuffers(window.handle);
  }
  return kExitOk;
}

#endif

}  // namespace triview
