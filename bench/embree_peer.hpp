#pragma once
// The ray-casting peer of the 3-view benches: Embree casting one primary ray per pixel (the
// tracer's own rays) at the real mesh, or at instances of it, on every core. Only in builds
// that found Embree (TRIVIEW_HAVE_EMBREE).
#ifdef TRIVIEW_HAVE_EMBREE
#include <embree3/rtcore.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "bake/mesh/mesh.hpp"
#include "host/scene/scene.hpp"

namespace triview::bench {

class EmbreePeer {
 public:
  // The mesh once, as it is; or, with `instances`, one Embree instance of it per transform.
  explicit EmbreePeer(const Mesh& mesh, const std::vector<glm::mat4>& instances = {});
  ~EmbreePeer();
  EmbreePeer(const EmbreePeer&) = delete;
  EmbreePeer& operator=(const EmbreePeer&) = delete;

  // Whether each pixel's ray hits, row by row.
  std::vector<std::uint8_t> cast(const Camera& camera) const;

 private:
  RTCDevice device_;
  RTCScene scene_, mesh_scene_ = nullptr;
};

}  // namespace triview::bench
#endif
