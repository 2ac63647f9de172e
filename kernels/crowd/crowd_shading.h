#ifndef TRIVIEW_CROWD_SHADING_H
#define TRIVIEW_CROWD_SHADING_H
/* How the crowd's surfaces are lit (common/shading.h's model, SHADING 0/1/2): one pixel, for
 * near triangles and the ground, or eight in lanes, for the tiles' billboard pixels; the two
 * must give the same colours. Included by crowd_outputs.h and crowd_tiles.cl. */
#include "crowd/crowd_options.h"
#include "common/tv_prelude_cl.h"
#include "crowd/crowd_shared.h"
#include "common/shading.h"
#include "crowd/crowd_lanes.h"

/* The lit colour of a surface of colour albedo and normal n seen along the ray d. */
inline float3 shade_surface(__constant CrowdFrame* f, float3 d, float3 albedo, float3 n) {
#if SHADING == 0
  return albedo;
#else
  float3 lit = albedo * (float3)(f->ambient[0], f->ambient[1], f->ambient[2]);
  /* Lambert needs only which side the eye is on: no square root per pixel. */
  const float3 to_eye = SHADING == 2 ? -normalize(d) : -d;
  const float3 nf = tv_facing(n, to_eye);
  for (int l = 0; l < f->light_count; ++l)
    lit += tv_light_term(
        albedo, nf, to_eye,
        -(float3)(f->light_direction[l][0], f->light_direction[l][1], f->light_direction[l][2]),
        (float3)(f->light_color[l][0], f->light_color[l][1], f->light_color[l][2]), SHADING == 2);
  return lit;
#endif
}

/* shade_surface for eight pixels at once. */
inline CrowdLanes3 shade_surface_lanes(__constant CrowdFrame* f, CrowdLanes3 d, CrowdLanes3 albedo,
                                       CrowdLanes3 n) {
#if SHADING == 0
  return albedo;
#else
  CrowdLanes3 lit = {albedo.x * f->ambient[0], albedo.y * f->ambient[1], albedo.z * f->ambient[2]};
  const CrowdLanes3 to_eye =
      SHADING == 2 ? lanes_normalize((CrowdLanes3){-d.x, -d.y, -d.z}) : (CrowdLanes3){-d.x, -d.y, -d.z};
  const int8 away = lanes_dot(n, to_eye) < 0.0f; /* two-sided, as tv_facing */
  n = (CrowdLanes3){select(n.x, -n.x, away), select(n.y, -n.y, away), select(n.z, -n.z, away)};
  for (int l = 0; l < f->light_count; ++l) {
    const float3 to_light =
        -(float3)(f->light_direction[l][0], f->light_direction[l][1], f->light_direction[l][2]);
    const float3 light = (float3)(f->light_color[l][0], f->light_color[l][1], f->light_color[l][2]);
    const float8 diffuse = TV_DIFFUSE(n.x * to_light.x + n.y * to_light.y + n.z * to_light.z);
    float8 r = albedo.x * light.x * diffuse, g = albedo.y * light.y * diffuse,
           b = albedo.z * light.z * diffuse;
#if SHADING == 2
    const CrowdLanes3 halfway =
        lanes_normalize((CrowdLanes3){to_light.x + to_eye.x, to_light.y + to_eye.y, to_light.z + to_eye.z});
    const float8 highlight = TV_HIGHLIGHT(lanes_dot(n, halfway));
    r += TV_HIGHLIGHT_WEIGHT * light.x * highlight;
    g += TV_HIGHLIGHT_WEIGHT * light.y * highlight;
    b += TV_HIGHLIGHT_WEIGHT * light.z * highlight;
#endif
    lit.x += r, lit.y += g, lit.z += b;
  }
  return lit;
#endif
}

#endif
