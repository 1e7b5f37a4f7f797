// quatvk::anim::build: an AnimationSet (editable authoring data) turned once into the immutable,
// GPU-ready GpuAnimationSet that AnimationEngine::upload copies as it is, as ozz-animation's
// offline builder turns a RawAnimation into a runtime Animation. Pure CPU: no device needed.
//
//   GpuAnimationSet built = anim::build(set);     // validation, level order, packing, grid layout,
//                                                 // slerp series length, pipeline features
//   anim::save(built, "crowd.qvk");               // at asset time (quatvk build FILE.gltf -o …)
//   GpuAnimationSet loaded = anim::load("crowd.qvk");   // at run time: no validation or packing
//   engine.upload(loaded);
//
// The set's arrays are the bytes the shaders read (layouts: shaders/anim_sample.glsl,
// shaders/shared.h), private to the library; the per-skeleton and per-clip summaries are what
// sample() checks instances against.
// Threading: build, save and load are pure functions of their arguments (no shared state): any
// thread may call them at the same time; a GpuAnimationSet is a value.

#pragma once

#include <quatvk/animation.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace quatvk::anim {

// One joint as the shaders read it: rest rotation (normalized), rest translation (.w = the parent
// index as a float), rest scale, (parent or −1, depth level, 0, 0).
struct GpuJoint {
    glm::vec4 rotation;
    glm::vec4 translation;
    glm::vec4 scale;
    glm::ivec4 info;
};

// What the set's data needs of the shaders: code a set does not need is compiled out.
struct PipelineFeatures {
    bool has_bind = false;     // some skeleton has inverse bind matrices
    bool has_step = false;     // some track is STEP
    bool has_cubic = false;    // some track is CUBICSPLINE
    bool has_search = false;   // some track has key times at no constant rate
    bool has_scale = false;    // some track animates scale
    bool scale_used = false;   // some track animates scale, or some rest scale is not (1, 1, 1)
    std::uint32_t slerp_terms = 8;  // terms of the slerp series the LINEAR rotation keys need (1–8)
    bool has_quantized = false;        // some track has quantized keys (BuildOptions)
    bool quantized_rotations = false;  // grid clips' rotation keys are quantized (all or none)
    bool quantized_vectors = false;    // grid clips' translation and scale keys are quantized
    bool has_compact = false;          // some clip is compact
    bool has_float_grid = false;       // some grid clip is not compact
    auto operator<=>(const PipelineFeatures&) const = default;
};

// How build() stores key values: named formats, as ACL names its policies. Bytes per key in the
// comments; the encoding is in shaders/shared.h ("Quantized keys"), decoded once per key on the GPU.
enum class RotationFormat {
    float32,            // x, y, z, w floats: 16 bytes per key
    smallest_three_48,  // largest component dropped, three of 15 bits: 6 bytes per key, within
                        // 1.5e-4 rad of the float key (derived in src/anim/quantize.hpp)
};
enum class VectorFormat {  // translations and scales
    float32,   // x, y, z floats: 16 bytes per key (a vec4)
    range_16,  // 16 bits per component over the track's own range: 6 bytes per key and 24 per
               // track (its min and extent), within extent / 131070 per component
};
// Tracks that keep float keys whatever the format: CUBICSPLINE (tangents are neither unit
// quaternions nor inside the keys' range), LINEAR rotations with adjacent keys within
// kHalfTurnDot of 180° apart (quantization could flip the way round), translations and scales
// whose range overflows a float. A grid clip with such a track in a quantized set is sampled by
// the general path (PipelineFeatures::quantized_* hold for every grid clip).
// Compact clips (anim_build.hpp's third format, the way ACL stores a clip): every clip uniformly
// sampled (a clip that is not — non-uniform key times, STEP, CUBICSPLINE, tracks on different
// times — is resampled at `rate`: n = round(duration · rate) + 1 samples, first and last on the
// clip's ends), tracks equal to the rest pose stripped, constant ones kept as one value, the
// others quantized per segment of 16 samples over their own range, with a bit count per
// component picked by the error it causes in object space through the hierarchy (ACL's virtual
// vertices, quatvk/compare.hpp). Format: shaders/shared.h ("Compact clips").
// Each clip is measured after encoding against its original curve, at every sample and halfway
// between them, on the first skeleton that can play it; a clip over `error` there (a resampled
// STEP track, a curve the rate cannot follow) keeps its float keys, and BuildReport says why.
// Errors and distances are in the asset's units (meters for glTF).
struct CompressOptions {
    bool enabled = false;
    double error = 1e-4;  // max virtual-vertex error: 0.01 cm in meters (ACL's default precision)
    double shell = 0.03;  // virtual-vertex distance from each joint: 3 cm (ACL's default)
    double rate = 30;     // Hz: the resampling rate of clips not uniformly sampled
    auto operator<=>(const CompressOptions&) const = default;
};
struct BuildOptions {
    RotationFormat rotations = RotationFormat::float32;
    VectorFormat translations_scales = VectorFormat::float32;
    CompressOptions compress;
    auto operator<=>(const BuildOptions&) const = default;
};

// What build() did with each clip where compression was asked for.
struct ClipBuildReport {
    bool compact = false;        // stored compact (else float keys; `note` says why)
    std::uint32_t samples = 0;   // compact: samples at `rate`
    double rate = 0;             // samples per second (the clip's own where it was uniform)
    bool resampled = false;      // the clip was not uniformly sampled
    std::uint32_t joints = 0;    // of the skeleton measured on
    std::size_t bytes = 0;       // everything the clip adds to the set: records, keys, ranges
    std::uint32_t default_tracks = 0, constant_tracks = 0, animated_tracks = 0;
    double max_error = 0, p99_error = 0;  // virtual-vertex error against the original curve
    std::string note;
};
struct BuildReport {
    std::vector<ClipBuildReport> clips;
};
inline constexpr double kHalfTurnDot = 1e-3;  // |dot| of adjacent LINEAR rotation keys below which they stay float

namespace detail {
struct GpuSetAccess;  // the library's own access to the arrays (src/anim/set_access.hpp)
}

// A built set: a value, immutable once built or loaded. Its packed, shader-layout arrays are
// private to the library (the builder, load/save and ResidentSet read them), as ozz-animation's
// runtime Animation keeps its data private with the builder as a friend: what a user reads are
// the counts, the summaries sampling checks instances against, and the bytes.
class GpuAnimationSet {
public:
    struct SkeletonSummary {
        std::uint32_t joints = 0;
        bool has_bind = false;
        std::uint32_t weights = 0;  // morph weights per instance (Skeleton::weight_count)
        auto operator<=>(const SkeletonSummary&) const = default;
    };
    struct ClipSummary {
        float start = 0, end = 0;      // the clip's time range (clip_time clamps/wraps into it)
        std::uint32_t min_joints = 0;  // largest animated joint + 1: smaller skeletons are refused
        bool grid = false;             // every track LINEAR on one key-time array: the grid shader
        bool compact = false;          // compact keys (CompressOptions); always grid
        auto operator<=>(const ClipSummary&) const = default;
    };
    std::size_t skeleton_count() const { return a_.skeleton_summaries.size(); }
    std::size_t clip_count() const { return a_.clip_summaries.size(); }
    std::size_t joint_count() const { return a_.joints.size(); }  // of every skeleton
    std::span<const SkeletonSummary> skeletons() const { return a_.skeleton_summaries; }
    std::span<const ClipSummary> clips() const { return a_.clip_summaries; }
    std::uint32_t skeleton_depth(std::size_t skeleton) const;  // levels below the root; throws InvalidInput
    // Whether the clip animates `path` of joint `joint` (false past the joints it animates);
    // throws InvalidInput for a clip out of range.
    bool animates(std::size_t clip, std::uint32_t joint, TrackPath path) const;
    const PipelineFeatures& features() const { return a_.features; }
    std::size_t bytes() const;      // of every array: what a ResidentSet uploads
    std::size_t key_bytes() const;  // of the key values and quantized keys among them
    std::size_t clip_bytes(std::size_t clip) const;  // what one clip adds: records, keys, ranges

    bool operator==(const GpuAnimationSet&) const;

private:
    friend struct detail::GpuSetAccess;
    // Resident buffers, in binding order (shared.h QUATVK_ANIM_BINDING_*), and the summaries.
    struct Arrays {
        std::vector<glm::uvec4> skeletons;    // two per skeleton
        std::vector<GpuJoint> joints;         // every skeleton's joints, skeleton after skeleton
        std::vector<glm::vec4> binds;         // inverse bind matrices, three rows per joint
        std::vector<std::uint32_t> levels;    // per skeleton: level starts, then joints by level
        std::vector<glm::uvec4> clips;        // two per clip
        std::vector<glm::uvec4> tracks;       // three descriptors per animated joint of each clip
        std::vector<float> times;             // key times
        std::vector<glm::vec4> values;        // key values (and dense grid blocks)
        std::vector<glm::uvec4> grid_joints;  // grid clips: one record per joint of every skeleton
        std::vector<std::uint32_t> packed;    // quantized keys (48 bits each) and their tracks' ranges
        // Morph weights (shaders/anim_weights.comp), empty when no skeleton has morph slots: a
        // record per skeleton (first slot record, slots, weights per instance, 0), per clip (first
        // weight-track record, tracks, 0, 0), then the slots (joint, K, first default in
        // morph_values, first weight in an instance's weights) and the weight tracks (joint,
        // K | interpolation << 16, keys, first key time in morph_values; the values follow the times).
        std::vector<glm::uvec4> morph;
        std::vector<float> morph_values;
        std::vector<SkeletonSummary> skeleton_summaries;
        std::vector<ClipSummary> clip_summaries;
        std::vector<std::uint32_t> level_width;  // per depth level: the widest over the skeletons
        PipelineFeatures features;
    } a_;
};

// Validates every skeleton (Skeleton::validate) and every clip (as Clip::build, against the
// largest skeleton: rotation keys normalized, zero or non-finite keys refused) and packs them,
// keys in the formats of `options`. Throws InvalidInput naming the skeleton, clip, track or key.
// With options.compress.enabled, `report` (may be null) receives what became of each clip.
// Throws InvalidInput for a compression error bound or shell distance that is not finite and
// > 0, or a rate that is not finite and in (0, 10000].
GpuAnimationSet build(const AnimationSet& set, const BuildOptions& options = {}, BuildReport* report = nullptr);

// The CPU reference of a built set: the skeletons and clips it holds as an AnimationSet that
// sample_cpu() samples as the GPU samples the set. Float and quantized keys come back as the
// shaders read them (decoded); a compact clip as LINEAR tracks on its samples, decoded as the
// shaders decode them. Joint and clip names are not kept in a built set (empty), nor are
// source channels. Throws InvalidInput for a set whose arrays do not fit together.
AnimationSet decode(const GpuAnimationSet& set);

// The built set as one binary file: a header (magic "QVKANIM", format version, payload size,
// FNV-1a 64-bit checksum of the payload), then every array with its length. Written and read in
// little-endian byte order. save throws Error when the file cannot be written; load throws
// InvalidInput "<file>: …" for a missing file, another format or version, a truncated or corrupt
// file, or arrays that do not fit together.
inline constexpr std::uint32_t gpu_animation_format_version = 4;  // 2: quantized keys; 3: morph weights; 4: compact clips
void save(const GpuAnimationSet& set, const std::filesystem::path& file);
GpuAnimationSet load(const std::filesystem::path& file);
// True when the file starts with the magic of save() (how the CLI tells .qvk from glTF).
bool is_gpu_animation_file(const std::filesystem::path& file);

}  // namespace quatvk::anim
