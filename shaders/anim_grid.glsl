// The body of anim_pose_grid.comp and anim_pose_grid64.comp (see there).
//
// One invocation per instance walks its skeleton's joints in order; one record per joint
// (rest translation, parent, animated paths) so a joint costs one record load. Where the time
// goes, and what was tried here and dropped: docs/speed.md ("Inside the crowd call").
// Specialization constants, chosen per uploaded set (src/anim/resident.cpp): code that a set
// does not need is compiled out instead of running masked off (which costs on lavapipe).
#include "shared.h"
layout(constant_id = QUATVK_GRID_SPEC_WRITE_LOCAL) const bool WRITE_LOCAL_OUTPUT = true;  // write_local option
layout(constant_id = QUATVK_GRID_SPEC_HAS_BIND) const bool HAS_BIND = true;  // some skeleton has inverse binds
layout(constant_id = QUATVK_GRID_SPEC_HAS_SCALE) const bool HAS_SCALE = true;  // some grid clip animates scale,
                                                                            // or a rest scale is not 1
layout(constant_id = QUATVK_GRID_SPEC_SLERP_TERMS) const int SLERP_TERMS = 8;  // terms of the slerp series
layout(constant_id = QUATVK_GRID_SPEC_HIERARCHY) const bool HIERARCHY = true;  // false: local only
// Quantized keys (anim::BuildOptions, the same for every grid clip of a set): those paths' dense
// blocks are in Packed instead of Values, 48 bits per key (anim_keys.glsl).
layout(constant_id = QUATVK_GRID_SPEC_QUANTIZED_ROTATIONS) const bool QUANTIZED_ROTATIONS = false;
layout(constant_id = QUATVK_GRID_SPEC_QUANTIZED_VECTORS) const bool QUANTIZED_VECTORS = false;
// Compact clips (anim::CompressOptions; anim_compact.glsl): some grid clip is compact, some is not.
layout(constant_id = QUATVK_GRID_SPEC_HAS_COMPACT) const bool HAS_COMPACT = false;
layout(constant_id = QUATVK_GRID_SPEC_HAS_FLOAT_GRID) const bool HAS_FLOAT_GRID = true;
#define ANIM_HAS_COMPACT HAS_COMPACT
#define ANIM_HAS_BIND HAS_BIND
#define ANIM_SLERP_TERMS SLERP_TERMS
#include "anim_sample.glsl"

// Buffer access: as vec4 (32-bit components), or, in anim_pose_grid64.comp (devices with
// shaderInt64), as two 64-bit words per vec4 through aliases of the same bindings: on lavapipe
// each buffer access is a loop over the lanes per component, so half the components is cheaper
// (measured faster on lavapipe: docs/speed.md). Same bits either way.
//
// QUATVK_TEXEL_READS (anim_pose_grid_texel*.comp, AnimationEngineOptions::texel_reads): the resident
// read-only buffers (key values and times, grid joint records, rest joints, inverse binds,
// quantized keys) through uniform texel buffers instead (R32G32B32A32_UINT views, Times and
// Packed R32_UINT; raw bits; anim_sample.glsl's QUATVK_TEXEL_READS), as
// interpolate.glsl does; the writes and the parent re-reads (of the model output) stay storage
// buffers. lavapipe gathers a texelFetch's lanes at once where an SSBO load loops over them
// (measured faster: docs/speed.md).
#ifdef QUATVK_INT64
layout(std430, binding = QUATVK_ANIM_BINDING_LOCAL) writeonly buffer LocalOut64 { u64vec2 local_out64[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_MODEL) coherent buffer ModelOut64 { u64vec2 model_out64[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_SKIN) writeonly buffer SkinOut64 { u64vec2 skin_out64[]; };
#include "words64.glsl"
vec4 grid_unpack(u64vec2 v) { return vec4_from_words(v); }
u64vec2 grid_pack(vec4 v) { return words_from_vec4(v); }
vec4 grid_model(uint i) { return grid_unpack(model_out64[i]); }
void grid_store_model(uint i, vec4 v) { model_out64[i] = grid_pack(v); }
void grid_store_local(uint i, vec4 v) { local_out64[i] = grid_pack(v); }
void grid_store_skin(uint i, vec4 v) { skin_out64[i] = grid_pack(v); }
#else
vec4 grid_model(uint i) { return model_out[i]; }
void grid_store_model(uint i, vec4 v) { model_out[i] = v; }
void grid_store_local(uint i, vec4 v) { local_out[i] = v; }
void grid_store_skin(uint i, vec4 v) { skin_out[i] = v; }
#endif
#if defined(QUATVK_TEXEL_READS)
// anim_sample.glsl's texel reads (QUATVK_TEXEL_READS), and the grid joint records.
vec4 grid_value(uint i) { return anim_value(i); }
uvec4 grid_joint(uint i) { return anim_grid_joint(i); }
vec4 grid_rest_rotation(uint jj) { return anim_rest_rotation(jj); }
vec4 grid_rest_scale(uint jj) { return anim_rest_scale(jj); }
vec4 grid_bind(uint i) { return anim_bind_row(i); }
uvec2 grid_key48(uint h) { return anim_key48(h); }
void grid_key_range(uint w, out vec3 lo, out vec3 extent) { anim_key_range(w, lo, extent); }
#elif defined(QUATVK_INT64)
layout(std430, binding = QUATVK_ANIM_BINDING_JOINTS) readonly buffer Joints64 { u64vec2 joints64[]; };  // four per Joint
layout(std430, binding = QUATVK_ANIM_BINDING_BINDS) readonly buffer Binds64 { u64vec2 binds64[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_GRID_JOINTS) readonly buffer GridJoints64 { u64vec2 grid_joints64[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_VALUES) readonly buffer Values64 { u64vec2 values64[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_PACKED) readonly buffer Packed64 { uint64_t packed64[]; };
// A quantized translation / scale range (six words from w, w even: anim::build aligns them) in
// three 64-bit loads instead of six.
void grid_key_range(uint w, out vec3 lo, out vec3 extent) {
    uint i = w >> 1;
    uvec2 a = unpack32(packed64[i]), b = unpack32(packed64[i + 1u]), c = unpack32(packed64[i + 2u]);
    lo = uintBitsToFloat(uvec3(a, b.x));
    extent = uintBitsToFloat(uvec3(b.y, c));
}
vec4 grid_value(uint i) { return grid_unpack(values64[i]); }
uvec4 grid_joint(uint i) { return uvec4_from_words(grid_joints64[i]); }
vec4 grid_rest_rotation(uint jj) { return grid_unpack(joints64[4u * jj]); }
vec4 grid_rest_scale(uint jj) { return grid_unpack(joints64[4u * jj + 2u]); }
vec4 grid_bind(uint i) { return grid_unpack(binds64[i]); }
uvec2 grid_key48(uint h) { return anim_key48(h); }
#else
vec4 grid_value(uint i) { return values[i]; }
uvec4 grid_joint(uint i) { return grid_joints[i]; }
vec4 grid_rest_rotation(uint jj) { return joints[jj].rotation; }
vec4 grid_rest_scale(uint jj) { return joints[jj].scale; }
vec4 grid_bind(uint i) { return binds[i]; }
void grid_key_range(uint w, out vec3 lo, out vec3 extent) { anim_key_range(w, lo, extent); }
uvec2 grid_key48(uint h) { return anim_key48(h); }
#endif
// A translation or scale key pair lerped at u, xyz with w = 0: quantized (the track's range at
// `range_word`, 48-bit keys at qrow0 + h and qrow1 + h) or float (values at v0 and v1).
vec4 grid_lerp_vector(uint range_word, uint qrow0, uint qrow1, uint h, uint v0, uint v1, float u) {
    vec4 a, b;
    if (QUANTIZED_VECTORS) {
        vec3 lo, extent;
        grid_key_range(range_word, lo, extent);
        a = vec4(anim_decode_vector48(grid_key48(qrow0 + h), lo, extent), 0.0);
        b = vec4(anim_decode_vector48(grid_key48(qrow1 + h), lo, extent), 0.0);
    } else {
        a = grid_value(v0);
        b = grid_value(v1);
    }
    return vec4((a + (b - a) * u).xyz, 0.0);
}

layout(local_size_x = QUATVK_ANIM_LOCAL_SIZE) in;
void main() {
    uvec4 inst, s0;
    uint bind;
    if (!load_instance(inst, s0, bind)) return;
    uvec4 c0 = clips[2u * inst.y];
    uvec4 c1 = clips[2u * inst.y + 1u];
    float t = uintBitsToFloat(inst.z);
    bool compact = HAS_COMPACT && (!HAS_FLOAT_GRID || (c0.z & QUATVK_CLIP_COMPACT) != 0u);
    CompactKeys ck;
    if (compact) ck = compact_begin(c0, c1, t);
    // The key interval [k, k1] and the weight u, once for every track (t is inside the clip).
    uint count = c1.y;
    uint k = 0u;
    float u = 0.0;
    // Held at the first / last key: the stored key itself, as anim_sample_track returns it.
    bool hold = compact || count == 1u || t <= anim_time(c1.x);
    if (!hold) {
        if (t >= anim_time(c1.x + count - 1u)) {
            k = count - 1u;
            hold = true;
        } else {
            k = anim_search_key(c1.x, count, t);
            float t0 = anim_time(c1.x + k), t1 = anim_time(c1.x + k + 1u);
            u = (t - t0) / (t1 - t0);
        }
    }
    uint k1 = min(k + 1u, count - 1u);
    uint table = c0.y;
    // Float blocks in Values from c1.z; quantized blocks in Packed from word c0.w: first the
    // ranges of the quantized translation and scale tracks (six words per joint and path), then
    // the keys. Each array holds only its own blocks, path by path.
    uint quantized = (QUANTIZED_ROTATIONS ? 1u : 0u) | (QUANTIZED_VECTORS ? 6u : 0u);
    uint present = c0.z & ~quantized;
    uint blocks = bitCount(present);
    uint block_t = present & 1u;
    uint block_s = block_t + ((present >> 1) & 1u);
    uint row0 = c1.z + k * blocks * table;   // first value of key k
    uint row1 = c1.z + k1 * blocks * table;  // first value of key k1
    uint qpresent = c0.z & quantized;
    uint qblocks = bitCount(qpresent);
    uint qblock_t = qpresent & 1u;
    uint qblock_s = qblock_t + ((qpresent >> 1) & 1u);
    uint range_s = c0.w + QUATVK_QUANT_RANGE_WORDS * ((qpresent >> 1) & 1u) * table;  // scale ranges
    uint qkeys = 2u * (c0.w + QUATVK_QUANT_RANGE_WORDS * bitCount(qpresent & 6u) * table);  // first half
    uint qrow0 = qkeys + 3u * k * qblocks * table;   // key k's first half
    uint qrow1 = qkeys + 3u * k1 * qblocks * table;  // key k1's first half
    // The previous joint's model rows: in a depth-first skeleton most joints follow their parent
    // directly (a limb is a chain), and then the parent is not read back from memory.
    vec4 q0 = vec4(0.0), q1 = vec4(0.0), q2 = vec4(0.0);
    for (uint j = 0u; j < s0.y; ++j) {
        uint jj = s0.x + j;
        // One record: the rest translation, the parent and which paths the clip animates.
        uvec4 rec = grid_joint(c1.w + jj);
        uint g = rec.w >> QUATVK_TRACK_FLAGS_SHIFT;  // animated paths (the grid record's top byte)
        int parent = int(rec.w & QUATVK_TRACK_KEY_MASK) - 1;
        vec3 rest_translation = uintBitsToFloat(rec.xyz);
        vec4 r, tr, sc;
        if (compact) {
            if (!compact_path(ck, g, 0u, r)) r = grid_rest_rotation(jj);
            if (!compact_path(ck, g, 1u, tr)) tr = vec4(rest_translation, 0.0);
            if (!compact_path(ck, g, 2u, sc)) sc = HAS_SCALE ? grid_rest_scale(jj) : vec4(1.0, 1.0, 1.0, 0.0);
        } else {
        if ((g & 1u) != 0u) {
            vec4 a, b;
            if (QUANTIZED_ROTATIONS) {
                a = anim_decode_rotation48(grid_key48(qrow0 + 3u * j));
                b = hold ? a : anim_decode_rotation48(grid_key48(qrow1 + 3u * j));
            } else {
                a = grid_value(row0 + j);
                b = hold ? a : grid_value(row1 + j);
            }
            r = hold ? a : anim_normalize_or_identity(anim_slerp_shortest(a, b, u));
        } else {
            r = grid_rest_rotation(jj);
        }
        if ((g & 2u) != 0u) {
            tr = grid_lerp_vector(c0.w + QUATVK_QUANT_RANGE_WORDS * j, qrow0, qrow1, 3u * (qblock_t * table + j),
                                  row0 + block_t * table + j, row1 + block_t * table + j, u);
        } else {
            tr = vec4(rest_translation, 0.0);
        }
        if (!HAS_SCALE) {
            sc = vec4(1.0, 1.0, 1.0, 0.0);
        } else if ((g & 4u) != 0u) {
            sc = grid_lerp_vector(range_s + QUATVK_QUANT_RANGE_WORDS * j, qrow0, qrow1, 3u * (qblock_s * table + j),
                                  row0 + block_s * table + j, row1 + block_s * table + j, u);
        } else {
            sc = grid_rest_scale(jj);
        }
        }
        uint o = inst.w + j;
        if (WRITE_LOCAL_OUTPUT) {
            grid_store_local(3u * o, r);
            grid_store_local(3u * o + 1u, tr);
            grid_store_local(3u * o + 2u, sc);
        }
        if (!HIERARCHY) continue;  // the sample stage alone: local transforms only
        vec4 p0 = q0, p1 = q1, p2 = q2;
        if (parent >= 0 && uint(parent) + 1u != j) {
            uint po = 3u * (inst.w + uint(parent));
            p0 = grid_model(po); p1 = grid_model(po + 1u); p2 = grid_model(po + 2u);
        }
        compose_rows(parent >= 0, p0, p1, p2, r, tr, sc, q0, q1, q2);
        grid_store_model(3u * o, q0);
        grid_store_model(3u * o + 1u, q1);
        grid_store_model(3u * o + 2u, q2);
        if (HAS_BIND && bind != NO_BIND) {
            uint b = 3u * (bind + j);
            vec4 b0 = grid_bind(b), b1 = grid_bind(b + 1u), b2 = grid_bind(b + 2u);
            grid_store_skin(3u * o, skin_row(q0, b0, b1, b2));
            grid_store_skin(3u * o + 1u, skin_row(q1, b0, b1, b2));
            grid_store_skin(3u * o + 2u, skin_row(q2, b0, b1, b2));
        }
    }
}
