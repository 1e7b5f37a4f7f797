// 3×4 affine rows [R·S | T] (Mat3x4 in C++): composing a joint's local transform under its
// parent's rows, and the skinning rows. No bindings: shared by the fused sampler
// (anim_sample.glsl) and the stage shaders (anim_local_to_model.comp, anim_skin.comp).
#ifndef QUATVK_AFFINE_GLSL
#define QUATVK_AFFINE_GLSL

#include "quat.glsl"

// model rows = parent rows · [R·S | T] (parent rows: p0..p2, or none for a root), in m0..m2.
void compose_rows(bool has_parent, vec4 p0, vec4 p1, vec4 p2, vec4 r, vec4 tr, vec4 sc, out vec4 m0, out vec4 m1,
                  out vec4 m2) {
    // [R·S | T] from a unit quaternion (quat.glsl's matrix_from_quat; columns: R[c][r]).
    mat3 R = matrix_from_quat(r);
    m0 = vec4(R[0][0] * sc.x, R[1][0] * sc.y, R[2][0] * sc.z, tr.x);
    m1 = vec4(R[0][1] * sc.x, R[1][1] * sc.y, R[2][1] * sc.z, tr.y);
    m2 = vec4(R[0][2] * sc.x, R[1][2] * sc.y, R[2][2] * sc.z, tr.z);
    if (has_parent) {
        // Row r of P·L = P_r0·L_0 + P_r1·L_1 + P_r2·L_2 + (0,0,0,P_r3), as multiply() on the CPU.
        vec4 n0 = p0.x * m0 + p0.y * m1 + p0.z * m2 + vec4(0.0, 0.0, 0.0, p0.w);
        vec4 n1 = p1.x * m0 + p1.y * m1 + p1.z * m2 + vec4(0.0, 0.0, 0.0, p1.w);
        vec4 n2 = p2.x * m0 + p2.y * m1 + p2.z * m2 + vec4(0.0, 0.0, 0.0, p2.w);
        m0 = n0; m1 = n1; m2 = n2;
    }
}

// Row of model · inverse bind (b0..b2: the inverse bind's rows).
vec4 skin_row(vec4 m, vec4 b0, vec4 b1, vec4 b2) {
    return m.x * b0 + m.y * b1 + m.z * b2 + vec4(0.0, 0.0, 0.0, m.w);
}

#endif
