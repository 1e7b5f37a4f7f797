// What makes a batch input invalid, written once in the subset of GLSL and C++ that both compile
// (the rules of slerp_kernel.h): batch.glsl includes it for the count every batch shader keeps,
// src/gpu/engine.cpp (GLM in scope) for constant operands and the per-element status the host
// reports. A quaternion is invalid when a component is NaN or infinite (tested on the exponent
// bits: a driver may fold isnan away), or when every component is below FLT_MIN in magnitude
// (zero: no rotation to normalize).
#ifndef QUATVK_INPUT_CHECK_H
#define QUATVK_INPUT_CHECK_H

#ifdef __cplusplus
#define QUATVK_CHECK_INLINE inline
#else
#define QUATVK_CHECK_INLINE
#endif

QUATVK_CHECK_INLINE bool finite4(vec4 v) {
    return all(notEqual(floatBitsToUint(v) & uvec4(0x7F800000u), uvec4(0x7F800000u)));
}
QUATVK_CHECK_INLINE bool nonzero4(vec4 q) { return any(greaterThanEqual(abs(q), vec4(1.17549435e-38f))); }
QUATVK_CHECK_INLINE bool usable_quat(vec4 q) { return finite4(q) && nonzero4(q); }

#endif
