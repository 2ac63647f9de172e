#ifndef TRIVIEW_BILLBOARD_QUAD_H
#define TRIVIEW_BILLBOARD_QUAD_H
/* The billboard tier's geometry, written once for OpenCL C (billboard_hit.h, the compute path)
 * and GLSL (raster_billboard.*.glsl, the raster path) in the prelude's names: an atlas cell's
 * quad, the plane its texels were projected onto, and where a ray meets it. */

/* A quad: a corner and its two edges u (along, left to right) and v (up, bottom to top). */
TV_STRUCT_BEGIN(TvQuadEdges)
  vec3 corner;
  vec3 u;
  vec3 v;
TV_STRUCT_END(TvQuadEdges)

/* The object-space quad of a cell: the vertical plane through `axis`, `half_width` either side
 * of it along `along` (the slice's direction, y = 0), from height `bottom` to `top`. */
TV_INLINE TvQuadEdges tv_cell_quad(vec3 axis, float half_width, vec3 along, float bottom, float top) {
  TvQuadEdges q;
  q.corner = axis - half_width * along + TV_VEC3(0.0f, bottom, 0.0f);
  q.u = 2.0f * half_width * along;
  q.v = TV_VEC3(0.0f, top - bottom, 0.0f);
  return q;
}

/* Where the ray from `origin` along `dir` meets the plane of the world-space quad `q`: x the
 * distance along the ray, y and z the quad's coordinates (in [0, 1) on it, v from the bottom);
 * x is TV_FAR where the ray runs along the plane. */
TV_INLINE vec3 tv_quad_crossing(TvQuadEdges q, vec3 origin, vec3 dir) {
  vec3 n = cross(q.u, q.v);
  float facing = dot(dir, n);
  if (facing == 0.0f) return TV_VEC3(TV_FAR, -1.0f, -1.0f);
  float t = dot(q.corner - origin, n) / facing;
  float uu = dot(q.u, q.u), uv = dot(q.u, q.v), vv = dot(q.v, q.v), det = uu * vv - uv * uv;
  vec3 p = origin + t * dir - q.corner;
  return TV_VEC3(t, dot(p, (vv * q.u - uv * q.v) / det), dot(p, (uu * q.v - uv * q.u) / det));
}

/* The texel of a cell of `side` texels at quad coordinates (u, v) in [0, 1), as row-major
 * offsets: column, then row from the top. */
TV_INLINE int tv_cell_texel(float u, float v, int side, int first_texel, int row_texels) {
  int x = min(side - 1, TV_INT(u * TV_FLOAT(side)));
  int y = min(side - 1, TV_INT((1.0f - v) * TV_FLOAT(side)));
  return first_texel + y * row_texels + x;
}

#endif
