// out[i] = rotate(q[i], p[i]); points as vec4 (w unused) for 16-byte loads.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "batch.glsl"

layout(std430, binding = 0) readonly buffer Q { vec4 q[]; };
layout(std430, binding = 1) readonly buffer P { vec4 p[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    result[i] = vec4(rotate(q[i], p[i].xyz), 0.0);
}
