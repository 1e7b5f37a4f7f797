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
    uint A = anim_word(P + 1u), G = anim_word(P + 2u);
    // Sample k at start + k · step (two roundings, as compact::sample_time): the key guessed from
    // the rate, then corrected against those times, so that k and u are the CPU reference's.
    float start = uintBitsToFloat(c1.x), step = uintBitsToFloat(c1.z);
    uint k = 0u;
    ck.u = 0.0;
    if (n > 1u) {
        k = uint(clamp(floor((t - start) / step), 0.0, float(n - 2u)));
        precise float o0 = float(k) * step;
        precise float t0 = start + o0;
        if (t < t0 && k > 0u) {
            --k;
            o0 = float(k) * step;
            t0 = start + o0;
        }
        precise float o1 = float(k + 1u) * step;
        precise float t1 = start + o1;
        if (t >= t1 && k + 2u < n) {
            ++k;
            t0 = t1;
            o1 = float(k + 1u) * step;
            t1 = start + o1;
        }
        ck.u = clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    }
    uint k1 = min(k + 1u, n - 1u);
    ck.constant = P + QUATVK_COMPACT_HEADER_WORDS;
    ck.range = P + anim_word(P);
    uint records = P + anim_word(P + 3u);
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

// An entry's bits per component (xyz: 4-bit codes, 0–13 that many, 14: 16, 15: 19) and the
// dropped component (w).
uint compact_bits_of(uint c) { return c < 14u ? c : (c == 14u ? 16u : 19u); }
uvec4 compact_bits(uint e1) {
    uint p = e1 >> 16;
    return uvec4(compact_bits_of(p & 15u), compact_bits_of((p >> 4) & 15u), compact_bits_of((p >> 8) & 15u), (p >> 12) & 3u);
}

// b bits (≤ 19) from bit o (< 96) of the three words x.
uint compact_field(uvec3 x, uint o, uint b) {
    uint lo = o < 32u ? x.x : (o < 64u ? x.y : x.z);
    uint hi = o < 32u ? x.y : (o < 64u ? x.z : 0u);
    uint s = o & 31u;
    uint v = (lo >> s) | ((hi << 1u) << (31u - s));
    return v & ((1u << b) - 1u);
}

// The components of v other than d.
vec3 compact_pick(vec4 v, uint d) { return d == 0u ? v.yzw : (d == 1u ? v.xzw : (d == 2u ? v.xyw : v.xyz)); }

// A rotation from its three stored components, component d rebuilt (≥ 0).
vec4 compact_rotation(vec3 v, uint d) {
    float big = sqrt(max(0.0, 1.0 - dot(v, v)));
    return d == 0u ? vec4(big, v) : (d == 1u ? vec4(v.x, big, v.yz) : (d == 2u ? vec4(v.xy, big, v.z) : vec4(v, big)));
}

// A sample's three stored components: codes from bit `bit` of the data at `data`, then values
// over the clip range (lo, extent of those components) and the segment's range in the entry.
vec3 compact_sample(uint data, uint bit, uvec2 entry, uvec4 b, vec3 lo, vec3 extent) {
    uint at = data + (bit >> 5);
    uvec3 x = uvec3(anim_word(at), anim_word(at + 1u), anim_word(at + 2u));
    uint s = bit & 31u;
    uvec3 code = uvec3(compact_field(x, s, b.x), compact_field(x, s + b.x, b.y), compact_field(x, s + b.x + b.y, b.z));
    vec3 seg_lo = vec3(uvec3(entry.x & 255u, (entry.x >> 8) & 255u, (entry.x >> 16) & 255u)) * (1.0 / 255.0);
    vec3 seg_extent = vec3(uvec3(entry.x >> 24, entry.y & 255u, (entry.y >> 8) & 255u)) * (1.0 / 255.0);
    vec3 f = (vec3(code) + 0.5) * uintBitsToFloat((127u - b.xyz) << 23);  // the middle of the code's cell, · 2^−bits
    return lo + (seg_lo + seg_extent * f) * extent;
}

// The next animated track's two keys (rotations whole; vectors with w = 0), consumed.
void compact_keys(inout CompactKeys ck, bool rotation, out vec4 a, out vec4 b) {
    uvec2 e0 = uvec2(anim_word(ck.entry0), anim_word(ck.entry0 + 1u));
    uvec2 e1 = uvec2(anim_word(ck.entry1), anim_word(ck.entry1 + 1u));
    uvec4 b0 = compact_bits(e0.y), b1 = compact_bits(e1.y);
    uint r = ck.range;
    if (rotation) {
        vec4 lo = uintBitsToFloat(uvec4(anim_word(r), anim_word(r + 1u), anim_word(r + 2u), anim_word(r + 3u)));
        vec4 extent = uintBitsToFloat(uvec4(anim_word(r + 4u), anim_word(r + 5u), anim_word(r + 6u), anim_word(r + 7u)));
        a = compact_rotation(compact_sample(ck.data0, ck.bit0, e0, b0, compact_pick(lo, b0.w), compact_pick(extent, b0.w)), b0.w);
        b = compact_rotation(compact_sample(ck.data1, ck.bit1, e1, b1, compact_pick(lo, b1.w), compact_pick(extent, b1.w)), b1.w);
        ck.range += 8u;
    } else {
        vec3 lo = uintBitsToFloat(uvec3(anim_word(r), anim_word(r + 1u), anim_word(r + 2u)));
        vec3 extent = uintBitsToFloat(uvec3(anim_word(r + 3u), anim_word(r + 4u), anim_word(r + 5u)));
        a = vec4(compact_sample(ck.data0, ck.bit0, e0, b0, lo, extent), 0.0);
        b = vec4(compact_sample(ck.data1, ck.bit1, e1, b1, lo, extent), 0.0);
        ck.range += 6u;
    }
    ck.bit0 += b0.x + b0.y + b0.z;
    ck.bit1 += b1.x + b1.y + b1.z;
    ck.entry0 += 2u;
    ck.entry1 += 2u;
}

// Skip the next animated track (the general path walks to its joint).
void compact_skip_animated(inout CompactKeys ck, bool rotation) {
    uvec4 b0 = compact_bits(anim_word(ck.entry0 + 1u)), b1 = compact_bits(anim_word(ck.entry1 + 1u));
    ck.bit0 += b0.x + b0.y + b0.z;
    ck.bit1 += b1.x + b1.y + b1.z;
    ck.range += rotation ? 8u : 6u;
    ck.entry0 += 2u;
    ck.entry1 += 2u;
}

// One path of a joint whose grid record has path bits g: its value at the instance's time
// (rotations slerped on the shortest path, normalized; vectors lerped, w = 0), or false where
// the path has no track (the caller's rest value).
bool compact_path(inout CompactKeys ck, uint g, uint path, out vec4 v) {
    v = vec4(0.0);
    if (((g >> path) & 1u) == 0u) return false;
    bool rotation = path == 0u;
    if (((g >> (path + 3u)) & 1u) == 0u) {  // a constant: four floats (rotation) or three
        uint c = ck.constant;
        v = uintBitsToFloat(uvec4(anim_word(c), anim_word(c + 1u), anim_word(c + 2u), rotation ? anim_word(c + 3u) : 0u));
        ck.constant += rotation ? 4u : 3u;
        return true;
    }
    vec4 a, b;
    compact_keys(ck, rotation, a, b);
    if (rotation) v = anim_normalize_or_identity(anim_slerp_shortest(a, b, ck.u));
    else v = vec4((a + (b - a) * ck.u).xyz, 0.0);
    return true;
}

// Past a joint's tracks without decoding them.
void compact_skip_joint(inout CompactKeys ck, uint g) {
    for (uint p = 0u; p < 3u; ++p) {
        if (((g >> p) & 1u) == 0u) continue;
        if (((g >> (p + 3u)) & 1u) != 0u) compact_skip_animated(ck, p == 0u);
        else ck.constant += p == 0u ? 4u : 3u;
    }
}

#endif
