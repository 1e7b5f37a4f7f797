// out[i] = rotate(q[i], p[i]); points as vec4 (w unused) for 16-byte loads.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "shared.h"
#define QUATVK_INVALID_BINDING QUATVK_BATCH_BINDING_INVALID
#include "batch.glsl"

layout(std430, binding = 0) readonly buffer Q { vec4 q[]; };
layout(std430, binding = 1) readonly buffer P { vec4 p[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    vec4 qi = q[i], pi = vec4(p[i].xyz, 0.0);
    // One store, the invalid case selected (see interpolate.glsl).
    const bool valid = usable_quat(qi) && finite4(pi);
    result[i] = valid ? vec4(rotate(qi, pi.xyz), 0.0) : vec4(0.0);
    if (!valid) report_invalid(i);
}
