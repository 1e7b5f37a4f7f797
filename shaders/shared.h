// What the C++ side (src/gpu, src/anim) and the shaders must agree on, written once: local sizes,
// binding numbers, specialization-constant ids, push-constant layouts and flag bits. Included by
// GLSL (glslang, #include "shared.h") and by C++ (g++, #include "shared.h" with shaders/ on the
// private include path). Only #defines and, for C++, the push structs with their size checks.
#ifndef QUATVK_SHARED_H
#define QUATVK_SHARED_H

// The spec's guaranteed minimum of maxComputeWorkGroupCount[0..2]: dispatch grids stay within it.
#define QUATVK_MAX_GROUPS 65535u

// ---- Batch engine (batch.glsl, src/gpu/engine.cpp) -----------------------------------------------
#define QUATVK_BATCH_LOCAL_SIZE 64u
// Push constants of every batch shader: the dispatch's first element in the bound buffers, its
// element count, operation-specific flags, and an operation-specific constant (t in .x, or a
// constant quaternion).
#define QUATVK_BATCH_PUSH_FIELDS \
    uint base;                   \
    uint count;                  \
    uint flags;                  \
    uint unused;                 \
    vec4 param;
#define QUATVK_FLAG_T_PER_ELEMENT 1u   // interpolate: t from binding 2, else param.x
#define QUATVK_FLAG_CONSTANT_LEFT 1u   // compose: param ⊗ b[i]
#define QUATVK_FLAG_CONSTANT_RIGHT 2u  // compose: a[i] ⊗ param
#define QUATVK_FLAG_TRANSLATION 1u     // to-matrix: translations from binding 1
// interpolate.glsl specialization constants, and the modes (the order of quatvk::GpuMode).
#define QUATVK_SPEC_MODE 0
#define QUATVK_SPEC_EXTRAPOLATE 1
// Input checks (every batch shader but normalize): the specialization id of CHECK_INPUTS, and
// the binding of the counter of invalid elements (uint count, uint first index in the chunk),
// the last binding of each shader.
#define QUATVK_SPEC_CHECK_INPUTS 2
#define QUATVK_INTERPOLATE_BINDING_INVALID 4
#define QUATVK_BATCH_BINDING_INVALID 3  // compose, rotate, to-matrix
#define QUATVK_MODE_LERP 0u
#define QUATVK_MODE_NLERP 1u
#define QUATVK_MODE_SLERP 2u
#define QUATVK_MODE_SLERP_FAST 3u
#define QUATVK_MODE_SLERP_TRIG 4u
#define QUATVK_MODE_MATRIX_POWER 5u
// normalize.comp status words (the values of quatvk::NormalizeStatus).
#define QUATVK_STATUS_OK 0u
#define QUATVK_STATUS_ZERO 1u
#define QUATVK_STATUS_NOT_FINITE 2u

// ---- The slerp series (quat.glsl slerp_series; src/anim/build.cpp picks its length) ------------
// D. Eberly, "A Fast and Accurate Algorithm for Computing SLERP" (2011): for x = cos θ,
// sin(sθ)/sin θ = s·(1 + c_1(x−1)(1 + c_2(x−1)(1 + …))), c_i = U(i)·s² − V(i), i = 1, 2, …
#define QUATVK_SLERP_U(i) (1.0 / ((i) * (2.0 * (i) + 1.0)))
#define QUATVK_SLERP_V(i) ((i) / (2.0 * (i) + 1.0))
#define QUATVK_SLERP_MAX_TERMS 8

// ---- Animation (anim_sample.glsl, src/anim/sample_jobs.cpp) --------------------------------------
#define QUATVK_ANIM_LOCAL_SIZE 8u
#define QUATVK_ANIM_BINDING_SKELETONS 0
#define QUATVK_ANIM_BINDING_JOINTS 1
#define QUATVK_ANIM_BINDING_BINDS 2
#define QUATVK_ANIM_BINDING_LEVELS 3
#define QUATVK_ANIM_BINDING_CLIPS 4
#define QUATVK_ANIM_BINDING_TRACKS 5
#define QUATVK_ANIM_BINDING_TIMES 6
#define QUATVK_ANIM_BINDING_VALUES 7
#define QUATVK_ANIM_BINDING_INSTANCES 8
#define QUATVK_ANIM_BINDING_LOCAL 9
#define QUATVK_ANIM_BINDING_MODEL 10
#define QUATVK_ANIM_BINDING_SKIN 11
#define QUATVK_ANIM_BINDING_GRID_JOINTS 12
#define QUATVK_ANIM_BINDING_PACKED 13  // quantized keys (anim_keys.glsl), uint words
#define QUATVK_ANIM_BINDING_COUNT 14        // GPU-driven input: the caller's instance count (one uint)
#define QUATVK_ANIM_BINDING_CLIP_RANGES 15  // per clip: (start, end, bits of the joints it animates, 0)
#define QUATVK_ANIM_BINDINGS 16u
// Push constants of the anim_pose_* shaders. instance_count: the batch, or with GPU_INPUT the
// capacity (the count itself is read from binding COUNT); the four last fields are GPU_INPUT's:
// the set's skeleton and clip counts, the output joints of one instance (instance i's first
// output joint is i · stride), and the first clip of the page this dispatch samples (a set split
// into pages: ResidentSet::Impl::Page), whose clip count is then in `level` (a GPU_INPUT dispatch
// is serial: no level of its own).
#define QUATVK_ANIM_PUSH_FIELDS \
    uint instance_count;        \
    uint groups_x;              \
    uint level;                 \
    uint flags;                 \
    uint skeleton_count;        \
    uint clip_count;            \
    uint stride;                \
    uint clip_base;
#define QUATVK_ANIM_FLAG_WRITE_LOCAL 1u
// The instance records are the caller's anim::Instance (skeleton, clip, time as float bits,
// wrap: 0 clamp, 1 loop), validated, clamped/wrapped on the GPU (anim_sample.glsl).
#define QUATVK_ANIM_FLAG_GPU_INPUT 2u
// Track descriptors: key count | flags << 24; flags = interpolation (0 step, 1 linear, 2 cubic,
// the order of anim::Interpolation) | uniform key times.
#define QUATVK_TRACK_FLAGS_SHIFT 24u
#define QUATVK_TRACK_KEY_MASK 0xffffffu
#define QUATVK_TRACK_INTERPOLATION_MASK 3u
#define QUATVK_TRACK_UNIFORM 4u
#define QUATVK_TRACK_QUANTIZED 8u  // keys in Packed (48 bits each, anim_keys.glsl), not in Values
#define QUATVK_INTERPOLATION_STEP 0u
#define QUATVK_INTERPOLATION_LINEAR 1u
#define QUATVK_INTERPOLATION_CUBIC 2u
#define QUATVK_NO_BIND 0xffffffffu  // a skeleton without inverse bind matrices
// Specialization constants of anim_pose_serial.comp ...
#define QUATVK_SERIAL_SPEC_WRITE_LOCAL 0
#define QUATVK_SERIAL_SPEC_HAS_BIND 1
#define QUATVK_SERIAL_SPEC_HAS_STEP 2
#define QUATVK_SERIAL_SPEC_HAS_CUBIC 3
#define QUATVK_SERIAL_SPEC_HAS_SEARCH 4
#define QUATVK_SERIAL_SPEC_HAS_SCALE 5
#define QUATVK_SERIAL_SPEC_SLERP_TERMS 6
#define QUATVK_SERIAL_SPEC_HIERARCHY 7  // false: local transforms only (the sample stage)
#define QUATVK_SERIAL_SPEC_HAS_QUANTIZED 8  // some track has QUANTIZED keys
#define QUATVK_SERIAL_SPEC_HAS_COMPACT 9  // some clip is compact
#define QUATVK_SERIAL_SPECS 10
// ... and of anim_pose_grid*.comp.
#define QUATVK_GRID_SPEC_WRITE_LOCAL 0
#define QUATVK_GRID_SPEC_HAS_BIND 1
#define QUATVK_GRID_SPEC_HAS_SCALE 2
#define QUATVK_GRID_SPEC_SLERP_TERMS 3
#define QUATVK_GRID_SPEC_HIERARCHY 4
#define QUATVK_GRID_SPEC_QUANTIZED_ROTATIONS 5  // every grid clip's rotation keys are quantized
#define QUATVK_GRID_SPEC_QUANTIZED_VECTORS 6    // every grid clip's translation and scale keys are
#define QUATVK_GRID_SPEC_HAS_COMPACT 7     // some grid clip is compact
#define QUATVK_GRID_SPEC_HAS_FLOAT_GRID 8  // some grid clip is not
#define QUATVK_GRID_SPECS 9

// ---- Quantized keys (anim_keys.glsl decodes, src/anim/quantize.cpp encodes) ---------------------
// Every quantized key is 48 bits: three 16-bit halves, key e of an array at halves 3e..3e+2 of
// uint words (low half first). Rotations, "smallest three" (as ozz-animation and ACL): bits 0–1
// the index of the largest-magnitude component (dropped, its sign made positive: q ≡ −q), then
// the other three in index order, 15 bits each over [−1/√2, 1/√2]: c = (code − 16383) · step,
// step = (1/√2) / 16383 = 4.32e-5, codes 0–32766 (0 exact: identity and axis turns decode exactly).
// Translations and scales: 16 bits per component over the track's own range: c = min + code ·
// extent / 65535 (min and extent: six floats per track, before its keys).
#define QUATVK_QUANT_ROTATION_ZERO 16383.0      // the code of 0; 2·ZERO the code of 1/√2
#define QUATVK_QUANT_ROTATION_RANGE 0.70710678118654752  // 1/√2
#define QUATVK_QUANT_VECTOR_MAX 65535.0         // 2^16 − 1
#define QUATVK_QUANT_RANGE_WORDS 6u             // min.xyz, extent.xyz as float bits

// ---- Compact clips (anim::CompressOptions; anim_compact.glsl decodes, src/anim/compact.cpp encodes) --
// A compact clip is uniformly sampled (resampled at build where it was not): sample k at
// start + k · step (float, two roundings; clips[2c + 1] = (start, samples, step, first grid
// record)), so the key is found in O(1). Its words in Packed, from word P (clips[2c].w,
// even):
//   header (4 words): the clip ranges' offset Q from P (4 + the constants' words), animated
//     tracks A, segments G, the segment records' offset R from P (even)
//   constants: per constant track x, y, z floats, and w for a rotation (4 words)
//   clip ranges: per animated track min then extent floats over all its samples: four
//     components each for a rotation (8 words), three for a translation or scale (6 words)
//   G segment records from P + R, 2 words each: first data word of the segment (from P), bits
//     per sample
//   G × A segment entries, 2 words each (segment-major, from P + R + 2G): the track's range over
//     the segment as 8-bit fractions of its clip range (word 0: min.x, min.y, min.z, extent.x;
//     word 1: extent.y, extent.z) of its three stored components, and from bit 16 of word 1 three
//     4-bit codes of the bits per component (codes 0–13: that many bits, 14: 16 bits, 15: 19
//     bits) and 2 bits: for a rotation, the component d the segment drops
//   data: per segment, sample after sample, each sample the animated tracks in joint, path order,
//     the three components' codes (LSB first, across words); then two words of padding.
// Tracks are in joint order, rotation, translation, scale; each joint's paths in its grid record
// (anim_grid.glsl): bits 0–2 the path has a track (else the rest value), bits 3–5 animated
// (else constant). A rotation stores the three components other than d, of the sign that makes
// component d ≥ 0 in that segment ("smallest three" per segment: d is the component farthest from
// 0 over the segment), and d is rebuilt as sqrt(1 − the others' squares).
// A value: clip min + (segment min + segment extent · (code + ½) / 2^bits) · clip extent, with
// segment min and extent in 1/255ths (the middle of the code's cell: no division, and 0 bits is
// the middle of the segment's range).
#define QUATVK_COMPACT_SEGMENT 16u         // samples per segment
#define QUATVK_COMPACT_SEGMENT_SHIFT 4u
#define QUATVK_COMPACT_HEADER_WORDS 4u
#define QUATVK_COMPACT_MAX_BITS 19u        // per component: 3 components and an offset fit in 3 words
#define QUATVK_COMPACT_PAD_WORDS 2u        // after a clip's data: every 3-word read stays inside
#define QUATVK_CLIP_COMPACT 8u             // clips[2c].z bit: a compact clip

// ---- Animation stages (anim_jobs.hpp; anim_blend.comp, anim_local_to_model.comp, anim_skin.comp) ---
// Every pose buffer holds three vec4 per joint (a Transform, or Mat3x4 rows); its records are
// the instance records above (skeleton, clip, time bits, first joint in the buffer).
#define QUATVK_STAGE_LOCAL_SIZE 8u
#define QUATVK_MAX_BLEND_LAYERS 8
#define QUATVK_BLEND_BINDING_SKELETONS 0
#define QUATVK_BLEND_BINDING_JOINTS 1        // rest pose (the fallback below the threshold)
#define QUATVK_BLEND_BINDING_OUT_RECORDS 2
#define QUATVK_BLEND_BINDING_OUT 3
#define QUATVK_BLEND_BINDING_LAYER_RECORDS 4
#define QUATVK_BLEND_BINDING_LAYERS 5
#define QUATVK_BLEND_BINDING_ADDITIVE_RECORDS 6
#define QUATVK_BLEND_BINDING_ADDITIVE 7
#define QUATVK_BLEND_BINDING_WEIGHTS 8       // (layers + additive) × instances, layer-major
#define QUATVK_BLEND_BINDING_MASKS 9         // (layers + additive) × output joints, where masked
#define QUATVK_BLEND_BINDINGS 10u
#define QUATVK_BLEND_PUSH_FIELDS                      \
    uint instance_count;                              \
    uint groups_x;                                    \
    uint layers;                                      \
    uint additive;                                    \
    uint flags;                                       \
    float threshold;                                  \
    uint total_joints;                                \
    uint unused;                                      \
    uint layer_first[QUATVK_MAX_BLEND_LAYERS];        \
    uint additive_first[QUATVK_MAX_BLEND_LAYERS];
#define QUATVK_BLEND_FLAG_MASKS 1u
#define QUATVK_HIERARCHY_BINDING_SKELETONS 0
#define QUATVK_HIERARCHY_BINDING_JOINTS 1
#define QUATVK_HIERARCHY_BINDING_BINDS 2
#define QUATVK_HIERARCHY_BINDING_RECORDS 3
#define QUATVK_HIERARCHY_BINDING_IN 4        // local transforms (local-to-model) or model rows (skin)
#define QUATVK_HIERARCHY_BINDING_ROOTS 5     // one Mat3x4 per instance (local-to-model, optional)
#define QUATVK_HIERARCHY_BINDING_OUT 6
#define QUATVK_HIERARCHY_BINDINGS 7u
#define QUATVK_HIERARCHY_PUSH_FIELDS \
    uint instance_count;             \
    uint groups_x;                   \
    uint flags;                      \
    uint unused;
#define QUATVK_HIERARCHY_FLAG_ROOTS 1u

// ---- Morph weights (anim_weights.comp, src/anim/weights_job.cpp) --------------------------------
// One invocation per instance (the stage shaders' grid): its skeleton's slots, each from its
// clip's weight track of the slot's joint, or the slot's defaults. Records: anim_build.hpp
// GpuAnimationSet::Arrays::morph.
#define QUATVK_WEIGHTS_BINDING_RECORDS 0    // uvec4 morph records
#define QUATVK_WEIGHTS_BINDING_VALUES 1     // float: defaults, key times and weights
#define QUATVK_WEIGHTS_BINDING_INSTANCES 2  // per instance: (skeleton, clip, bits of the clip time, first weight)
#define QUATVK_WEIGHTS_BINDING_OUT 3        // float weights
#define QUATVK_WEIGHTS_BINDINGS 4u
#define QUATVK_WEIGHTS_TARGET_MASK 0xffffu  // a weight-track record's .y: K | interpolation << 16
#define QUATVK_WEIGHTS_INTERPOLATION_SHIFT 16
#define QUATVK_WEIGHTS_PUSH_FIELDS \
    uint instance_count;           \
    uint groups_x;                 \
    uint skeleton_count;           \
    uint unused;

// ---- Skin cache (anim_jobs.hpp SkinMeshJob, anim_skin_mesh.comp) ------------------------------
// One invocation per vertex per instance: x the vertex (rows of at most 65535 workgroups, then
// more dispatches), y the instance within the dispatch. Vertices are anim::SkinnedVertex (three
// vec4: position, normal, tangent), in the base, the deltas and the output alike.
#define QUATVK_SKIN_LOCAL_SIZE 64u
#define QUATVK_SKIN_BINDING_BASE 0            // per vertex: the mesh's own attributes
#define QUATVK_SKIN_BINDING_INFLUENCES 1      // per vertex: JOINTS_0, WEIGHTS_0 bits (, JOINTS_1, WEIGHTS_1)
#define QUATVK_SKIN_BINDING_DELTAS 2          // target-major: target k's delta of vertex v at k · vertices + v
#define QUATVK_SKIN_BINDING_WEIGHTS 3         // morph weights (floats)
#define QUATVK_SKIN_BINDING_WEIGHT_OFFSETS 4  // per instance of the job: its first weight in WEIGHTS
#define QUATVK_SKIN_BINDING_RECORDS 5         // the skinning ModelPoses' instance records (first joint: .w)
#define QUATVK_SKIN_BINDING_MATRICES 6        // the skinning matrices (three vec4 rows per joint)
#define QUATVK_SKIN_BINDING_OUT 7             // instance k of the job's vertex v at k · vertices + v
#define QUATVK_SKIN_BINDING_COUNTERS 8        // uint: vertices that fell back from DQS to LBS
#define QUATVK_SKIN_BINDINGS 9u
#define QUATVK_SKIN_SPEC_METHOD 0      // the order of anim::SkinningMethod: 0 LBS, 1 DQS
#define QUATVK_SKIN_SPEC_INFLUENCES 1  // 0 (morph only), 4 or 8
#define QUATVK_SKIN_SPECS 2
#define QUATVK_SKIN_METHOD_LBS 0u
#define QUATVK_SKIN_METHOD_DQS 1u
// A skinning matrix is rigid (DQS) when every element of R·Rᵀ − I is within this and det R > 0.
#define QUATVK_SKIN_RIGID_TOLERANCE 1e-4
// vertex_base, instance_base: this dispatch's first vertex and first instance (of the job's);
// first_record: the job's first instance in RECORDS.
#define QUATVK_SKIN_PUSH_FIELDS \
    uint vertex_count;          \
    uint vertex_base;           \
    uint instance_base;         \
    uint first_record;          \
    uint targets;               \
    uint unused0;               \
    uint unused1;               \
    uint unused2;

#ifdef __cplusplus
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>

namespace quatvk::shader {
using uint = std::uint32_t;
using vec4 = glm::vec4;
// The push blocks as the shaders declare them (std430: a vec4 at a 16-byte offset).
struct BatchPush {
    QUATVK_BATCH_PUSH_FIELDS
};
static_assert(sizeof(BatchPush) == 32 && offsetof(BatchPush, flags) == 8 && offsetof(BatchPush, param) == 16);
struct AnimPush {
    QUATVK_ANIM_PUSH_FIELDS
};
static_assert(sizeof(AnimPush) == 32 && offsetof(AnimPush, flags) == 12 && offsetof(AnimPush, stride) == 24);
struct BlendPush {
    QUATVK_BLEND_PUSH_FIELDS
};
static_assert(sizeof(BlendPush) == 96 && offsetof(BlendPush, threshold) == 20 && offsetof(BlendPush, layer_first) == 32);
struct HierarchyPush {
    QUATVK_HIERARCHY_PUSH_FIELDS
};
static_assert(sizeof(HierarchyPush) == 16);
struct WeightsPush {
    QUATVK_WEIGHTS_PUSH_FIELDS
};
static_assert(sizeof(WeightsPush) == 16);
struct SkinPush {
    QUATVK_SKIN_PUSH_FIELDS
};
static_assert(sizeof(SkinPush) == 32 && offsetof(SkinPush, targets) == 16);
}  // namespace quatvk::shader
#endif

#endif  // QUATVK_SHARED_H
