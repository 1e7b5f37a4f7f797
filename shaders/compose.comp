// out[i] = a[i] ⊗ b[i], or c ⊗ b[i] / a[i] ⊗ c with the constant c in pc.param.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "shared.h"
#define QUATVK_INVALID_BINDING QUATVK_BATCH_BINDING_INVALID
#include "batch.glsl"

const uint FLAG_CONSTANT_LEFT = QUATVK_FLAG_CONSTANT_LEFT, FLAG_CONSTANT_RIGHT = QUATVK_FLAG_CONSTANT_RIGHT;

layout(std430, binding = 0) readonly buffer A { vec4 a[]; };
layout(std430, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    vec4 l = (pc.flags & FLAG_CONSTANT_LEFT) != 0 ? pc.param : a[i];
    vec4 r = (pc.flags & FLAG_CONSTANT_RIGHT) != 0 ? pc.param : b[i];
    // One store, the invalid case selected (see interpolate.glsl).
    const bool valid = usable_quat(l) && usable_quat(r);
    result[i] = valid ? hamilton(l, r) : QUAT_IDENTITY;
    if (!valid) report_invalid(i);
}
