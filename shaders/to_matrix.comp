// out[i] = [R(q[i]) | T[i]] as three vec4 rows; q normalized first.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "shared.h"
#define QUATVK_INVALID_BINDING QUATVK_BATCH_BINDING_INVALID
#include "batch.glsl"

const uint FLAG_TRANSLATION = QUATVK_FLAG_TRANSLATION;

layout(std430, binding = 0) readonly buffer Q { vec4 q[]; };
layout(std430, binding = 1) readonly buffer T { vec4 translation[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 rows[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    vec4 qi = q[i];
    vec3 tr = (pc.flags & FLAG_TRANSLATION) != 0 ? translation[i].xyz : vec3(0.0);
    if (!(usable_quat(qi) && finite4(vec4(tr, 0.0)))) {
        report_invalid(i);
        qi = QUAT_IDENTITY;
        tr = vec3(0.0);
    }
    mat3 m = matrix_from_quat(normalize(qi));
    rows[3 * i + 0] = vec4(m[0][0], m[1][0], m[2][0], tr.x);
    rows[3 * i + 1] = vec4(m[0][1], m[1][1], m[2][1], tr.y);
    rows[3 * i + 2] = vec4(m[0][2], m[1][2], m[2][2], tr.z);
}
