// The ceiling of a batch shader (quatvk bench): moves the bytes interpolate moves, the way the
// engine's default shader moves them — a[i], b[i] (16 bytes each) and t[i] (4) read through
// uniform texel buffers, out[i] (16) written to a storage buffer — with no arithmetic but an
// XOR. 32-bit writes (any device); bench_copy64 writes 64-bit words, as interpolate_texel64.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "batch.glsl"

layout(binding = 0) uniform usamplerBuffer a;
layout(binding = 1) uniform usamplerBuffer b;
layout(binding = 2) uniform usamplerBuffer t;
layout(std430, binding = 3) writeonly buffer Out { uvec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    result[i] = texelFetch(a, int(i)) ^ texelFetch(b, int(i)) ^ uvec4(texelFetch(t, int(i)).x);
}
