/* The raster path's billboard tier: for each listed (instance, atlas cell), the part of the
 * cell's quad its opaque texels cover (TraceAssets::billboard_cells) as two triangles, and the
 * whole quad for the fragment shader, which meets each pixel's ray with it as the compute path
 * does (threeview/billboard_quad.h in both). */
#include "common/tv_prelude_glsl.h"
#include "glsl/raster_frame.glsl"
#include "threeview/billboard_quad.h"

#include "glsl/raster_impostors.glsl"
layout(std430, binding = 5) readonly buffer Billboards { float billboard_data[]; };
layout(std430, binding = 6) readonly buffer BillboardCells { vec4 billboard_cells[]; };
layout(std430, binding = 8) readonly buffer DrawList { ivec2 draw_list[]; }; /* (instance, cell) */

flat out int instance;
flat out vec3 quad_corner;
flat out vec3 quad_u;
flat out vec3 quad_v;
flat out ivec3 quad_texels; /* the cell's first texel, texels per side, texels per atlas row */
flat out float average_occlusion;

/* Corner k of the part: bit 0 along the quad, bit 1 up it. */
const int kCorners[6] = int[6](0, 1, 3, 0, 3, 2);

int billboard_int(int b, int field) { return floatBitsToInt(billboard_data[b + field]); }

void main()
{
    instance = draw_list[gl_InstanceID].x;
    int cell = draw_list[gl_InstanceID].y;
    int imp = instance_impostor(instance) * IMPOSTOR_STRIDE;
    int b = floatBitsToInt(impostor_data[imp + IMPOSTOR_BILLBOARD]) * BILLBOARD_STRIDE;
    average_occlusion = impostor_data[imp + IMPOSTOR_AVERAGE_OCCLUSION];
    vec3 axis = vec3(billboard_data[b + BILLBOARD_AXIS], billboard_data[b + BILLBOARD_AXIS + 1],
                     billboard_data[b + BILLBOARD_AXIS + 2]);
    int cells = billboard_int(b, BILLBOARD_CELL_EXTENTS) + cell;
    vec4 extent = billboard_cells[2 * cells], shape = billboard_cells[2 * cells + 1];
    TvQuadEdges q = tv_cell_quad(axis, billboard_data[b + BILLBOARD_HALF_WIDTH], vec3(shape.x, 0.0f, shape.y),
                                 shape.z, shape.w);
    quad_corner = instance_to_world(instance, q.corner);
    quad_u = instance_linear(instance, PLACEMENT_TO_WORLD) * q.u;
    quad_v = instance_linear(instance, PLACEMENT_TO_WORLD) * q.v;
    int slices = billboard_int(b, BILLBOARD_SLICES), side = billboard_int(b, BILLBOARD_CELL);
    int row = slices * side;
    quad_texels = ivec3(billboard_int(b, BILLBOARD_TEXEL_OFFSET) + (cell / slices) * side * row + (cell % slices) * side,
                        side, row);
    int k = kCorners[gl_VertexID];
    vec3 p = quad_corner + ((k & 1) != 0 ? extent.y : extent.x) * quad_u + ((k & 2) != 0 ? extent.w : extent.z) * quad_v;
    gl_Position = view_projection * vec4(p, 1.0);
}
