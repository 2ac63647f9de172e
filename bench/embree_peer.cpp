#include "bench/embree_peer.hpp"

#ifdef TRIVIEW_HAVE_EMBREE
#include <cmath>
#include <thread>

#include "host/scene/frame_fields.hpp"

namespace triview::bench {
namespace {

RTCScene mesh_scene(RTCDevice device, const Mesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertex_count()));
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = mesh.positions[v][k];
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangle_count()));
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = mesh.triangles[t][k];
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  return scene;
}

}  // namespace

EmbreePeer::EmbreePeer(const Mesh& mesh, const std::vector<glm::mat4>& instances)
    : device_(rtcNewDevice(nullptr)) {
  if (instances.empty()) {
    scene_ = mesh_scene(device_, mesh);
    return;
  }
  mesh_scene_ = mesh_scene(device_, mesh);
  scene_ = rtcNewScene(device_);
  for (const glm::mat4& to_world : instances) {
    RTCGeometry instance = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, mesh_scene_);
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &to_world[0][0]);
    rtcCommitGeometry(instance);
    rtcAttachGeometry(scene_, instance);
    rtcReleaseGeometry(instance);
  }
  rtcCommitScene(scene_);
}

EmbreePeer::~EmbreePeer() {
  rtcReleaseScene(scene_);
  if (mesh_scene_) rtcReleaseScene(mesh_scene_);
  rtcReleaseDevice(device_);
}

std::vector<std::uint8_t> EmbreePeer::cast(const Camera& camera) const {
  const auto [forward, right, up] = camera_axes(camera);
  const float tan_half = std::tan(glm::radians(camera.fov_y_deg) / 2),
              aspect = float(camera.width) / camera.height;
  std::vector<std::uint8_t> hits(std::size_t(camera.width) * camera.height);
  const unsigned workers = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  for (unsigned w = 0; w < workers; ++w)
    threads.emplace_back([&, w] {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (int y = int(w); y < camera.height; y += int(workers))
        for (int x = 0; x < camera.width; ++x) {
          const float u = (2.0f * (x + 0.5f) / camera.width - 1.0f) * tan_half * aspect;
          const float v = (1.0f - 2.0f * (y + 0.5f) / camera.height) * tan_half;
          const glm::vec3 d = glm::normalize(forward + u * right + v * up);
          RTCRayHit ray{};
          ray.ray.org_x = camera.position.x, ray.ray.org_y = camera.position.y,
          ray.ray.org_z = camera.position.z;
          ray.ray.dir_x = d.x, ray.ray.dir_y = d.y, ray.ray.dir_z = d.z;
          ray.ray.tnear = camera.near_plane;
          ray.ray.tfar = camera.far_plane;
          ray.ray.mask = 0xffffffffu;
          ray.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene_, &context, &ray);
          hits[std::size_t(y) * camera.width + x] = ray.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
    });
  for (std::thread& t : threads) t.join();
  return hits;
}

}  // namespace triview::bench
#endif
