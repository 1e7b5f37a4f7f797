// The body of interpolate.comp (32-bit buffer accesses) and interpolate64.comp (the same with
// 64-bit accesses, QUATVK_INT64): out[i] = MODE(a[i], b[i], t[i] or one t). One pipeline per mode
// (specialization constant).
//
// Why 64-bit accesses: lavapipe turns every SSBO load or store into a loop over the 8 lanes with
// one bounds-checked scalar access per component, so a vec4 read as two 64-bit words costs about
// half as much as four floats. The bits are the same, so both shaders give the same results; the
// engine uses interpolate64 where the device has shaderInt64 (measured faster on
// lavapipe: docs/speed.md).
#ifndef QUATVK_INTERPOLATE_GLSL
#define QUATVK_INTERPOLATE_GLSL

#include "quat.glsl"
#include "shared.h"
#define QUATVK_INVALID_BINDING QUATVK_INTERPOLATE_BINDING_INVALID
#include "batch.glsl"

// Same numbering as quatvk::GpuMode (shared.h).
layout(constant_id = QUATVK_SPEC_MODE) const uint MODE = QUATVK_MODE_SLERP;
// 0 when the engine has checked that every t of the chunk is in [0,1]: slerp and matrix-power
// then skip the extrapolation code (same results).
layout(constant_id = QUATVK_SPEC_EXTRAPOLATE) const uint EXTRAPOLATE = 1;
const uint MODE_LERP = QUATVK_MODE_LERP, MODE_NLERP = QUATVK_MODE_NLERP, MODE_SLERP = QUATVK_MODE_SLERP,
           MODE_SLERP_FAST = QUATVK_MODE_SLERP_FAST, MODE_SLERP_TRIG = QUATVK_MODE_SLERP_TRIG,
           MODE_MATRIX_POWER = QUATVK_MODE_MATRIX_POWER;
const uint FLAG_T_PER_ELEMENT = QUATVK_FLAG_T_PER_ELEMENT;

// Writes: 64-bit words (QUATVK_INT64) or vec4.
#ifdef QUATVK_INT64
#define QUAT_WORDS u64vec2
#include "words64.glsl"
u64vec2 store_quat(vec4 q) { return words_from_vec4(q); }
#else
#define QUAT_WORDS vec4
vec4 store_quat(vec4 q) { return q; }
#endif
layout(std430, binding = 3) writeonly buffer Out { QUAT_WORDS result[]; };

// Reads: uniform texel buffers (QUATVK_TEXEL_READS: R32G32B32A32_UINT / R32_UINT views, the bits
// unchanged) or storage buffers of the same words as the writes. On lavapipe texelFetch is
// its texture path, which gathers the 8 lanes at once, where an SSBO read is a loop over them
// (measured faster: docs/speed.md).
#ifdef QUATVK_TEXEL_READS
layout(binding = 0) uniform usamplerBuffer a_texels;
layout(binding = 1) uniform usamplerBuffer b_texels;
layout(binding = 2) uniform usamplerBuffer t_texels;
vec4 load_a(uint i) { return uintBitsToFloat(texelFetch(a_texels, int(i))); }
vec4 load_b(uint i) { return uintBitsToFloat(texelFetch(b_texels, int(i))); }
float load_t(uint i) { return uintBitsToFloat(texelFetch(t_texels, int(i)).x); }
#else
layout(std430, binding = 0) readonly buffer A { QUAT_WORDS a[]; };
layout(std430, binding = 1) readonly buffer B { QUAT_WORDS b[]; };
layout(std430, binding = 2) readonly buffer T { float ts[]; };
#ifdef QUATVK_INT64
vec4 load_a(uint i) { return vec4_from_words(a[i]); }
vec4 load_b(uint i) { return vec4_from_words(b[i]); }
#else
vec4 load_a(uint i) { return a[i]; }
vec4 load_b(uint i) { return b[i]; }
#endif
float load_t(uint i) { return ts[i]; }
#endif

void main() {
    uint i = element_index();
    if (i == 0xFFFFFFFFu) return;
    float t = (pc.flags & FLAG_T_PER_ELEMENT) != 0 ? load_t(i) : pc.param.x;
    vec4 qa = load_a(i), qb = load_b(i), r;
    // One store for valid and invalid elements alike (a select, not a second store in a branch:
    // on lavapipe each store instruction is a loop over the lanes: a second store measured slower,
    // docs/speed.md).
    const bool valid = usable_quat(qa) && usable_quat(qb) && finite4(vec4(t));
    if (MODE == MODE_LERP) r = lerp(qa, qb, t);
    else if (MODE == MODE_NLERP) r = nlerp(qa, qb, t);
    else if (MODE == MODE_SLERP_FAST) r = slerp_fast(qa, qb, t);
    else if (MODE == MODE_SLERP_TRIG) r = slerp_trig(qa, qb, t);
    else if (EXTRAPOLATE == 0) r = slerp_no_extrapolation(qa, qb, t);  // slerp, matrix-power
    else if (MODE == MODE_MATRIX_POWER) r = matrix_power(qa, qb, t);
    else r = slerp(qa, qb, t);
    result[i] = store_quat(valid ? r : QUAT_IDENTITY);
    if (!valid) report_invalid(i);
}

#endif
