// The slerp kernel of the batch engine and the animation shaders, written once in the subset of
// GLSL and C++ that both compile: quat.glsl includes it for the shaders, and the benchmark's
// vectorized CPU loop (src/bench/cpu_peers.cpp) includes it with GLM's vec2/vec4/dot/
// inversesqrt/abs/min in scope, so "the same polynomial slerp on the CPU" is this code, not a
// port of it. Rules for editing: float literals with an `f` suffix (C++ would promote to
// double), no GLSL-only syntax (swizzles beyond .x/.y, `inout`, built-ins GLM lacks), and loops
// marked QUATVK_UNROLL. Coefficients: shared.h (QUATVK_SLERP_U/V), which src/anim/build.cpp also
// uses to pick the series length.
#ifndef QUATVK_SLERP_KERNEL_H
#define QUATVK_SLERP_KERNEL_H

#include "shared.h"

#ifdef __cplusplus
#define QUATVK_INLINE inline
#define QUATVK_UNROLL
#else  // GLSL (quat.glsl enables GL_EXT_control_flow_attributes)
#define QUATVK_INLINE
#define QUATVK_UNROLL [[unroll]]
#endif

// The slerp series, the project's only one (D. Eberly, "A Fast and Accurate Algorithm for
// Computing SLERP", 2011): the slerp weights sin(sθ)/sin θ of both parameters in s, given
// xm1 = cos θ − 1, as s · (1 + c_1·xm1·(1 + c_2·xm1·(1 + …))), c_i = U(i)·s² − V(i), cut after
// `terms` terms, the last one scaled by `mu` (the paper's correction for the truncation; 1:
// none). Only multiplies and adds. `terms` and `mu` must be constants: the loop unrolls and the
// unused terms fold away.
QUATVK_INLINE vec2 slerp_series(vec2 s, float xm1, int terms, float mu) {
    vec2 s2 = s * s;
    vec2 acc = vec2(1.0f);
    QUATVK_UNROLL for (int i = QUATVK_SLERP_MAX_TERMS; i >= 1; --i) {
        if (i > terms) continue;
        float m = i == terms ? mu : 1.0f;
        acc = 1.0f + (m * float(QUATVK_SLERP_U(i)) * s2 - m * float(QUATVK_SLERP_V(i))) * xm1 * acc;
    }
    return s * acc;
}

// The full-range weights: 8 terms, μ = 1.85298109240830 (the paper's value).
QUATVK_INLINE vec2 slerp_weights(vec2 s, float xm1) { return slerp_series(s, xm1, 8, 1.85298109240830f); }

// The weights on the half-angle domain of slerp_unit_interval_scalar only (angle ≤ 45°,
// xm1 ≥ cos 45° − 1): 6 terms, μ = 1.15, fitted on that domain (float64: 8.6e-9 worst weight
// error, vs 1.4e-8 for slerp_weights' 8 terms there; outside it, use slerp_weights).
QUATVK_INLINE vec2 slerp_weights_half(vec2 s, float xm1) { return slerp_series(s, xm1, 6, 1.15f); }

// slerp_unit_interval_scalar: shortest-path slerp of any nonzero a, b for t in [0,1], with the
// normalization, the shortest path and the half-angle midpoint h folded into two scalar
// coefficients of the raw inputs, so the only vec4 work left is three dot products, one
// a·ca + b·cb and the final normalize (on lavapipe a vec4 operation is four SIMD instructions, a
// scalar one is one). The half-angle reduction keeps the series' domain small (angle ≤ 45° in
// quaternion space): with â = a/|a|, b̂ = ±b/|b| (the shortest path), cos θ = |â·b̂| = d,
// cos θ/2 = √((1+d)/2), h = (â+b̂)/(2 cos θ/2), and slerp(â,b̂,t) = slerp(â,h,2t) = w0·â + w1·h
// for t ≤ ½, slerp(h,b̂,2t−1) = w0·h + w1·b̂ above, the weights being slerp_weights_half of the
// half angle. Within the slerp tolerance of docs/accuracy.md; measured faster on lavapipe than
// normalizing first and evaluating the midpoint as a vector (docs/speed.md).
QUATVK_INLINE vec4 slerp_unit_interval_scalar(vec4 a, vec4 b, float t) {
    float ra = inversesqrt(dot(a, a)), rb = inversesqrt(dot(b, b));
    float ab = dot(a, b);
    float d = abs(ab) * ra * rb;             // cos θ of the shortest pair
    float x = min(0.5f + 0.5f * d, 1.0f);    // cos² θ/2
    float rc = inversesqrt(x);               // 1 / cos θ/2
    float xm1 = x * rc - 1.0f;               // cos θ/2 − 1
    bool first_half = t <= 0.5f;
    float s = first_half ? 2.0f * t : 2.0f * t - 1.0f;
    vec2 w = slerp_weights_half(vec2(1.0f - s, s), xm1);
    float w0 = w.x, w1 = w.y;
    float hw = (first_half ? w1 : w0) * 0.5f * rc;  // h's weight, spread over â and b̂
    float ca = (first_half ? w0 : 0.0f) + hw;
    float cb = (first_half ? 0.0f : w1) + hw;
    vec4 r = (ca * ra) * a + (ab < 0.0f ? -cb * rb : cb * rb) * b;  // selects, no branch
    // |r| is 1 within a few ULP here, so one Newton step of 1/|r| from 1 normalizes it as well as
    // normalize() does, with only mul/add (no sqrt, no division): measured faster on lavapipe.
    return r * (1.5f - 0.5f * dot(r, r));
}

#endif
