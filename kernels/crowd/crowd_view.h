#ifndef TRIVIEW_CROWD_VIEW_H
#define TRIVIEW_CROWD_VIEW_H
/* What a character looks like from the camera, written once for the compute path (OpenCL C)
 * and the raster path (GLSL) in the language of tv_prelude_cl.h: its heading, the atlas view
 * (slice, stack) nearest the view direction, its animation frame and its tint. Needs
 * crowd_character.h. */

#define CROWD_TWO_PI 6.28318530717958647692f

/* The view selection below is written over lanes (tv_prelude_cl.h): eight characters at once
 * on the compute path, one in GLSL. */

/* The heading as an angle: turning by it adds it to every azimuth. */
TV_INLINE TV_LF crowd_heading_angle(TV_LU pose) {
  return TV_LFLOAT(CROWD_HEADING(pose)) * (CROWD_TWO_PI / 65536.0f);
}

/* sin x for |x| <= pi / 2 within 1e-7 (Taylor to x^13), x2 = x * x, for any float type: the
 * lanes of the view selection, the vec2 of the heading and the vec3 of the tint, each in one
 * vector evaluation. Coefficients +-1 / n! as multiplications: strict IEEE keeps divisions.
 * cos x = 1 - 2 sin^2(x / 2) for |x| <= pi. Polynomials, the same on both paths and free of
 * the library's argument reduction, which cost more than the rest of a far billboard's setup. */
/* clang-format off */
#define CROWD_SIN_HALF_PI(x, x2)                                                                     \
    ((x) * (1.0f + (x2) * (-1.66666667e-1f +                                                         \
                           (x2) * (8.33333333e-3f +                                                  \
                                   (x2) * (-1.98412698e-4f +                                         \
                                           (x2) * (2.75573192e-6f +                                  \
                                                   (x2) * (-2.50521084e-8f + (x2) * 1.60590438e-10f)))))))
/* clang-format on */

TV_INLINE TV_LF crowd_cos_pi(TV_LF x) {
  const TV_LF h = 0.5f * x, h2 = h * h;
  const TV_LF s = CROWD_SIN_HALF_PI(h, h2);
  return 1.0f - 2.0f * s * s;
}

/* Heading h turns model +z towards world +x: world = (x c + z s, y, -x s + z c). The quadrant
 * is exact in the 16-bit heading, the rest a polynomial. */
TV_STRUCT_BEGIN(CrowdHeadingLanes)
  TV_LF c;
  TV_LF s;
TV_STRUCT_END(CrowdHeadingLanes)

/* The heading's cosine and sine, in lanes: the tile pass shades eight pixels of a column at
 * once, often of several billboards. */
TV_INLINE CrowdHeadingLanes crowd_heading_lanes(TV_LU pose) {
  const TV_LU h = CROWD_HEADING(pose);
  const TV_LF r = TV_LFLOAT(h & 0x3fffu) * (CROWD_TWO_PI / 65536.0f); /* [0, pi/2) */
  const TV_LF q = 1.57079632679489662f - r, r2 = r * r, q2 = q * q;
  const TV_LF sq = CROWD_SIN_HALF_PI(r, r2), cq = CROWD_SIN_HALF_PI(q, q2);
  /* Turned by the quadrant: a quarter turn for the odd ones, a half turn (a sign, exact) for
   * the last two. Selects and a product, not a branch per quadrant: headings are random. */
  const TV_LU quadrant = h >> 14;
  const TV_LF sign = 1.0f - 2.0f * TV_LFLOAT(quadrant >> 1);
  CrowdHeadingLanes cs;
  cs.c = TV_LSELECT(cq, -sq, (quadrant & 1u) != 0u) * sign;
  cs.s = TV_LSELECT(sq, cq, (quadrant & 1u) != 0u) * sign;
  return cs;
}

TV_INLINE vec2 crowd_heading_cs(tv_uint pose) {
  const CrowdHeadingLanes cs = crowd_heading_lanes(TV_LUSPLAT(pose));
  return TV_VEC2(TV_LANE0(cs.c), TV_LANE0(cs.s));
}
TV_INLINE vec3 crowd_to_world(vec2 cs, vec3 m) {
  return TV_VEC3(m.x * cs.x + m.z * cs.y, m.y, -m.x * cs.y + m.z * cs.x);
}
TV_INLINE vec3 crowd_to_model(vec2 cs, vec3 w) {
  return TV_VEC3(w.x * cs.x - w.z * cs.y, w.y, w.x * cs.y + w.z * cs.x);
}

/* atan2(y, x) within 1e-5 radians (Abramowitz and Stegun 4.4.49 on the octant), the same
 * arithmetic on both paths and a fraction of a library atan2's cost, paid per character. */
TV_INLINE TV_LF crowd_atan2(TV_LF y, TV_LF x) {
  const TV_LF ax = TV_ABS(x), ay = TV_ABS(y);
  const TV_LF big = max(ax, ay);
  /* 0 / 0 in a lane where both are 0 is masked out at the end. */
  const TV_LF r = min(ax, ay) / big, r2 = r * r;
  TV_LF a = r * (0.9998660f + r2 * (-0.3302995f + r2 * (0.1801410f + r2 * (-0.0851330f + r2 * 0.0208351f))));
  a = TV_LSELECT(a, 1.57079632679489662f - a, ay > ax);
  a = TV_LSELECT(a, 3.14159265358979324f - a, x < 0.0f);
  a = TV_LSELECT(a, -a, y < 0.0f);
  return TV_LSELECT(a, TV_LSPLAT(0.0f), big == 0.0f);
}

/* The atlas view nearest (largest dot product) to the direction towards the camera, given by
 * its azimuth a (from +z towards +x, in the character's frame), its horizontal length and its
 * height, as stack * slices + slice. For any stack the nearest slice is the nearest azimuth;
 * along that slice the dot product is R cos(e - peak) with peak = atan2(height, horizontal
 * cos(da)), so the best stack is the one whose centre is nearest the peak. Stack j is centred
 * at elevation_min + (j + 0.5) elevation_step. */
TV_INLINE TV_LI crowd_view_of(int slices, int stacks, float elevation_min, float elevation_step, TV_LF a,
                              TV_LF horizontal, TV_LF height) {
  const float slice_angle = CROWD_TWO_PI / TV_FLOAT(slices);
  TV_LI slice = TV_LFLOOR_INT(a * (TV_FLOAT(slices) / CROWD_TWO_PI) + 0.5f);
  const TV_LF da = a - TV_LFLOAT(slice) * slice_angle; /* |da| <= pi */
  /* a is in (-3 pi, pi]: wrapped into [0, slices) by whole turns (GLSL leaves % of
   * negatives undefined). */
  slice = TV_LSELECT(slice, slice + slices, slice < 0);
  slice = TV_LSELECT(slice, slice + slices, slice < 0);
  slice = TV_LSELECT(slice, slice - slices, slice >= slices);
  const TV_LF peak = crowd_atan2(height, horizontal * crowd_cos_pi(da));
  const TV_LI stack = clamp(TV_LFLOOR_INT((peak - elevation_min) / elevation_step), 0, stacks - 1);
  return stack * slices + slice;
}

/* The view (stack * slices + slice) of a character whose pose is `pose` seen along (x, y, z),
 * world, from its centre towards the camera: in the character's frame the camera's azimuth is
 * the world's less the heading. */
TV_INLINE TV_LI crowd_view_toward(int slices, int stacks, float elevation_min, float elevation_step,
                                  TV_LU pose, TV_LF x, TV_LF y, TV_LF z) {
  const TV_LF horizontal = sqrt(x * x + z * z);
  return crowd_view_of(slices, stacks, elevation_min, elevation_step,
                       crowd_atan2(x, z) - crowd_heading_angle(pose), horizontal, y);
}

/* The atlas frame of an animation phase (units of one cycle / 65536). */
TV_INLINE int crowd_frame_index(tv_uint phase, int frames) { return TV_INT((phase * TV_UINT(frames)) >> 16); }

/* crowd_variation in lanes. */
TV_INLINE TV_LU crowd_variation_lanes(tv_uint seed, TV_LU id, tv_uint what) {
  CROWD_VARIATION_STEPS(id, seed, what);
  return id;
}

TV_STRUCT_BEGIN(CrowdTintLanes)
  TV_LF r;
  TV_LF g;
  TV_LF b;
TV_STRUCT_END(CrowdTintLanes)

/* A tint channel: 0.55 + 0.45 cos(2 pi t), from t less its nearest whole turn. */
TV_INLINE TV_LF crowd_tint_channel(TV_LF t) {
  const TV_LF r = CROWD_TWO_PI * (t - floor(t + 0.5f));
  const TV_LF a = 0.5f * r, a2 = a * a;
  const TV_LF s = CROWD_SIN_HALF_PI(a, a2); /* cos r = 1 - 2 sin^2(r / 2), as crowd_cos_pi */
  return 0.55f + 0.45f * (1.0f - 2.0f * s * s);
}

/* The per-character colour, in lanes: a hue h from the character's id and the crowd's seed, the
 * channels at t = h + k / 3. */
TV_INLINE CrowdTintLanes crowd_tint_lanes(tv_uint seed, TV_LU id) {
  const TV_LF h = TV_LFLOAT(crowd_variation_lanes(seed, id, CROWD_VARY_COLOR) & 0xffffu) / 65536.0f;
  CrowdTintLanes tint;
  tint.r = crowd_tint_channel(h);
  tint.g = crowd_tint_channel(h + 0.333333f);
  tint.b = crowd_tint_channel(h + 0.666667f);
  return tint;
}

/* The per-character size (crowd.scale), in lanes: lo + range u, u in [0, 1) in steps of
 * 2^-16 from the character's id and the crowd's seed, so the same on both paths and the host. */
TV_INLINE TV_LF crowd_scale_lanes(tv_uint seed, TV_LU id, float lo, float range) {
  const TV_LF u = TV_LFLOAT(crowd_variation_lanes(seed, id, CROWD_VARY_SCALE) & 0xffffu) * (1.0f / 65536.0f);
  return lo + range * u;
}

TV_INLINE vec3 crowd_tint(tv_uint seed, tv_uint id) {
  const CrowdTintLanes tint = crowd_tint_lanes(seed, TV_LUSPLAT(id));
  return TV_VEC3(TV_LANE0(tint.r), TV_LANE0(tint.g), TV_LANE0(tint.b));
}
#endif
