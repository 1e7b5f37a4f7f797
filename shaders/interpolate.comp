// out[i] = MODE(a[i], b[i], t[i] or one t). One pipeline per mode (specialization constant).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "quat.glsl"
#include "batch.glsl"

// Same numbering as quatvk::GpuMode.
layout(constant_id = 0) const uint MODE = 2;
// 0 when the engine has checked that every t of the chunk is in [0,1]: slerp and matrix-power
// then skip the extrapolation code (same results).
layout(constant_id = 1) const uint EXTRAPOLATE = 1;
const uint MODE_LERP = 0, MODE_NLERP = 1, MODE_SLERP = 2, MODE_SLERP_FAST = 3, MODE_SLERP_TRIG = 4,
           MODE_MATRIX_POWER = 5;
const uint FLAG_T_PER_ELEMENT = 1;

layout(std430, binding = 0) readonly buffer A { vec4 a[]; };
layout(std430, binding = 1) readonly buffer B { vec4 b[]; };
layout(std430, binding = 2) readonly buffer T { float ts[]; };
layout(std430, binding = 3) writeonly buffer Out { vec4 result[]; };

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    float t = (pc.flags & FLAG_T_PER_ELEMENT) != 0 ? ts[i] : pc.param.x;
    vec4 qa = a[i], qb = b[i], r;
    if (MODE == MODE_LERP) r = lerp(qa, qb, t);
    else if (MODE == MODE_NLERP) r = nlerp(qa, qb, t);
    else if (MODE == MODE_SLERP_FAST) r = slerp_fast(qa, qb, t);
    else if (MODE == MODE_SLERP_TRIG) r = slerp_trig(qa, qb, t);
    else if (EXTRAPOLATE == 0) r = slerp_no_extrapolation(qa, qb, t);  // slerp, matrix-power
    else if (MODE == MODE_MATRIX_POWER) r = matrix_power(qa, qb, t);
    else r = slerp(qa, qb, t);
    result[i] = r;
}
