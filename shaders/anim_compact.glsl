// Compact clips (anim::CompressOptions): the one GPU decoder, for the grid walk (anim_grid.glsl)
// and the general path (anim_sample.glsl pose_joint_of). The format is in shared.h ("Compact
// clips"); the CPU decoder, the same float operations, is src/anim/compact.cpp.
// Needs anim_word(w) (a Packed word) before it.
#ifndef QUATVK_ANIM_COMPACT_GLSL
#define QUATVK_ANIM_COMPACT_GLSL

#include "shared.h"

// One instance's two keys of a compact clip: k and k1 = k + 1 (clamped), weight u; where the
// next track's constant, range and segment entries are, and its bits in each key's sample.
struct CompactKeys {
    uint constant;  // word of the next constant track
    uint range;     // word of the next animated track's clip range
    uint entry0, entry1;  // word of the next animated track's entry in key k's / k1's segment
    uint data0, data1;    // first data word of key k's / k1's segment
    uint bit0, bit1;      // the next track's first bit in key k's / k1's sample, from data0 / data1
    float u;
};

CompactKeys compact_begin(uvec4 c0, uvec4 c1, float t) {
    CompactKeys ck;
    uint P = c0.w, n = c1.y;
    uint C = anim_word(P), A = anim_word(P + 1u), G = anim_word(P + 2u);
    float f = n > 1u ? clamp((t - uintBitsToFloat(c1.x)) * uintBitsToFloat(c1.z), 0.0, float(n - 1u)) : 0.0;
    uint k = n > 1u ? min(uint(f), n - 2u) : 0u;
    uint k1 = min(k + 1u, n - 1u);
    ck.u = n > 1u ? clamp(f - float(k), 0.0, 1.0) : 0.0;
    ck.constant = P + QUATVK_COMPACT_HEADER_WORDS;
    ck.range = ck.constant + 3u * C;
    uint records = (ck.range + 6u * A + 1u) & ~1u;  // P is even
    uint entries = records + 2u * G;
    uint g0 = k >> QUATVK_COMPACT_SEGMENT_SHIFT, g1 = k1 >> QUATVK_COMPACT_SEGMENT_SHIFT;
    ck.entry0 = entries + 2u * A * g0;
    ck.entry1 = entries + 2u * A * g1;
    ck.data0 = P + anim_word(records + 2u * g0);
    ck.data1 = P + anim_word(records + 2u * g1);
    ck.bit0 = (k & (QUATVK_COMPACT_SEGMENT - 1u)) * anim_word(records + 2u * g0 + 1u);
    ck.bit1 = (k1 & (QUATVK_COMPACT_SEGMENT - 1u)) * anim_word(records + 2u * g1 + 1u);
    return ck;
}

uvec3 compact_bits(uint e1) { return uvec3((e1 >> 16) & 31u, (e1 >> 21) & 31u, (e1 >> 26) & 31u); }

// b bits (≤ 21) from bit o (< 96) of the three words x.
uint compact_field(uvec3 x, uint o, uint b) {
    uint lo = o < 32u ? x.x : (o < 64u ? x.y : x.z);
    uint hi = o < 32u ? x.y : (o < 64u ? x.z : 0u);
    uint s = o & 31u;
    uint v = (lo >> s) | ((hi << 1u) << (31u - s));
    return v & ((1u << b) - 1u);
}

// A sample's three components: codes from bit `bit` of the data at `data`, then values.
vec3 compact_sample(uint data, uint bit, uvec2 entry, vec3 lo, vec3 extent) {
    uvec3 b = compact_bits(entry.y);
    uint at = data + (bit >> 5);
    uvec3 x = uvec3(anim_word(at), anim_word(at + 1u), anim_word(at + 2u));
    uint s = bit & 31u;
    uvec3 code = uvec3(compact_field(x, s, b.x), compact_field(x, s + b.x, b.y), compact_field(x, s + b.x + b.y, b.z));
    vec3 seg_lo = vec3(uvec3(entry.x & 255u, (entry.x >> 8) & 255u, (entry.x >> 16) & 255u)) * (1.0 / 255.0);
    vec3 seg_extent = vec3(uvec3(entry.x >> 24, entry.y & 255u, (entry.y >> 8) & 255u)) * (1.0 / 255.0);
    vec3 f = vec3(code) / vec3((uvec3(1u) << b) - 1u);
    f = mix(f, vec3(0.5), equal(b, uvec3(0u)));
    return lo + (seg_lo + seg_extent * f) * extent;
}

vec4 compact_rotation(vec3 v) { return vec4(v, sqrt(max(0.0, 1.0 - dot(v, v)))); }

// The next animated track's two keys, consumed.
void compact_keys(inout CompactKeys ck, out vec3 a, out vec3 b) {
    vec3 lo = uintBitsToFloat(uvec3(anim_word(ck.range), anim_word(ck.range + 1u), anim_word(ck.range + 2u)));
    vec3 extent = uintBitsToFloat(uvec3(anim_word(ck.range + 3u), anim_word(ck.range + 4u), anim_word(ck.range + 5u)));
    uvec2 e0 = uvec2(anim_word(ck.entry0), anim_word(ck.entry0 + 1u));
    uvec2 e1 = uvec2(anim_word(ck.entry1), anim_word(ck.entry1 + 1u));
    a = compact_sample(ck.data0, ck.bit0, e0, lo, extent);
    b = compact_sample(ck.data1, ck.bit1, e1, lo, extent);
    uvec3 b0 = compact_bits(e0.y), b1 = compact_bits(e1.y);
    ck.bit0 += b0.x + b0.y + b0.z;
    ck.bit1 += b1.x + b1.y + b1.z;
    ck.range += 6u;
    ck.entry0 += 2u;
    ck.entry1 += 2u;
}

// Skip the next animated track (the general path walks to its joint).
void compact_skip_animated(inout CompactKeys ck) {
    uvec3 b0 = compact_bits(anim_word(ck.entry0 + 1u)), b1 = compact_bits(anim_word(ck.entry1 + 1u));
    ck.bit0 += b0.x + b0.y + b0.z;
    ck.bit1 += b1.x + b1.y + b1.z;
    ck.range += 6u;
    ck.entry0 += 2u;
    ck.entry1 += 2u;
}

vec3 compact_constant(inout CompactKeys ck) {
    vec3 v = uintBitsToFloat(uvec3(anim_word(ck.constant), anim_word(ck.constant + 1u), anim_word(ck.constant + 2u)));
    ck.constant += 3u;
    return v;
}

// One path of a joint whose grid record has path bits g: its value at the instance's time
// (rotations slerped on the shortest path, normalized; vectors lerped, w = 0), or false where
// the path has no track (the caller's rest value).
bool compact_path(inout CompactKeys ck, uint g, uint path, out vec4 v) {
    v = vec4(0.0);
    if (((g >> path) & 1u) == 0u) return false;
    bool rotation = path == 0u;
    if (((g >> (path + 3u)) & 1u) == 0u) {
        vec3 c = compact_constant(ck);
        v = rotation ? compact_rotation(c) : vec4(c, 0.0);
        return true;
    }
    vec3 a, b;
    compact_keys(ck, a, b);
    if (rotation) v = anim_normalize_or_identity(anim_slerp_shortest(compact_rotation(a), compact_rotation(b), ck.u));
    else v = vec4(a + (b - a) * ck.u, 0.0);
    return true;
}

// Past a joint's tracks without decoding them.
void compact_skip_joint(inout CompactKeys ck, uint g) {
    for (uint p = 0u; p < 3u; ++p) {
        if (((g >> p) & 1u) == 0u) continue;
        if (((g >> (p + 3u)) & 1u) != 0u) compact_skip_animated(ck); else ck.constant += 3u;
    }
}

#endif
