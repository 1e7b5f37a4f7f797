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

// (1−t)·a + t·b, raw components (as quatvk::lerp): no shortest path, no normalization.
vec4 lerp(vec4 a, vec4 b, float t) { return (1.0 - t) * a + t * b; }

// Shortest-path lerp of the normalized inputs, normalized (as quatvk::nlerp).
vec4 nlerp(vec4 a, vec4 b, float t) {
    a = normalize(a);
    b = normalize(b);
    if (dot(a, b) < 0.0) b = -b;
    return normalize((1.0 - t) * a + t * b);
}

// The slerp series, the project's only one (D. Eberly, "A Fast and Accurate Algorithm for
// Computing SLERP", 2011; coefficients in shared.h, which src/anim/build.cpp uses too): the slerp
// weights sin(sθ)/sin θ of both parameters in s, given xm1 = cos θ − 1, as
// s · (1 + c_1·xm1·(1 + c_2·xm1·(1 + …))), c_i = U(i)·s² − V(i), cut after `terms` terms, the last
// one scaled by `mu` (the paper's correction for the truncation; 1: none). Only multiplies and
// adds. `terms` and `mu` must be constants: the loop unrolls and the unused terms fold away.
vec2 slerp_series(vec2 s, float xm1, int terms, float mu) {
    vec2 s2 = s * s;
    vec2 acc = vec2(1.0);
    [[unroll]] for (int i = QUATVK_SLERP_MAX_TERMS; i >= 1; --i) {
        if (i > terms) continue;
        float m = i == terms ? mu : 1.0;
        acc = 1.0 + (m * QUATVK_SLERP_U(i) * s2 - m * QUATVK_SLERP_V(i)) * xm1 * acc;
    }
    return s * acc;
}

// The full-range weights: 8 terms, μ = 1.85298109240830 (the paper's value).
vec2 slerp_weights(vec2 s, float xm1) { return slerp_series(s, xm1, 8, 1.85298109240830); }

// The weights on the half-angle domain of slerp_unit_interval_scalar only (angle ≤ 45°,
// xm1 ≥ cos 45° − 1): 6 terms, μ = 1.15, fitted on that domain (float64: 8.6e-9 worst weight
// error, vs 1.4e-8 for slerp_weights' 8 terms there; outside it, use slerp_weights).
vec2 slerp_weights_half(vec2 s, float xm1) { return slerp_series(s, xm1, 6, 1.15); }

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

// slerp_unit_interval_scalar: slerp_unit_interval with the normalization, the shortest path and
// the half-angle midpoint h folded into two scalar coefficients of the raw inputs, so the only
// vec4 work left is three dot products, one a·ca + b·cb and the final normalize (on lavapipe a
// vec4 operation is four SIMD instructions, a scalar one is one). Any nonzero a, b; t in [0,1].
// With â = a/|a|, b̂ = ±b/|b| (the shortest path), cos θ = |â·b̂| = d, and cos θ/2 = √((1+d)/2):
// h = (â+b̂)/(2 cos θ/2), and slerp(â,h,2t) = w0·â + w1·h (t ≤ ½), slerp(h,b̂,2t−1) = w0·h + w1·b̂,
// the weights being slerp_weights_half of the half angle. The same mathematics and accuracy as
// slerp_unit_interval (3.1e-7 rad, tests/gpu); with slerp_weights_half, about 6 % faster dispatch on
// lavapipe than slerp_unit_interval (same runs, N = 4e6).
vec4 slerp_unit_interval_scalar(vec4 a, vec4 b, float t) {
    float ra = inversesqrt(dot(a, a)), rb = inversesqrt(dot(b, b));
    float ab = dot(a, b);
    float d = abs(ab) * ra * rb;             // cos θ of the shortest pair
    float x = min(0.5 + 0.5 * d, 1.0);       // cos² θ/2
    float rc = inversesqrt(x);               // 1 / cos θ/2
    float xm1 = x * rc - 1.0;                // cos θ/2 − 1
    bool first_half = t <= 0.5;
    float s = first_half ? 2.0 * t : 2.0 * t - 1.0;
    vec2 w = slerp_weights_half(vec2(1.0 - s, s), xm1);
    float w0 = w.x, w1 = w.y;
    float hw = (first_half ? w1 : w0) * 0.5 * rc;  // h's weight, spread over â and b̂
    float ca = (first_half ? w0 : 0.0) + hw;
    float cb = (first_half ? 0.0 : w1) + hw;
    vec4 r = (ca * ra) * a + (ab < 0.0 ? -cb * rb : cb * rb) * b;  // selects, no branch
    // |r| is 1 within a few ULP here, so one Newton step of 1/|r| from 1 normalizes it as well as
    // normalize() does, with only mul/add (no sqrt, no division): ≈5 % faster on lavapipe.
    return r * (1.5 - 0.5 * dot(r, r));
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
// the same mathematics as slerp there, without the extrapolation code (≈15 % faster on lavapipe).
vec4 slerp_no_extrapolation(vec4 a, vec4 b, float t) { return slerp_unit_interval_scalar(a, b, t); }

#endif
