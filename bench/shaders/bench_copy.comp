// The ceiling of a batch shader (quatvk bench): moves the bytes interpolate moves — reads a[i],
// b[i] (16 bytes each) and t[i] (4), writes out[i] (16) — with no arithmetic but an XOR, so
// nothing but memory access is left. 32-bit accesses (any device); bench_copy64 is the 64-bit twin.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "batch.glsl"

layout(std430, binding = 0) readonly buffer A { uvec4 a[]; };
layout(std430, binding = 1) readonly buffer B { uvec4 b[]; };
layout(std430, binding = 2) readonly buffer T { uint t[]; };
layout(std430, binding = 3) writeonly buffer Out { uvec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    result[i] = a[i] ^ b[i] ^ uvec4(t[i]);
}
