// Quantized keys (anim::BuildOptions): the decoders, written once for the general and the grid
// sampler. The format is in shared.h ("Quantized keys"); the encoder and the CPU decoder the
// tests use are src/anim/quantize.cpp (the same formulas, in float).
#ifndef QUATVK_ANIM_KEYS_GLSL
#define QUATVK_ANIM_KEYS_GLSL

#include "shared.h"

// 48-bit keys, three 16-bit halves each, and per translation/scale track its range (six floats),
// in Packed: read word by word with anim_word() (anim_sample.glsl: a storage or texel buffer).

// The 48 bits of the key at half h (h = 3·key + 2·first word): (bits 0–31, bits 32–47). Two
// 32-bit loads, the words that hold it: an odd h starts in the upper half of its first word.
uvec2 anim_key48(uint h) {
    uint w0 = anim_word(h >> 1), w1 = anim_word((h >> 1) + 1u);
    bool odd = (h & 1u) != 0u;
    return odd ? uvec2((w0 >> 16) | (w1 << 16), w1 >> 16) : uvec2(w0, w1 & 0xffffu);
}

// Smallest three: the three stored components, then the dropped one, sqrt(1 − the others'
// squares) (≥ 1/2, so no cancellation), at its index. Unit to float rounding.
vec4 anim_decode_rotation48(uvec2 k) {
    const float step = float(QUATVK_QUANT_ROTATION_RANGE / QUATVK_QUANT_ROTATION_ZERO);
    vec3 code = vec3(uvec3((k.x >> 2) & 0x7fffu, (k.x >> 17) & 0x7fffu, k.y & 0x7fffu));
    vec3 c = (code - QUATVK_QUANT_ROTATION_ZERO) * step;  // the subtraction exact: 0 stays 0
    float big = sqrt(max(0.0, 1.0 - dot(c, c)));
    uint largest = k.x & 3u;
    if (largest == 0u) return vec4(big, c);
    if (largest == 1u) return vec4(c.x, big, c.yz);
    if (largest == 2u) return vec4(c.xy, big, c.z);
    return vec4(c, big);
}

// 16 bits per component over the track's range: min + code · extent / 65535.
vec3 anim_decode_vector48(uvec2 k, vec3 lo, vec3 extent) {
    vec3 code = vec3(uvec3(k.x & 0xffffu, k.x >> 16, k.y));
    return lo + code * (extent * float(1.0 / QUATVK_QUANT_VECTOR_MAX));
}

// The range of the translation/scale track whose words start at w: (min, extent).
void anim_key_range(uint w, out vec3 lo, out vec3 extent) {
    lo = uintBitsToFloat(uvec3(anim_word(w), anim_word(w + 1u), anim_word(w + 2u)));
    extent = uintBitsToFloat(uvec3(anim_word(w + 3u), anim_word(w + 4u), anim_word(w + 5u)));
}

#endif
