#include "display/renderers.hpp"

#include "bake/mesh/procedural.hpp"
#include "display/gl/presenter.hpp"
#include "display/raster/raster_crowd.hpp"
#include "display/raster/raster_geometry.hpp"
#include "display/raster/raster_threeview.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"
#include "host/render/compute_crowd.hpp"
#include "host/render/compute_threeview.hpp"
#include "host/render/layered_renderer.hpp"
#include "host/scene/crowd_assets.hpp"
#include "host/scene/scene_assets.hpp"

namespace triview {
namespace {

// Another renderer's frames shown through the display layer and read back: what a window
// would show, bit for bit.
class PresentedRenderer final : public Renderer {
 public:
  explicit PresentedRenderer(std::unique_ptr<Renderer> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name() + " through the GL display layer"; }
  std::string variant() const override { return inner_->variant(); }
  void set_camera(const Camera& camera) override { inner_->set_camera(camera); }
  void render(int frame, Framebuffer& fb, PassTimes* times = nullptr) override {
    inner_->render(frame, fb, times);
    const Clock::time_point start = Clock::now();
    fb = presenter_.round_trip(fb);
    if (times) times->push_back({"present", ms_since(start), "texture, full-screen pass, read back"});
  }
  std::vector<std::string> summary() const override { return inner_->summary(); }

 private:
  std::unique_ptr<Renderer> inner_;
  Presenter presenter_;
};

}  // namespace

const char* path_name(RenderPath path) {
  switch (path) {
    case RenderPath::compute:
      return "compute";
    case RenderPath::raster:
      return "raster";
    case RenderPath::geometry:
      return "geometry";
  }
  return "?";
}

RenderPath parse_render_path(const std::string& text, const std::string& flag) {
  for (RenderPath path : kRenderPaths)
    if (text == path_name(path)) return path;
  throw InputError(flag + " " + text + ": must be compute, raster or geometry");
}

SceneRenderers::SceneRenderers(ClContext& cl, const Scene& scene, Options options)
    : cl_(cl), scene_(scene), options_(options) {
  if (options.march_statistics && marches())
    scene_.effects.outputs.iterations = scene_.effects.outputs.instance_id = true;
  if (scene_.crowd && !scene_.objects.empty()) {
    // Each part draws with depth, which the layers are merged by; the parts draw in this
    // object's GL context.
    Scene objects = scene_, crowd = scene_;
    objects.crowd.reset();
    crowd.objects.clear();
    objects.effects.outputs.depth = crowd.effects.outputs.depth = true;
    const Options parts{options.backend, true, options.march_statistics};
    objects_part_ = std::make_unique<SceneRenderers>(cl, objects, parts);
    crowd_part_ = std::make_unique<SceneRenderers>(cl, crowd, parts);
  }
}

SceneRenderers::~SceneRenderers() = default;

std::string SceneRenderers::unavailable(RenderPath path) const {
  if (layered()) {
    const std::string why = objects_part_->unavailable(path);
    return why.empty() ? crowd_part_->unavailable(path) : why;
  }
  const std::string file = scene_.file.string() + ": ";
  if (path == RenderPath::raster && !scene_.crowd && scene_.render.technique != Technique::threeview)
    return file + "render.technique: the raster path draws threeview impostors only, got true_impostor";
  if (path == RenderPath::geometry) {
    if (scene_.crowd) return file + "a crowd has no geometry path (its near tier is geometry on every path)";
    for (std::size_t o = 0; o < scene_.objects.size(); ++o)
      if (scene_.objects[o].mesh.empty())
        return file + "objects[" + std::to_string(o) + "].mesh: object '" + scene_.objects[o].name +
               "' has no mesh for the geometry path to draw";
  }
  return "";
}

std::vector<RenderPath> SceneRenderers::available() const {
  std::vector<RenderPath> paths;
  for (RenderPath path : kRenderPaths)
    if (unavailable(path).empty()) paths.push_back(path);
  return paths;
}

void SceneRenderers::load(RenderPath path) {
  if (const std::string why = unavailable(path); !why.empty()) throw InputError(why);
  if (layered()) {
    objects_part_->load(path);
    crowd_part_->load(path);
  } else if (scene_.crowd) {
    if (!crowd_)
      crowd_ =
          std::make_shared<CrowdPasses>(cl_, scene_, load_crowd_assets(*scene_.crowd, scene_.file.string()));
  } else if (path == RenderPath::geometry) {
    if (!meshes_) {
      meshes_.emplace();
      for (const SceneObject& object : scene_.objects) meshes_->push_back(load_mesh_or_builtin(object.mesh));
    }
  } else if (!trace_) {
    trace_ = load_scene_assets(cl_, scene_);
  }
}

std::uint64_t SceneRenderers::impostor_bytes() const {
  if (objects_part_) return objects_part_->impostor_bytes();
  if (!trace_) return 0;
  return (trace_->texels.size() + trace_->attributes.size() + trace_->billboard_texels.size()) *
             sizeof(glm::vec4) +
         trace_->impostors.size() * sizeof(TraceImpostor) +
         trace_->billboards.size() * sizeof(TraceBillboard);
}

void SceneRenderers::open_gl() {
  if (!options_.gl_current && !gl_) gl_.emplace(options_.backend);
}

std::unique_ptr<Renderer> SceneRenderers::make(RenderPath path, bool present) {
  load(path);
  std::unique_ptr<Renderer> renderer;
  if (path != RenderPath::compute || present) open_gl();
  if (layered()) {
    std::int32_t object_instances = 0;
    for (const SceneObject& object : scene_.objects)
      object_instances += std::int32_t(object.instances.size());
    std::vector<RenderLayer> layers;
    layers.push_back({"objects", objects_part_->make(path), 0});
    layers.push_back({"crowd", crowd_part_->make(path), object_instances});
    renderer = std::make_unique<LayeredRenderer>(std::move(layers), scene_);
  } else if (scene_.crowd) {
    if (path == RenderPath::compute)
      renderer = std::make_unique<ComputeCrowd>(cl_, scene_, crowd_);
    else
      renderer = std::make_unique<RasterCrowd>(crowd_, scene_);
  } else if (path == RenderPath::compute) {
    renderer = std::make_unique<ComputeThreeView>(cl_, scene_, *trace_);
  } else if (path == RenderPath::raster) {
    renderer = std::make_unique<RasterThreeView>(scene_, *trace_, &cl_);
  } else {
    renderer = std::make_unique<RasterGeometry>(scene_, *meshes_);
  }
  if (present) renderer = std::make_unique<PresentedRenderer>(std::move(renderer));
  return renderer;
}

}  // namespace triview
