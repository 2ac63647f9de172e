#ifndef TRIVIEW_CROWD_TRIANGLE_H
#define TRIVIEW_CROWD_TRIANGLE_H
/* A near triangle's forms, as its rasterization and its shading use them: its vertices back in
 * camera space from their screen form, its barycentric weights as linear forms in pixel
 * centres, and the weights where a pixel's ray meets it (for triangles the near plane cuts).
 * Included by crowd_geometry.cl and crowd_geometry_shading.h. */
#include "crowd/crowd_shared.h"

/* A vertex's camera-space position from its screen form (see crowd_screen_vertex). */
inline float3 vertex_view(__constant CrowdFrame* f, float4 s) {
  if (s.w != 0.0f) return s.xyz;
  return (float3)((s.x - 0.5f * f->width) * s.z / f->focal[0], (0.5f * f->height - s.y) * s.z / f->focal[1],
                  s.z);
}

/* The barycentric weights (of vertices 0 and 1) of the point a triangle, given by its
 * camera-space vertices, shows at pixel (x, y): the pixel's ray met with the triangle's plane
 * (Moller-Trumbore). For triangles cut by the near plane, whose screen forms do not span it. */
inline float2 ray_triangle_weights(__constant CrowdFrame* f, float3 v0, float3 v1, float3 v2, int x, int y) {
  const float3 d = (float3)((x + 0.5f - 0.5f * f->width) / f->focal[0],
                            (0.5f * f->height - (y + 0.5f)) / f->focal[1], 1.0f);
  const float3 e1 = v1 - v0, e2 = v2 - v0, p = cross(d, e2), q = cross(-v0, e1);
  const float det = dot(e1, p);
  if (det == 0.0f) return (float2)(1.0f / 3.0f); /* edge-on to the ray: any point of it */
  const float inv = 1.0f / det;
  const float b1 = dot(-v0, p) * inv, b2 = dot(d, q) * inv;
  return (float2)(1.0f - b1 - b2, b1);
}

/* A projected triangle's barycentrics as linear forms in pixel centres, w0 = a0 px + b0 py + c0
 * and w1 likewise, and its vertices' 1/z. */
typedef struct {
  float a0, b0, c0, a1, b1, c1;
  float3 iz;
} CrowdTriangleSetup;

inline CrowdTriangleSetup crowd_triangle_setup(float3 s0, float3 s1, float3 s2, float inv_area) {
  CrowdTriangleSetup t;
  t.a0 = (s1.y - s2.y) * inv_area;
  t.b0 = (s2.x - s1.x) * inv_area;
  t.c0 = (s1.x * s2.y - s2.x * s1.y) * inv_area;
  t.a1 = (s2.y - s0.y) * inv_area;
  t.b1 = (s0.x - s2.x) * inv_area;
  t.c1 = (s2.x * s0.y - s0.x * s2.y) * inv_area;
  t.iz = (float3)(1.0f / s0.z, 1.0f / s1.z, 1.0f / s2.z);
  return t;
}

#endif
