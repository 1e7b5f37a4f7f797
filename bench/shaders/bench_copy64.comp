// bench_copy with 64-bit accesses (devices with shaderInt64), as interpolate64 reads and writes:
// the ceiling the engine's default path on such a device is measured against.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "batch.glsl"

layout(std430, binding = 0) readonly buffer A { u64vec2 a[]; };
layout(std430, binding = 1) readonly buffer B { u64vec2 b[]; };
layout(std430, binding = 2) readonly buffer T { uint t[]; };
layout(std430, binding = 3) writeonly buffer Out { u64vec2 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    result[i] = a[i] ^ b[i] ^ u64vec2(uint64_t(t[i]));
}
