#ifndef TRIVIEW_CROWD_COVERAGE_H
#define TRIVIEW_CROWD_COVERAGE_H
/* Which pixels a primitive covers, as the billboard pass and the triangles find them: the
 * pixel centres within screen bounds, and convex polygons cut to the near plane. Included by
 * crowd_billboards.cl and crowd_geometry.cl. */
#include "crowd/crowd_shared.h"

/* Inclusive pixel ranges whose centres may fall in [lo, hi], eight in lanes, clamped to [0,
 * size - 1]: ceil and floor by truncation of non-negative values, the same range for a
 * fraction of the cost of the library's rounding (paid per triangle and billboard). NaN
 * bounds give an empty range. The first pixels; the last in *last. */
inline int8 pixel_spans(float8 lo, float8 hi, int size, int8* last) {
  const float8 l = lo - 0.5f, h = hi - 0.5f;
  const float8 c = min(l, (float)size);
  const int8 whole = convert_int8(c); /* masked where l <= 0, as below where h < 0 */
  *last = select((int8)(-1), convert_int8(min(h, (float)(size - 1))), h >= 0.0f);
  return select((int8)(0), whole - (convert_float8(whole) < c), l > 0.0f);
}

/* One range, as its lane of pixel_spans finds it. */
inline int2 pixel_span(float lo, float hi, int size) {
  int8 last;
  const int8 first = pixel_spans((float8)(lo), (float8)(hi), size, &last);
  return (int2)(first.s0, last.s0);
}

/* The convex polygon v[0 .. n - 1] (camera space) cut to z >= near (Sutherland-Hodgman), as
 * a raster path clips: its up to n + 1 corners into out; returns how many. */
inline int cut_to_near_plane(__constant CrowdFrame* f, const float3* v, int n, float3* out) {
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    const float3 a = v[k], b = v[k + 1 == n ? 0 : k + 1];
    const int in_a = a.z >= f->near_plane, in_b = b.z >= f->near_plane;
    if (in_a) out[kept++] = a;
    if (in_a != in_b) {
      float3 c = a + (b - a) * ((f->near_plane - a.z) / (b.z - a.z));
      c.z = f->near_plane;
      out[kept++] = c;
    }
  }
  return kept;
}

#endif
