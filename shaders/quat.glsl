// Quaternion functions of the GPU engine: the GLSL twins of include/quatvk/rotation.hpp, with the same
// names and conventions. A quaternion is a vec4 (x, y, z, w) = w + xi + yj + zk, as glm::quat is in
// memory; Hamilton product (i·j = k); a unit q rotates p as q ⊗ (0,p) ⊗ q̄.
//
// Accuracy policy: only +, −, ×, /, sqrt and inversesqrt, whose error bounds the Vulkan spec
// states tightly (correctly rounded, 2.5 ULP, 2 ULP). Trigonometric built-ins may be off by 2^-11
// (sin/cos) or 4096 ULP (acos) on a conformant driver, so only slerp_trig uses them.
// `precise` keeps the compiler from fusing or reordering where the result depends on it.
#ifndef QUATVK_QUAT_GLSL
#define QUATVK_QUAT_GLSL
#extension GL_EXT_control_flow_attributes : enable

#include "shared.h"

const vec4 QUAT_IDENTITY = vec4(0.0, 0.0, 0.0, 1.0);

// a ⊗ b
vec4 hamilton(vec4 a, vec4 b) {
    return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

vec4 conjugate(vec4 q) { return vec4(-q.xyz, q.w); }

// p + 2w(v×p) + 2v×(v×p) for unit q (as quatvk::rotate).
vec3 rotate(vec4 q, vec3 p) {
    vec3 u = cross(q.xyz, p);
    vec3 uu = cross(q.xyz, u);
    return p + 2.0 * (q.w * u + uu);
}

// Rotation matrix of unit q, as quatvk::matrix_from_quat (columns: m[c][r]).
mat3 matrix_from_quat(vec4 q) {
    float x = q.x, y = q.y, z = q.z, w = q.w;
    float xx = x * x, yy = y * y, zz = z * z;
    float xy = x * y, xz = x * z, yz = y * z, wx = w * x, wy = w * y, wz = w * z;
    return mat3(vec3(1.0 - 2.0 * (yy + zz), 2.0 * (xy + wz), 2.0 * (xz - wy)),
                vec3(2.0 * (xy - wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz + wx)),
                vec3(2.0 * (xz + wy), 2.0 * (yz - wx), 1.0 - 2.0 * (xx + yy)));
}

// Unit quaternion (w ≥ 0) of rotation matrix m (columns: m[c][r]) by Shepperd's method, as
// quatvk::quat_from_matrix: the square root of the largest of 4w², 4x², 4y², 4z², the others from
// off-diagonal sums, then normalized.
vec4 quat_from_matrix(mat3 m) {
    float r00 = m[0][0], r11 = m[1][1], r22 = m[2][2];
    float tr = r00 + r11 + r22;
    vec4 q;
    if (tr >= r00 && tr >= r11 && tr >= r22) {
        float f = 2.0 * sqrt(max(1.0 + tr, 0.0));
        q = vec4((m[1][2] - m[2][1]) / f, (m[2][0] - m[0][2]) / f, (m[0][1] - m[1][0]) / f, f / 4.0);
    } else if (r00 >= r11 && r00 >= r22) {
        float f = 2.0 * sqrt(max(1.0 + r00 - r11 - r22, 0.0));
        q = vec4(f / 4.0, (m[1][0] + m[0][1]) / f, (m[2][0] + m[0][2]) / f, (m[1][2] - m[2][1]) / f);
    } else if (r11 >= r22) {
        float f = 2.0 * sqrt(max(1.0 - r00 + r11 - r22, 0.0));
        q = vec4((m[1][0] + m[0][1]) / f, f / 4.0, (m[2][1] + m[1][2]) / f, (m[2][0] - m[0][2]) / f);
    } else {
        float f = 2.0 * sqrt(max(1.0 - r00 - r11 + r22, 0.0));
        q = vec4((m[2][0] + m[0][2]) / f, (m[2][1] + m[1][2]) / f, f / 4.0, (m[0][1] - m[1][0]) / f);
    }
    q = normalize(q);
    return q.w < 0.0 ? -q : q;
}

// (1−t)·a + t·b, raw components (as quatvk::lerp): no shortest path, no normalization.
vec4 lerp(vec4 a, vec4 b, float t) { return (1.0 - t) * a + t * b; }

// Shortest-path lerp of the normalized inputs, normalized (as quatvk::nlerp).
vec4 nlerp(vec4 a, vec4 b, float t) {
    a = normalize(a);
    b = normalize(b);
    if (dot(a, b) < 0.0) b = -b;
    return normalize((1.0 - t) * a + t * b);
}

#include "slerp_kernel.h"  // slerp_series, slerp_weights, slerp_weights_half, slerp_unit_interval_scalar

// Eberly's slerp of unit a, b with a·b ≥ 0: (weight(1−t)·a + weight(t)·b). Exact at t = 0 and 1,
// 1.8e-5 rad worst over all angles (its series converges slowly as a·b → 0).
vec4 slerp_polynomial(vec4 a, vec4 b, float t) {
    vec2 w = slerp_weights(vec2(1.0 - t, t), dot(a, b) - 1.0);
    return w.x * a + w.y * b;
}

// slerp_fast: the polynomial on the whole angle, shortest path. 1.8e-5 rad.
vec4 slerp_fast(vec4 a, vec4 b, float t) {
    a = normalize(a);
    b = normalize(b);
    if (dot(a, b) < 0.0) b = -b;
    return normalize(slerp_polynomial(a, b, t));
}

// slerp_unit_interval: the core of slerp for unit a, b with a·b ≥ 0 and t in [0,1]. The
// half-angle reduction makes the polynomial's domain small (angle ≤ 45° in quaternion space,
// cos ≥ 0.707): with the midpoint h = (a+b)/|a+b|, slerp(a,b,t) = slerp(a,h,2t) for t ≤ ½ and
// slerp(h,b,2t−1) above.
vec4 slerp_unit_interval(vec4 a, vec4 b, float t) {
    vec4 h = normalize(a + b);
    // Choose the half first, then evaluate the polynomial once (both halves would cost twice
    // on a SIMD device, where both sides of a branch run).
    bool first_half = t <= 0.5;
    vec4 p = first_half ? a : h;
    vec4 q = first_half ? h : b;
    float s = first_half ? 2.0 * t : 2.0 * t - 1.0;
    return normalize(slerp_polynomial(p, q, s));
}

// Shortest-path a and b, normalized (b → −b when a·b < 0): what slerp works on.
void shortest_pair(inout vec4 a, inout vec4 b) {
    a = normalize(a);
    b = normalize(b);
    b *= dot(a, b) < 0.0 ? -1.0 : 1.0;  // a select, not a branch
}

// slerp: shortest path; inputs normalized first (as quatvk::slerp). For t outside [0,1] it first
// steps along the great circle by whole multiples of the angle with the Chebyshev recurrence
// p_{k+1} = 2(a·b)·p_k − p_{k−1} (exact in exact arithmetic; the error grows with |t|:
// 5.3e-7 rad for t in [−1,2]; at most 1024 steps), then uses slerp_unit_interval_scalar.
// Error for t in [0,1]: 3.1e-7 rad worst (tests/gpu); no built-in other than sqrt/inversesqrt,
// so the bound is the same on any conformant driver.
vec4 slerp(vec4 a, vec4 b, float t) {
    if (t < 0.0 || t > 1.0) {
        shortest_pair(a, b);
        float x = dot(a, b);
        float k = floor(t);
        int steps = int(clamp(abs(k), 0.0, 1024.0));
        vec4 p0 = a, p1 = b;  // p_j, p_{j+1} along the great circle through a and b
        if (k > 0.0) {
            for (int j = 0; j < steps; ++j) {
                vec4 next = 2.0 * x * p1 - p0;
                p0 = p1;
                p1 = next;
            }
        } else {
            for (int j = 0; j < steps; ++j) {
                vec4 prev = 2.0 * x * p0 - p1;
                p1 = p0;
                p0 = prev;
            }
        }
        a = p0;  // normalized (and kept on the shortest path) by slerp_unit_interval_scalar
        b = p1;
        t = t - k;
    }
    // For t in [0,1] exactly what slerp_no_extrapolation computes (tests/gpu compare bitwise).
    return slerp_unit_interval_scalar(a, b, t);
}

// slerp_trig: the textbook formula with the driver's acos and sin (sin((1−t)θ)a + sin(tθ)b)/sin θ,
// nlerp below θ = 1e-3. On lavapipe acos is off by 1.6e-4 rad, which puts this 2e-5 from float64.
vec4 slerp_trig(vec4 a, vec4 b, float t) {
    a = normalize(a);
    b = normalize(b);
    float x = dot(a, b);
    if (x < 0.0) {
        b = -b;
        x = -x;
    }
    float theta = acos(min(x, 1.0));
    if (theta < 1e-3) return normalize((1.0 - t) * a + t * b);
    float s = sin(theta);
    return normalize((sin((1.0 - t) * theta) * a + sin(t * theta) * b) / s);
}

// matrix_power: R1·(R1⁻¹R2)^t has the same rotation as slerp(q1, q2, t); computed with slerp.
vec4 matrix_power(vec4 a, vec4 b, float t) { return slerp(a, b, t); }

// slerp for t known to be in [0,1] (the engine checks on the host and picks this pipeline):
// the same mathematics as slerp there, without the extrapolation code (measured faster on lavapipe: docs/speed.md).
vec4 slerp_no_extrapolation(vec4 a, vec4 b, float t) { return slerp_unit_interval_scalar(a, b, t); }

#endif
