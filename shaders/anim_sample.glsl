// Skeletal animation on the GPU: the resident data (skeletons, clips), the per-call data
// (instances) and the outputs, and pose_joint(): sample one joint's local transform (glTF 2.0
// semantics, as sample_cpu() in src/anim/sample_cpu.cpp) and compose it with its parent's model
// matrix. The three anim_pose_*.comp shaders differ only in which invocation poses which joint,
// i.e. in how they walk the hierarchy. Layouts are written by src/anim/build.cpp (resident) and
// src/anim/sample_jobs.cpp (per call).
#extension GL_EXT_control_flow_attributes : enable

#include "shared.h"
#include "quat.glsl"
#include "affine.glsl"

// --- Resident buffers (uploaded once by AnimationEngine::upload) ---------------------------------
// Per skeleton, two uvec4: (first joint in Joints, joint count, offset in Levels, depth),
// (first matrix in Binds or NO_BIND, widest level, 0, 0).
layout(std430, binding = QUATVK_ANIM_BINDING_SKELETONS) readonly buffer Skeletons { uvec4 skeletons[]; };
// Per joint: rest rotation (x,y,z,w, normalized), rest translation (.w = the parent joint or −1,
// as a float: one load gives both), rest scale (.w 0), (parent joint or −1, depth level, 0, 0).
struct Joint { vec4 rotation; vec4 translation; vec4 scale; ivec4 info; };
layout(std430, binding = QUATVK_ANIM_BINDING_JOINTS) readonly buffer Joints { Joint joints[]; };
// Inverse bind matrices: three rows per joint.
layout(std430, binding = QUATVK_ANIM_BINDING_BINDS) readonly buffer Binds { vec4 binds[]; };
// Per skeleton at its offset: depth + 1 level starts, then the joints ordered by level.
layout(std430, binding = QUATVK_ANIM_BINDING_LEVELS) readonly buffer Levels { uint levels[]; };
// Per clip, two uvec4: (first track descriptor, joints in its track table, 0, 0) and, for a grid
// clip, (first key time, key count, first value, first GridJoints record); see anim_pose_grid.comp.
layout(std430, binding = QUATVK_ANIM_BINDING_CLIPS) readonly buffer Clips { uvec4 clips[]; };
// Track table: three descriptors per joint (rotation, translation, scale):
// (first time in Times, first value in Values, key count | flags << 24, bits of 1/key interval).
// key count 0: no track, the rest value is kept.
layout(std430, binding = QUATVK_ANIM_BINDING_TRACKS) readonly buffer Tracks { uvec4 tracks[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_TIMES) readonly buffer Times { float times[]; };
// One vec4 per key (x,y,z,w rotation or x,y,z,0), three per CUBICSPLINE key (in, value, out).
layout(std430, binding = QUATVK_ANIM_BINDING_VALUES) readonly buffer Values { vec4 values[]; };
// QUANTIZED tracks keep their keys in Packed instead (anim_keys.glsl): 48 bits per key from word
// first value (rotation) or, after the track's range (six words), from word first value + 6.
layout(std430, binding = QUATVK_ANIM_BINDING_PACKED) readonly buffer Packed { uint packed_words[]; };

// Reads of the resident buffers: from the storage buffers above or, with QUATVK_TEXEL_READS
// (anim_pose_serial_texel.comp, AnimationEngineOptions::texel_reads), through uniform texel
// buffers of the same bindings (R32G32B32A32_UINT views; Times and Packed R32_UINT; raw bits):
// on lavapipe a texelFetch gathers the lanes at once where an SSBO load loops over them.
#ifdef QUATVK_TEXEL_READS
layout(binding = QUATVK_ANIM_BINDING_JOINTS) uniform usamplerBuffer anim_joints_texels;  // four per Joint
layout(binding = QUATVK_ANIM_BINDING_BINDS) uniform usamplerBuffer anim_binds_texels;
layout(binding = QUATVK_ANIM_BINDING_TRACKS) uniform usamplerBuffer anim_tracks_texels;
layout(binding = QUATVK_ANIM_BINDING_TIMES) uniform usamplerBuffer anim_times_texels;  // R32_UINT
layout(binding = QUATVK_ANIM_BINDING_VALUES) uniform usamplerBuffer anim_values_texels;
layout(binding = QUATVK_ANIM_BINDING_PACKED) uniform usamplerBuffer anim_packed_texels;  // R32_UINT
layout(binding = QUATVK_ANIM_BINDING_GRID_JOINTS) uniform usamplerBuffer anim_grid_joints_texels;
uvec4 anim_grid_joint(uint i) { return texelFetch(anim_grid_joints_texels, int(i)); }
float anim_time(uint i) { return uintBitsToFloat(texelFetch(anim_times_texels, int(i)).x); }
vec4 anim_value(uint i) { return uintBitsToFloat(texelFetch(anim_values_texels, int(i))); }
uvec4 anim_track(uint i) { return texelFetch(anim_tracks_texels, int(i)); }
vec4 anim_bind_row(uint i) { return uintBitsToFloat(texelFetch(anim_binds_texels, int(i))); }
vec4 anim_rest_rotation(uint jj) { return uintBitsToFloat(texelFetch(anim_joints_texels, int(4u * jj))); }
vec4 anim_rest_translation(uint jj) { return uintBitsToFloat(texelFetch(anim_joints_texels, int(4u * jj + 1u))); }
vec4 anim_rest_scale(uint jj) { return uintBitsToFloat(texelFetch(anim_joints_texels, int(4u * jj + 2u))); }
uint anim_word(uint w) { return texelFetch(anim_packed_texels, int(w)).x; }
#else
float anim_time(uint i) { return times[i]; }
vec4 anim_value(uint i) { return values[i]; }
uvec4 anim_track(uint i) { return tracks[i]; }
vec4 anim_bind_row(uint i) { return binds[i]; }
vec4 anim_rest_rotation(uint jj) { return joints[jj].rotation; }
vec4 anim_rest_translation(uint jj) { return joints[jj].translation; }
vec4 anim_rest_scale(uint jj) { return joints[jj].scale; }
uint anim_word(uint w) { return packed_words[w]; }
#endif
#include "anim_keys.glsl"

#include "anim_search.glsl"

// --- Per call ------------------------------------------------------------------------------------
// Per instance: (skeleton, clip, bits of the clip time — already clamped/wrapped on the host,
// first output joint).
layout(std430, binding = QUATVK_ANIM_BINDING_INSTANCES) readonly buffer Instances { uvec4 instances[]; };
// Outputs, per joint: local (rotation, translation, scale), model rows, skinning rows.
layout(std430, binding = QUATVK_ANIM_BINDING_LOCAL) writeonly buffer LocalOut { vec4 local_out[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_MODEL) coherent buffer ModelOut { vec4 model_out[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_SKIN) writeonly buffer SkinOut { vec4 skin_out[]; };
// Grid clips (every track LINEAR on one shared key-time array): per clip, one record per joint
// of every skeleton (in Joints' order): the rest translation's bits and (parent + 1) | the paths
// the clip animates << 24 (bit 0 rotation, 1 translation, 2 scale). See anim_pose_grid.comp.
layout(std430, binding = QUATVK_ANIM_BINDING_GRID_JOINTS) readonly buffer GridJoints { uvec4 grid_joints[]; };
#ifndef QUATVK_TEXEL_READS
uvec4 anim_grid_joint(uint i) { return grid_joints[i]; }
#endif

// instance_count; groups_x: workgroups per row of the dispatch grid (instances beyond 65535 use
// .y); level: anim_pose_level only, the depth level this dispatch poses; flags: WRITE_LOCAL.
layout(push_constant) uniform Push { QUATVK_ANIM_PUSH_FIELDS } pc;

// A shader may define these as specialization constants, set per uploaded set, so that code the
// set does not need is compiled out (on lavapipe, masked-off code still runs):
//   ANIM_HAS_BIND    some skeleton has inverse bind matrices (else no skinning code)
//   ANIM_HAS_STEP    some track is STEP;  ANIM_HAS_CUBIC  some track is CUBICSPLINE
//   ANIM_HAS_SEARCH  some track has non-uniform key times (else only the constant-rate lookup)
//   ANIM_HAS_SCALE   some track animates scale
//   ANIM_WRITE_LOCAL write the local transforms (default: the push constant's WRITE_LOCAL bit)
#ifndef ANIM_HAS_BIND
#define ANIM_HAS_BIND true
#endif
// ANIM_HIERARCHY false: the sample stage alone (local transforms only; SampleJob).
#ifndef ANIM_HIERARCHY
#define ANIM_HIERARCHY true
#endif
#ifndef ANIM_HAS_STEP
#define ANIM_HAS_STEP true
#endif
#ifndef ANIM_HAS_CUBIC
#define ANIM_HAS_CUBIC true
#endif
#ifndef ANIM_HAS_SEARCH
#define ANIM_HAS_SEARCH true
#endif
#ifndef ANIM_HAS_SCALE
#define ANIM_HAS_SCALE true
#endif
//   ANIM_HAS_QUANTIZED some track is QUANTIZED (else no decoding code)
#ifndef ANIM_HAS_QUANTIZED
#define ANIM_HAS_QUANTIZED true
#endif
//   ANIM_HAS_COMPACT some clip is compact (else no compact decoder)
#ifndef ANIM_HAS_COMPACT
#define ANIM_HAS_COMPACT true
#endif
//   ANIM_SLERP_TERMS terms of the slerp series (1–8; the engine computes how many the set's
//                    LINEAR rotation keys need for a truncation error below 2e-9, see slerp_terms())
#ifndef ANIM_SLERP_TERMS
#define ANIM_SLERP_TERMS 8
#endif
#ifndef ANIM_WRITE_LOCAL
#define ANIM_WRITE_LOCAL ((pc.flags & WRITE_LOCAL) != 0u)
#endif

const uint NO_BIND = QUATVK_NO_BIND;
const uint WRITE_LOCAL = QUATVK_ANIM_FLAG_WRITE_LOCAL;
const uint INTERP_STEP = QUATVK_INTERPOLATION_STEP, INTERP_LINEAR = QUATVK_INTERPOLATION_LINEAR,
           INTERP_CUBIC = QUATVK_INTERPOLATION_CUBIC;
const uint TRACK_UNIFORM = QUATVK_TRACK_UNIFORM;  // keys at a constant rate: guess the interval, then correct it
const uint TRACK_QUANTIZED = QUATVK_TRACK_QUANTIZED;

// sin(t·θ)/sin(θ) and sin((1−t)·θ)/sin(θ) for x = cos θ in [cos(π/4), 1]: quat.glsl's series
// with ANIM_SLERP_TERMS terms (fewer where the keys are close enough for the same truncation
// error, chosen by anim::build) and no μ correction: truncation error < 1e-8 on that range with
// all 8. Only multiplies and adds, so the result does not depend on the driver's acos/sin.
vec2 anim_sin_ratios(float t, float x) { return slerp_series(vec2(t, 1.0 - t), x - 1.0, ANIM_SLERP_TERMS, 1.0); }

// Shortest-path slerp of unit quaternions (x,y,z,w). The path is chosen by the sign of the dot
// product alone (BoxAnimated's 180° turn has dot −4.5e-11). Half-angle reduction: slerp to or
// from the midpoint h, whose dot with either end is sqrt((1 + d)/2) ≥ 0.707.
vec4 anim_slerp_shortest(vec4 a, vec4 b, float u) {
    float d = dot(a, b);
    if (d < 0.0) { b = -b; d = -d; }
    d = min(d, 1.0);
    vec4 h = (a + b) * inversesqrt(2.0 + 2.0 * d);
    float x = sqrt(0.5 + 0.5 * d);
    vec4 p = a, q = h;
    float s = 2.0 * u;
    if (u > 0.5) { p = h; q = b; s = 2.0 * u - 1.0; }
    vec2 c = anim_sin_ratios(s, x);  // (weight of q, weight of p)
    return c.y * p + c.x * q;
}

vec4 anim_normalize_or_identity(vec4 q) {
    float n2 = dot(q, q);
    return n2 > 1e-30 ? q * inversesqrt(n2) : vec4(0.0, 0.0, 0.0, 1.0);
}

#include "anim_compact.glsl"

// Keys k and k1 of a QUANTIZED (STEP or LINEAR) track, decoded; the range read once.
void anim_quantized_keys(uvec4 tr, uint k, uint k1, bool rotation, out vec4 a, out vec4 b) {
    if (rotation) {
        a = anim_decode_rotation48(anim_key48(2u * tr.y + 3u * k));
        b = anim_decode_rotation48(anim_key48(2u * tr.y + 3u * k1));
        return;
    }
    vec3 lo, extent;
    anim_key_range(tr.y, lo, extent);
    uint h0 = 2u * (tr.y + QUATVK_QUANT_RANGE_WORDS);
    a = vec4(anim_decode_vector48(anim_key48(h0 + 3u * k), lo, extent), 0.0);
    b = vec4(anim_decode_vector48(anim_key48(h0 + 3u * k1), lo, extent), 0.0);
}

// Value of a track at clip time t (see sample_track() in src/anim/sample_cpu.cpp).
vec4 anim_sample_track(uvec4 tr, float t, bool rotation) {
    uint count = tr.z & QUATVK_TRACK_KEY_MASK;
    uint interp = (tr.z >> QUATVK_TRACK_FLAGS_SHIFT) & QUATVK_TRACK_INTERPOLATION_MASK;
    bool quantized = ANIM_HAS_QUANTIZED && (tr.z & (TRACK_QUANTIZED << QUATVK_TRACK_FLAGS_SHIFT)) != 0u;
    bool cubic = ANIM_HAS_CUBIC && interp == INTERP_CUBIC;  // never QUANTIZED (anim::build)
    uint stride = cubic ? 3u : 1u;
    uint at = cubic ? 1u : 0u;
    float first = anim_time(tr.x);
    float last = anim_time(tr.x + count - 1u);
    vec4 a, b;
    if (count == 1u || t <= first || t >= last) {
        uint held = (count == 1u || t <= first) ? 0u : count - 1u;
        if (!quantized) return anim_value(tr.y + held * stride + at);
        anim_quantized_keys(tr, held, held, rotation, a, b);
        return a;
    }
    // k: the largest key with times[k] ≤ t, k ≤ count − 2 (first < t < last here).
    uint k;
    if (!ANIM_HAS_SEARCH || (tr.z & (TRACK_UNIFORM << QUATVK_TRACK_FLAGS_SHIFT)) != 0u) {
        float guess = clamp(floor((t - first) * uintBitsToFloat(tr.w)), 0.0, float(count - 2u));
        k = uint(guess);
        while (k > 0u && anim_time(tr.x + k) > t) --k;
        while (k + 2u < count && anim_time(tr.x + k + 1u) <= t) ++k;
    } else {
        k = anim_search_key(tr.x, count, t);
    }
    float t0 = anim_time(tr.x + k), t1 = anim_time(tr.x + k + 1u);
    float dt = t1 - t0;
    float u = (t - t0) / dt;
    uint v = tr.y + k * stride;
    if (quantized) {
        bool step = ANIM_HAS_STEP && interp == INTERP_STEP;
        anim_quantized_keys(tr, k, step ? k : k + 1u, rotation, a, b);
        if (ANIM_HAS_STEP && interp == INTERP_STEP) return a;
    } else {
        if (ANIM_HAS_STEP && interp == INTERP_STEP) return anim_value(v);
        a = anim_value(v);
        b = anim_value(v + 1u);
    }
    if (!ANIM_HAS_CUBIC || interp == INTERP_LINEAR) {
        if (rotation) return anim_normalize_or_identity(anim_slerp_shortest(a, b, u));
        return a + (b - a) * u;
    }
    float u2 = u * u, u3 = u2 * u;
    float h00 = 2.0 * u3 - 3.0 * u2 + 1.0, h10 = u3 - 2.0 * u2 + u;
    float h01 = -2.0 * u3 + 3.0 * u2, h11 = u3 - u2;
    vec4 v0 = anim_value(v + 1u), b0 = anim_value(v + 2u), a1 = anim_value(v + 3u), v1 = anim_value(v + 4u);
    vec4 p = h00 * v0 + (h10 * dt) * b0 + h01 * v1 + (h11 * dt) * a1;
    return rotation ? anim_normalize_or_identity(p) : p;
}

// compose_rows, then the model rows and the skinning rows = model · inverse bind written at
// output joint o. Returns the model rows in m0..m2.
void compose_store_rows(uint o, bool has_parent, vec4 p0, vec4 p1, vec4 p2, uint bind, uint j, vec4 r, vec4 tr,
                        vec4 sc, out vec4 m0, out vec4 m1, out vec4 m2) {
    compose_rows(has_parent, p0, p1, p2, r, tr, sc, m0, m1, m2);
    model_out[3u * o] = m0;
    model_out[3u * o + 1u] = m1;
    model_out[3u * o + 2u] = m2;
    if (ANIM_HAS_BIND && bind != NO_BIND) {
        uint b = 3u * (bind + j);
        vec4 b0 = anim_bind_row(b), b1 = anim_bind_row(b + 1u), b2 = anim_bind_row(b + 2u);
        skin_out[3u * o] = skin_row(m0, b0, b1, b2);
        skin_out[3u * o + 1u] = skin_row(m1, b0, b1, b2);
        skin_out[3u * o + 2u] = skin_row(m2, b0, b1, b2);
    }
}

// The same, with the parent's rows read from the model output (posed already).
void compose_and_store(uint out0, uint o, int parent, uint bind, uint j, vec4 r, vec4 tr, vec4 sc) {
    vec4 p0 = vec4(0.0), p1 = vec4(0.0), p2 = vec4(0.0);
    if (parent >= 0) {
        uint po = 3u * (out0 + uint(parent));
        p0 = model_out[po]; p1 = model_out[po + 1u]; p2 = model_out[po + 2u];
    }
    vec4 m0, m1, m2;
    compose_store_rows(o, parent >= 0, p0, p1, p2, bind, j, r, tr, sc, m0, m1, m2);
}

// Pose joint j of instance `inst` (its parent must be posed already): local transform, model
// rows = parent model · [R·S | T], skinning rows = model · inverse bind.
// s0 = skeletons[2·skeleton], bind = skeletons[2·skeleton + 1].x, c = clips[2·clip], t = clip time.
void pose_joint_of(uvec4 inst, uvec4 s0, uint bind, uvec4 c, float t, uint j) {
    uint jj = s0.x + j;
    vec4 jt = anim_rest_translation(jj);  // rest translation, parent in .w
    int parent = int(jt.w);
    vec4 r, tr, sc;
    if (ANIM_HAS_COMPACT && (c.z & QUATVK_CLIP_COMPACT) != 0u) {
        // A compact clip: walk the grid records of the joints before j to find its tracks' words
        // (the grid shader walks every joint in order and needs no such walk).
        uvec4 c1 = clips[2u * inst.y + 1u];
        CompactKeys ck = compact_begin(c, c1, t);
        for (uint i = 0u; i < j && i < c.y; ++i) compact_skip_joint(ck, anim_grid_joint(c1.w + s0.x + i).w >> QUATVK_TRACK_FLAGS_SHIFT);
        uint g = j < c.y ? anim_grid_joint(c1.w + jj).w >> QUATVK_TRACK_FLAGS_SHIFT : 0u;
        if (!compact_path(ck, g, 0u, r)) r = anim_rest_rotation(jj);
        if (!compact_path(ck, g, 1u, tr)) tr = vec4(jt.xyz, 0.0);
        if (!compact_path(ck, g, 2u, sc)) sc = anim_rest_scale(jj);
    } else {
        uvec4 rt = uvec4(0u), tt = uvec4(0u), st = uvec4(0u);
        if (j < c.y) {
            uint d = c.x + 3u * j;
            rt = anim_track(d);
            tt = anim_track(d + 1u);
            if (ANIM_HAS_SCALE) st = anim_track(d + 2u);
        }
        // Rest values are read only where a path has no track.
        if ((rt.z & QUATVK_TRACK_KEY_MASK) != 0u) r = anim_sample_track(rt, t, true); else r = anim_rest_rotation(jj);
        if ((tt.z & QUATVK_TRACK_KEY_MASK) != 0u) tr = vec4(anim_sample_track(tt, t, false).xyz, 0.0); else tr = vec4(jt.xyz, 0.0);
        if ((st.z & QUATVK_TRACK_KEY_MASK) != 0u) sc = vec4(anim_sample_track(st, t, false).xyz, 0.0); else sc = anim_rest_scale(jj);
    }
    uint o = inst.w + j;
    if (ANIM_WRITE_LOCAL) {
        local_out[3u * o] = r;
        local_out[3u * o + 1u] = tr;
        local_out[3u * o + 2u] = sc;
    }
    if (ANIM_HIERARCHY) compose_and_store(inst.w, o, parent, bind, j, r, tr, sc);
}

// --- GPU-driven input (QUATVK_ANIM_FLAG_GPU_INPUT; anim_pose_serial only) -----------------------
// The caller's instance count, written on the GPU, and the clips' ranges for clamping/wrapping.
layout(std430, binding = QUATVK_ANIM_BINDING_COUNT) readonly buffer Count { uint gpu_instance_count[]; };
layout(std430, binding = QUATVK_ANIM_BINDING_CLIP_RANGES) readonly buffer ClipRanges { vec4 clip_ranges[]; };

// clip_time() of src/anim/animation.cpp: clamp, or loop into [start, end]; false for a NaN time,
// an infinite one with loop, or an unknown wrap mode.
bool gpu_clip_time(float start, float end, float time, uint wrap, out float t) {
    t = start;
    if (isnan(time) || wrap > 1u) return false;
    if (wrap == 1u) {
        if (isinf(time)) return false;
        float duration = end - start;
        if (!(duration > 0.0)) return true;
        float r = mod(time - start, duration);  // ≥ 0, as fmod made non-negative
        t = min(start + r, end);
        return true;
    }
    t = clamp(time, start, end);
    return true;
}

// A GPU-driven record the host could not check: its whole output slot is identity transforms
// (a defined result, never stale or garbage data).
void write_identity_slot(uint first, uint joints) {
    for (uint j = 0u; j < joints; ++j) {
        uint o = first + j;
        if (ANIM_WRITE_LOCAL) {
            local_out[3u * o] = vec4(0.0, 0.0, 0.0, 1.0);
            local_out[3u * o + 1u] = vec4(0.0);
            local_out[3u * o + 2u] = vec4(1.0, 1.0, 1.0, 0.0);
        }
        if (!ANIM_HIERARCHY) continue;  // a sample job's local transforms only: no model binding
        for (uint r = 0u; r < 3u; ++r) {
            vec4 row = vec4(r == 0u ? 1.0 : 0.0, r == 1u ? 1.0 : 0.0, r == 2u ? 1.0 : 0.0, 0.0);
            model_out[3u * o + r] = row;
            if (ANIM_HAS_BIND) skin_out[3u * o + r] = row;
        }
    }
}

// The instance of this invocation (one per instance: anim_pose_serial, anim_pose_grid), with its
// skeleton's record and inverse-bind offset; false past the batch's end. With GPU_INPUT the
// record is the caller's anim::Instance, checked and clamped/wrapped here as the host does
// (instance_check.hpp) — an invalid one gets identity transforms.
bool load_instance(out uvec4 inst, out uvec4 skeleton, out uint bind) {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * pc.groups_x * QUATVK_ANIM_LOCAL_SIZE;
    if ((pc.flags & QUATVK_ANIM_FLAG_GPU_INPUT) != 0u) {
        if (i >= min(gpu_instance_count[0], pc.instance_count)) return false;
        uvec4 raw = instances[i];
        uint first = i * pc.stride;
        bool ok = raw.x < pc.skeleton_count && raw.y < pc.clip_count;
        float t = 0.0;
        if (ok) {
            skeleton = skeletons[2u * raw.x];
            vec4 range = clip_ranges[raw.y];
            ok = skeleton.y <= pc.stride && floatBitsToUint(range.z) <= skeleton.y &&
                 gpu_clip_time(range.x, range.y, uintBitsToFloat(raw.z), raw.w, t);
        }
        if (!ok) {
            if (pc.clip_base == 0u) write_identity_slot(first, pc.stride);  // by the first page's dispatch
            return false;
        }
        // Clips [clip_base, clip_base + level) are this dispatch's page (its clip buffers, local
        // clip indices); another page's dispatch poses the others.
        uint local_clip = raw.y - pc.clip_base;
        if (raw.y < pc.clip_base || local_clip >= pc.level) return false;
        inst = uvec4(raw.x, local_clip, floatBitsToUint(t), first);
        bind = skeletons[2u * inst.x + 1u].x;
        return true;
    }
    if (i >= pc.instance_count) return false;
    inst = instances[i];
    skeleton = skeletons[2u * inst.x];
    bind = skeletons[2u * inst.x + 1u].x;
    return true;
}

void pose_joint(uvec4 inst, uint j) {
    pose_joint_of(inst, skeletons[2u * inst.x], skeletons[2u * inst.x + 1u].x, clips[2u * inst.y],
                  uintBitsToFloat(inst.z), j);
}
