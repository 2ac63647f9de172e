#include "host/render/object_lod.hpp"

#include "common/crossfade.h"
#include "host/cl/cl_error.hpp"
#include "host/cl/device_buffers.hpp"
#include "host/core/errors.hpp"
#include "host/scene/frame_fields.hpp"

namespace triview {

ObjectLod::ObjectLod(ClContext& cl, const Scene& scene, const TraceAssets& assets)
    : cl_(cl), lod_(scene.lod), fade_band_(objects_fade_band(scene)) {
  if (assets.impostors.size() != scene.objects.size())
    throw RuntimeError("one impostor per scene object expected");
  const SceneInstances packed = scene_instances(scene);
  instance_count_ = packed.instances.size();
  placement_count_ = packed.placements.size();
  if (lod_.billboard_below > 0)
    for (std::size_t o = 0; o < scene.objects.size(); ++o)
      if (assets.impostors[o].billboard < 0) without_billboard_.push_back(scene.objects[o].name);
  has_billboards_ = !assets.billboards.empty();
  bounds_ = cl.kernel("threeview/threeview_bins.cl", "threeview_instance_bounds");
  try {
    const cl::Context& context = cl.context();
    instances = upload(context, packed.instances);
    placements = upload(context, packed.placements);
    impostors = upload(context, assets.impostors);
    billboards = upload(context, assets.billboards);
    billboard_cells = upload(context, assets.billboard_cells);
    rects = device_buffer(context, instance_count_ * 8);
    depths = device_buffer(context, instance_count_ * 4);
    tiers = device_buffer(context, instance_count_);
    // The atlas cell each instance shows this frame, where some object has a billboard tier.
    views = device_buffer(context, has_billboards_ ? instance_count_ * 2 : 16);
    tier_counts_ = device_buffer(context, TRIVIEW_TIERS * 4);
  } catch (const cl::Error& error) {
    throw RuntimeError("uploading the scene: " + triview::describe(error));
  }
}

TraceLod ObjectLod::params(const Camera& camera, int tile) const {
  TraceLod lod{};
  set_camera_fields(lod, camera);
  lod.tile_size = tile;
  lod.tiles_x = (camera.width + tile - 1) / tile;
  lod.tiles_y = (camera.height + tile - 1) / tile;
  lod.count = tv_int(instance_count_);
  lod.focal = float(camera.height) / (2 * lod.tan_half_fov_y);
  lod.splat_below = lod_.splat_below;
  lod.splats = lod_.splats ? 1 : 0;
  lod.billboard_below = lod_.billboard_below;
  lod.weight_metric = lod_.metric == LodMetric::weight ? 1 : 0;
  lod.fade_band = fade_band_;
  return lod;
}

int ObjectLod::pixel_tier(std::uint8_t tier_byte, std::int32_t id, int x, int y, int frame) {
  const int tier = TRIVIEW_TIER_OF(tier_byte);
  if (tier != TRIVIEW_TIER_CROSSFADE) return tier;
  return tv_fade_far(tv_uint(x), tv_uint(y), tv_uint(id), tv_uint(frame), TRIVIEW_FADE_SHARE(tier_byte))
             ? TRIVIEW_TIER_BILLBOARD
             : TRIVIEW_TIER_THREEVIEW;
}

void ObjectLod::select(const TraceLod& lod, cl::Buffer& tile_counts) {
  cl::CommandQueue& queue = cl_.queue();
  queue.enqueueFillBuffer(tier_counts_, 0u, 0, TRIVIEW_TIERS * 4);
  set_args(bounds_, lod, instances, placements, impostors, billboards, billboard_cells, views, rects, depths,
           tiers, tile_counts, tier_counts_);
  // One work-group size whatever the count: a driver that specializes kernels per size (PoCL
  // does) then builds the pass once.
  run_1d(queue, bounds_, instance_count_, std::size_t(cl_.parameters().pass_group));
}

void ObjectLod::read_tier_counts(bool blocking) {
  cl_.queue().enqueueReadBuffer(tier_counts_, blocking ? CL_TRUE : CL_FALSE, 0, sizeof(tier_counts_host_),
                                tier_counts_host_.data());
}

void ObjectLod::read_tiers(std::vector<std::uint8_t>& tier, std::vector<std::uint16_t>* view) {
  tier.resize(instance_count_);
  if (view) view->assign(instance_count_, 0);
  if (instance_count_ == 0) return;
  cl::CommandQueue& queue = cl_.queue();
  queue.enqueueReadBuffer(tiers, CL_FALSE, 0, instance_count_, tier.data());
  if (view && has_billboards_) queue.enqueueReadBuffer(views, CL_FALSE, 0, instance_count_ * 2, view->data());
  queue.finish();
}

std::vector<std::string> ObjectLod::summary() const {
  // The instance (where it stands, which placement) and what each frame keeps of it:
  // rectangle, depth, tier, and the atlas cell where some object has a billboard tier.
  const auto& c = tier_counts_host_;
  std::string tiers = "objects     " + std::to_string(instance_count_) +
                      " instances: " + std::to_string(c[TRIVIEW_TIER_THREEVIEW]) + " 3-view, " +
                      std::to_string(c[TRIVIEW_TIER_BILLBOARD]) + " billboard, ";
  if (fade_band_ > 0) tiers += std::to_string(c[TRIVIEW_TIER_CROSSFADE]) + " crossfading, ";
  tiers +=
      std::to_string(c[TRIVIEW_TIER_SPLAT]) + " splat, " + std::to_string(c[TRIVIEW_TIER_CULLED]) + " culled";
  std::vector<std::string> lines = {
      tiers, "memory      " + std::to_string(bytes_per_instance()) + " B per instance (" +
                 std::to_string(sizeof(TraceInstance)) + " its position and placement), " +
                 std::to_string(placement_count_) + (placement_count_ == 1 ? " placement" : " placements") +
                 " of " + std::to_string(sizeof(TracePlacement)) + " B"};
  for (const std::string& name : without_billboard_)
    lines.push_back("object      '" + name +
                    "' has no mesh, so no billboard tier: 3-view down to the splats");
  return lines;
}

}  // namespace triview
