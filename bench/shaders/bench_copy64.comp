// bench_copy with 64-bit result writes (devices with shaderInt64), as interpolate_texel64.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "batch.glsl"
#include "words64.glsl"

layout(binding = 0) uniform usamplerBuffer a;
layout(binding = 1) uniform usamplerBuffer b;
layout(binding = 2) uniform usamplerBuffer t;
layout(std430, binding = 3) writeonly buffer Out { u64vec2 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    uvec4 v = texelFetch(a, int(i)) ^ texelFetch(b, int(i)) ^ uvec4(texelFetch(t, int(i)).x);
    result[i] = u64vec2(pack64(v.xy), pack64(v.zw));
}
