// Benchmark only (bench/bench_batch.cpp): the slerp of interpolate.comp over three buffer layouts
// and several elements per invocation, to choose the engine's layout by measurement.
//   LAYOUT 0: one vec4 per quaternion (what the engine uses)
//   LAYOUT 1: one float array per component (planes x…, y…, z…, w… of n each)
//   LAYOUT 2: interleaved struct {vec4 a; vec4 b; float t;} per element (48 bytes)
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "batch.glsl"

layout(constant_id = 0) const uint LAYOUT = 0;
layout(constant_id = 1) const uint PER_INVOCATION = 1;

struct Pair {
    vec4 a;
    vec4 b;
    float t;
};

layout(std430, binding = 0) readonly buffer A4 { vec4 a4[]; };
layout(std430, binding = 1) readonly buffer B4 { vec4 b4[]; };
layout(std430, binding = 2) readonly buffer T1 { float t1[]; };
layout(std430, binding = 3) writeonly buffer O4 { vec4 o4[]; };
layout(std430, binding = 4) readonly buffer AP { float ap[]; };
layout(std430, binding = 5) readonly buffer BP { float bp[]; };
layout(std430, binding = 6) writeonly buffer OP { float op[]; };
layout(std430, binding = 7) readonly buffer IL { Pair il[]; };

void main() {
    uint n = pc.count;
    uint lanes = (n + PER_INVOCATION - 1) / PER_INVOCATION;
    uint g = gl_GlobalInvocationID.x;
    if (g >= lanes) return;
    for (uint k = 0; k < PER_INVOCATION; ++k) {
        uint i = g + k * lanes;  // neighbouring lanes touch neighbouring elements
        if (i >= n) return;
        if (LAYOUT == 0) {
            o4[i] = slerp(a4[i], b4[i], t1[i]);
        } else if (LAYOUT == 1) {
            vec4 a = vec4(ap[i], ap[n + i], ap[2 * n + i], ap[3 * n + i]);
            vec4 b = vec4(bp[i], bp[n + i], bp[2 * n + i], bp[3 * n + i]);
            vec4 r = slerp(a, b, t1[i]);
            op[i] = r.x;
            op[n + i] = r.y;
            op[2 * n + i] = r.z;
            op[3 * n + i] = r.w;
        } else {
            Pair p = il[i];
            o4[i] = slerp(p.a, p.b, p.t);
        }
    }
}
