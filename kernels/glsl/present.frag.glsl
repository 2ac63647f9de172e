/* The display layer: a framebuffer's buffers, uploaded as textures (top row first), drawn
 * unchanged to the target with the image's top row at the top. texelFetch with no filtering,
 * so every value arrives bit for bit. ENCODE_SRGB 1 (a window) writes sRGB-encoded colour. */
layout(binding = 0) uniform sampler2D color_image;
layout(binding = 1) uniform sampler2D depth_image;
layout(binding = 2) uniform sampler2D normal_image;
layout(binding = 3) uniform isampler2D id_image;

layout(location = 0) out vec4 out_color;
layout(location = 1) out vec2 out_depth;
layout(location = 2) out vec4 out_normal;
layout(location = 3) out ivec2 out_ids;

float encode_srgb(float linear)
{
    float c = clamp(linear, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

ivec2 texel_of(ivec2 size)
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    return clamp(ivec2(p.x, size.y - 1 - p.y), ivec2(0), size - ivec2(1));
}

void main()
{
    ivec2 p = texel_of(textureSize(color_image, 0));
    vec4 c = texelFetch(color_image, p, 0);
#if ENCODE_SRGB
    c = vec4(encode_srgb(c.r), encode_srgb(c.g), encode_srgb(c.b), clamp(c.a, 0.0, 1.0));
#endif
    out_color = c;
    out_depth = texelFetch(depth_image, texel_of(textureSize(depth_image, 0)), 0).xy;
    out_normal = texelFetch(normal_image, texel_of(textureSize(normal_image, 0)), 0);
    out_ids = texelFetch(id_image, texel_of(textureSize(id_image, 0)), 0).xy;
}
