#ifndef TRIVIEW_TV_PRELUDE_GLSL_H
#define TRIVIEW_TV_PRELUDE_GLSL_H
/* The GLSL side of the small language the shared trace headers are written in (the OpenCL C
 * side is tv_prelude_cl.h): the same names, mapped to GLSL 4.50 types and constructors. */
#define TV_INLINE
#define TV_SHARED_FN
#define tv_uint uint
#define TV_VEC2(a, b) vec2((a), (b))
#define TV_VEC3(a, b, c) vec3((a), (b), (c))
#define TV_VEC4(a, b, c, d) vec4((a), (b), (c), (d))
#define TV_IVEC2(a, b) ivec2((a), (b))
#define TV_IVEC3(a, b, c) ivec3((a), (b), (c))
#define TV_ABS(x) abs(x)
#define TV_FLOAT(x) float(x)
#define TV_INT(x) int(x)
#define TV_UINT(x) uint(x)
#define TV_FLOOR_INT(x) int(floor(x))
/* clang-format off */
#define TV_STRUCT_BEGIN(name) struct name {
#define TV_STRUCT_END(name) };
/* clang-format on */
/* A large finite number: GLSL has no portable infinity. */
#define TV_FAR 3.0e38
/* Lanes (see tv_prelude_cl.h): one here. */
#define TV_LF float
#define TV_LI int
#define TV_LU uint
#define TV_LSPLAT(x) (x)
#define TV_LUSPLAT(x) (x)
#define TV_LANE0(x) (x)
#define TV_LSELECT(a, b, c) ((c) ? (b) : (a))
#define TV_LFLOAT(x) float(x)
#define TV_LFLOOR_INT(x) int(floor(x))
#endif
