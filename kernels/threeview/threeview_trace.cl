/* The compute path's 3-view tracer: one work-item per pixel; for each instance binned to the
 * pixel's tile (threeview_bins.cl), nearest first, whose screen rectangle holds the pixel: the
 * object-space ray, the box span, the march of threeview_step.h, the surface and its
 * attributes (or, for an instance of the splat tier, its mean albedo at its centre); then
 * shading and the outputs.
 *
 * Build options select what a scene asks for, so nothing else is compiled in:
 *   TECHNIQUE 0 3-view, 1 the True Impostors baseline (true_impostor_step.h instead);
 *   SHADING 0 none, 1 lambert, 2 phong;  TEXTURE 0/1;
 *   OUT_DEPTH, OUT_NORMAL, OUT_ITERATIONS, OUT_INSTANCE 0/1 (colour is always written);
 *   CROSSFADE 1: instances in the band about the billboard bound are 3-view or billboard
 *     pixel by pixel (common/crossfade.h).
 * For `bench trace`'s count of the work, never in a render:
 *   TRACE_COUNT_BYTES 1: the iterations output holds the bytes the pixel read instead (texels,
 *     attributes, bin entries, instances, impostors);
 *   TRACE_STOP k: stop after phase k, the colour a sum of what that phase computed, so that
 *     nothing is optimized away: 0 writes only, 1 the ray set-up and bin walk, 2 the box entry,
 *     3 the steps, 4 the surface selection and attributes, 5 (default) shading, everything. */
#include "common/tv_prelude_cl.h"
#include "threeview/trace_shared.h"

#ifndef TECHNIQUE
#define TECHNIQUE TRIVIEW_TECHNIQUE_THREEVIEW
#endif
#ifndef SHADING
#define SHADING 1
#endif
#ifndef TEXTURE
#define TEXTURE 1
#endif
#ifndef OUT_DEPTH
#define OUT_DEPTH 0
#endif
#ifndef OUT_NORMAL
#define OUT_NORMAL 0
#endif
#ifndef OUT_ITERATIONS
#define OUT_ITERATIONS 0
#endif
#ifndef OUT_INSTANCE
#define OUT_INSTANCE 0
#endif
#ifndef CROSSFADE
#define CROSSFADE 0
#endif
#ifndef TRACE_COUNT_BYTES
#define TRACE_COUNT_BYTES 0
#endif
#ifndef TRACE_STOP
#define TRACE_STOP 5
#endif

#if TRACE_COUNT_BYTES
#define TV_DATA_DECL \
  __global const float4 *tv_texels, const int3 tv_offsets, const int3 tv_widths, int *tv_bytes
#define TV_DATA tv_texels, tv_offsets, tv_widths, tv_bytes
#define TRACE_DATA(texels, offsets, widths) texels, offsets, widths, &bytes
#define TV_COUNTED(bytes_read) *tv_bytes += (bytes_read),
#define TRACE_COUNT(bytes_read) bytes += (bytes_read)
#else
#define TV_DATA_DECL __global const float4 *tv_texels, const int3 tv_offsets, const int3 tv_widths
#define TV_DATA tv_texels, tv_offsets, tv_widths
#define TRACE_DATA(texels, offsets, widths) texels, offsets, widths
#define TV_COUNTED(bytes_read)
#define TRACE_COUNT(bytes_read)
#endif
/* clang-format off */
#define TV_FETCH(view, i, j) \
    (TV_COUNTED(16) \
     tv_texels[((view) == 0 ? tv_offsets.x : (view) == 1 ? tv_offsets.y : tv_offsets.z) + \
               (j) * ((view) == 0 ? tv_widths.x : (view) == 1 ? tv_widths.y : tv_widths.z) + (i)])
/* clang-format on */
#define TI_FETCH(index) (TV_COUNTED(16) tv_texels[tv_offsets.x + (index)])
#include "threeview/threeview_step.h"
#if TECHNIQUE == TRIVIEW_TECHNIQUE_TRUE_IMPOSTOR
#include "threeview/true_impostor_step.h"
#endif
#include "common/crossfade.h"
#include "common/shading.h"
#include "threeview/affine.h"
#include "threeview/billboard_hit.h"

__kernel void threeview_trace(const TraceFrame frame, __global const TraceImpostor* impostors,
                              __global const TraceInstance* instances,
                              __global const TracePlacement* placements, __global const int* tile_offsets,
                              __global const int* tile_items, __global const float* tile_depths,
                              __global const short4* tile_rects, __global const uchar* tiers,
                              __global const ushort* views, __global const TraceBillboard* billboards,
                              __global const float4* billboard_cells, __global const float4* billboard_texels,
                              __global const float4* texels, __global const float4* attributes,
                              __global float4* out_color, __global float2* out_depth,
                              __global float4* out_normal, __global int* out_iterations,
                              __global int* out_instance) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= frame.width || y >= frame.height) return;
  const int pixel = y * frame.width + x;

  /* Camera ray through the pixel centre; y grows downwards in the image. */
  const float u = (2.0f * (x + 0.5f) / frame.width - 1.0f) * frame.tan_half_fov_y * frame.aspect;
  const float v = (1.0f - 2.0f * (y + 0.5f) / frame.height) * frame.tan_half_fov_y;
  const float3 origin = load3(frame.position);
  const float3 forward = load3(frame.forward);
  const float3 dir = normalize(forward + u * load3(frame.right) + v * load3(frame.up));

  float best_t = TV_FAR;
  int best_instance = -1;
  float3 best_normal = (float3)(0.0f);
  float4 best_albedo = (float4)(0.0f);
#if OCCLUSION
  float best_occlusion = 1.0f;
#endif
  int iterations = 0;
#if TRACE_COUNT_BYTES
  int bytes = 0;
#endif
#if TRACE_STOP < 5
  float phase_sum = dir.x + dir.y + dir.z; /* keeps each phase's results live */
#endif

  const int tile = (y / frame.tile_size) * frame.tiles_x + x / frame.tile_size;
#if TRACE_STOP >= 1
  for (int k = tile_offsets[tile]; k < tile_offsets[tile + 1]; ++k) {
    TRACE_COUNT(4);
    if (tile_depths[k] > best_t) break; /* every later instance lies farther */
    /* Outside the instance's screen rectangle the pixel's ray misses its box: skip it
     * without reading the instance. */
    const int4 r = convert_int4(tile_rects[k]);
    TRACE_COUNT(8);
    if (x < r.x || y < r.y || x > r.z || y > r.w) continue;
    const int item = tile_items[k], index = TRIVIEW_ITEM_INDEX(item);
    TRACE_COUNT(4);
    int tier = TRIVIEW_ITEM_TIER(item);
#if CROSSFADE
    if (tier == TRIVIEW_TIER_CROSSFADE)
      tier = tv_fade_far(x, y, index, frame.frame_index, TRIVIEW_FADE_SHARE(tiers[index]))
                 ? TRIVIEW_TIER_BILLBOARD
                 : TRIVIEW_TIER_THREEVIEW;
#endif
    if (tier == TRIVIEW_TIER_SPLAT) {
      /* This pixel shows the object's mean albedo at its centre. */
      const TraceInstance instance = instances[index];
      const TracePlacement placement = placements[instance.placement];
      const TraceImpostor imp = impostors[placement.impostor];
      const float3 center =
          instance_to_world(&placement, &instance, 0.5f * (load3(imp.box_min) + load3(imp.box_max)));
      const float t = length(center - origin);
      if (t < best_t) {
        best_t = t;
        best_instance = index;
        best_normal = -dir;
        best_albedo = (float4)(imp.average_albedo[0], imp.average_albedo[1], imp.average_albedo[2],
                               imp.average_albedo[3]);
#if OCCLUSION
        best_occlusion = imp.average_occlusion;
#endif
      }
      continue;
    }
    if (tier == TRIVIEW_TIER_BILLBOARD) {
      const TraceInstance instance = instances[index];
      const TracePlacement placement = placements[instance.placement];
      float3 corners[4];
      int corner_count;
      const TvBillboardQuad quad =
          tv_billboard_quad(&billboards[impostors[placement.impostor].billboard], billboard_cells, &placement,
                            &instance, views[index], corners, &corner_count);
      const TvBillboardHit hit =
          tv_billboard_hit(&quad, billboard_texels, origin, dir, frame.near_plane, best_t);
      if (hit.texel >= 0) {
        best_t = hit.t;
        best_instance = index;
        best_normal = normalize(linear3(placement.normal_to_world, billboard_texels[2 * hit.texel + 1].xyz));
        best_albedo = (float4)(billboard_texels[2 * hit.texel].xyz, 1.0f);
#if OCCLUSION
        best_occlusion = impostors[placement.impostor].average_occlusion;
#endif
      }
      continue;
    }
    const TraceInstance instance = instances[index];
    const TracePlacement placement = placements[instance.placement];
    const TraceImpostor imp = impostors[placement.impostor];
    TRACE_COUNT((int)(sizeof(TraceInstance) + sizeof(TracePlacement) + sizeof(TraceImpostor)));
#if TRACE_STOP == 1
    phase_sum += placement.to_object[0] + imp.h;
    continue;
#endif
    const float3 o = instance_to_object(&placement, &instance, origin);
    const float3 d_scaled = linear3(placement.to_object, dir);
    const float scale = length(d_scaled); /* object units per world unit along this ray */
    const float3 d = d_scaled / scale;

    TvBox box;
    box.lo = load3(imp.box_min);
    box.hi = load3(imp.box_max);
    box.h = imp.h;
    box.bias = imp.bias;
    box.radius = imp.cylinder_radius;
    box.cells = (int3)(imp.cells[0], imp.cells[1], imp.cells[2]);
    const float2 span =
        tv_box_range(o, d, box.lo, box.hi, (float2)(frame.near_plane * scale, best_t * scale));
    if (!(span.x <= span.y)) continue;
#if TRACE_STOP == 2
    phase_sum += span.x + span.y;
    continue;
#endif

    const int3 offsets = (int3)(imp.texel_offset[0], imp.texel_offset[1], imp.texel_offset[2]);
    const int3 widths = (int3)(imp.cells[0], imp.cells[2], imp.cells[0]);
#if TECHNIQUE == TRIVIEW_TECHNIQUE_TRUE_IMPOSTOR
    const TiMarch m = ti_march(o, d, span, box, imp.layer_groups, frame.linear_steps, frame.binary_steps,
                               TRACE_DATA(texels, offsets, widths));
#else
    const TvMarch m = tv_march(o, d, span, box, frame.mode, frame.min_step, frame.max_iterations,
                               TRACE_DATA(texels, offsets, widths));
#endif
    iterations += m.iterations;
    if (m.hit == 0) continue;
#if TRACE_STOP == 3
    phase_sum += m.t;
    continue;
#endif
    const float t_world = m.t / scale;
    if (t_world >= best_t) continue;
    best_t = t_world;
    best_instance = index;

#if TECHNIQUE == TRIVIEW_TECHNIQUE_TRUE_IMPOSTOR
    const int attribute = 2 * (imp.layer_attributes + 4 * imp.layer_groups * m.texel + m.layer);
#else
    const float3 p = o + m.t * d;
    const TvSurface surface = tv_select_surface(p, d, m.cell, TRACE_DATA(texels, offsets, widths));
    const int i = surface.view == 1 ? m.cell.z : m.cell.x;
    const int j = surface.view == 2 ? m.cell.z : m.cell.y;
    const int view_offset = surface.view == 0 ? offsets.x : surface.view == 1 ? offsets.y : offsets.z;
    const int view_width = surface.view == 0 ? widths.x : surface.view == 1 ? widths.y : widths.z;
    const int attribute = 4 * (view_offset + j * view_width + i) + 2 * surface.back;
#endif
    const float3 n_object = attributes[attribute].xyz;
    best_normal = normalize(linear3(placement.normal_to_world, n_object));
    best_albedo = attributes[attribute + 1];
#if OCCLUSION
    best_occlusion = attributes[attribute].w;
#endif
    TRACE_COUNT(32);
#if TRACE_STOP == 4
    phase_sum += best_albedo.x + best_normal.x;
    best_instance = -1; /* no shading */
#endif
  }
#endif /* TRACE_STOP >= 1 */

  float4 color = (float4)(frame.background[0], frame.background[1], frame.background[2], frame.background[3]);
  if (best_instance >= 0) {
#if TEXTURE
    const float3 albedo = best_albedo.xyz;
#else
    const float3 albedo = (float3)(0.8f);
#endif
#if SHADING == 0
    float3 lit = albedo;
#if OCCLUSION
    lit *= best_occlusion;
#endif
#else
    float3 lit = albedo * load3(frame.ambient);
#if OCCLUSION
    lit *= best_occlusion; /* the ambient light's share only: the lights' is direct */
#endif
    const float3 to_eye = -dir;
    const float3 n = tv_facing(best_normal, to_eye);
    for (int l = 0; l < frame.light_count; ++l)
      lit += tv_light_term(albedo, n, to_eye, -load3(frame.light_direction[l]), load3(frame.light_color[l]),
                           SHADING == 2);
#endif
    color = (float4)(lit, 1.0f);
  }
#if TRACE_STOP < 5
  color = (float4)(phase_sum);
#endif
  out_color[pixel] = color;
#if OUT_DEPTH
  /* Linear: distance along the camera axis; GL: window depth in [0, 1] for near/far. */
  const float n_plane = frame.near_plane, f_plane = frame.far_plane;
  const float z_eye = best_instance >= 0 ? best_t * dot(dir, forward) : f_plane;
  const float gl_depth = tv_gl_depth(z_eye, n_plane, f_plane);
  out_depth[pixel] = (float2)(z_eye, best_instance >= 0 ? gl_depth : 1.0f);
#endif
#if OUT_NORMAL
  out_normal[pixel] = (float4)(best_normal, 0.0f);
#endif
#if OUT_ITERATIONS && TRACE_COUNT_BYTES
  out_iterations[pixel] = bytes;
#elif OUT_ITERATIONS
  out_iterations[pixel] = iterations;
#endif
#if OUT_INSTANCE
  out_instance[pixel] = best_instance;
#endif
}
