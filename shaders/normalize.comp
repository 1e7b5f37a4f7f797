// out[i] = q[i]/|q[i]| with status[i] = 0; identity and 1 (zero) or 2 (NaN/Inf) where it cannot be.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "batch.glsl"
#include "input_check.h"

layout(std430, binding = 0) readonly buffer Q { vec4 q[]; };
layout(std430, binding = 1) writeonly buffer Out { vec4 result[]; };
layout(std430, binding = 2) writeonly buffer Status { uint status[]; };

const uint STATUS_OK = QUATVK_STATUS_OK, STATUS_ZERO = QUATVK_STATUS_ZERO, STATUS_NOT_FINITE = QUATVK_STATUS_NOT_FINITE;

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    vec4 v = q[i];
    // Scale by the largest magnitude first so tiny and huge (finite) inputs normalize too.
    float m = max(max(abs(v.x), abs(v.y)), max(abs(v.z), abs(v.w)));
    uint s = STATUS_OK;
    // The batch engine's one input test (input_check.h; CPU: |q| < FLT_MIN is zero).
    if (!finite4(v)) s = STATUS_NOT_FINITE;
    else if (!nonzero4(v)) s = STATUS_ZERO;
    vec4 r = QUAT_IDENTITY;
    if (s == STATUS_OK) {
        vec4 u = v / m;
        r = u / sqrt(dot(u, u));
    }
    result[i] = r;
    status[i] = s;
}
