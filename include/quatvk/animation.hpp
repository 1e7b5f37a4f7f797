// quatvk skeletal animation: skeletons, clips, and sampling many instances at once.
//
// The data model follows glTF 2.0 animation semantics:
//  - a Skeleton is a parent-index array in parent-before-child order (several roots allowed),
//    with a rest pose and optional inverse bind matrices;
//  - a Clip holds tracks (one joint × one path: rotation, translation or scale), each with its
//    own strictly increasing key times and an interpolation (STEP, LINEAR, CUBICSPLINE), and
//    weight tracks (glTF `weights` channels: K morph-target weights a key, for one joint's slot);
//  - sampling a clip at time t holds the first/last key outside a track's key range; a joint
//    without a track keeps its rest value; LINEAR rotations are shortest-path slerps;
//    CUBICSPLINE is glTF's Hermite with tangents scaled by the key interval, rotations
//    normalized after.
// Clips are validated and flattened once (Clip::build); sampling never re-checks them.
// Procedural skeletons and clips: quatvk/generator.hpp. The GPU sampler: quatvk/anim_engine.hpp.
// Threading: sample_cpu, clip_time and Clip::build are pure: any thread, at the same time.

#pragma once

#include <quatvk/rotation.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace quatvk::anim {

enum class Interpolation { step, linear, cubic_spline };
enum class TrackPath { rotation, translation, scale };
// What happens to an instance's time outside the clip's range [start_time, end_time].
enum class WrapMode { clamp, loop };

std::string_view interpolation_name(Interpolation i);  // "STEP", "LINEAR", "CUBICSPLINE"
std::string_view path_name(TrackPath p);               // "rotation", "translation", "scale"

// A local transform: T · R · S. Its memory is the GPU's layout of a local transform (three vec4:
// rotation x,y,z,w; translation, 0; scale, 0), so the GPU sampler's local outputs are Transforms.
struct Transform {
    Transform() = default;
    explicit Transform(const glm::quat& r, const glm::vec3& t = glm::vec3(0.0f), const glm::vec3& s = glm::vec3(1.0f))
        : rotation(r), translation(t), scale(s) {}
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm's constructor order is (w, x, y, z)
    glm::vec3 translation{0.0f};
    float translation_w = 0;  // padding (the GPU writes 0)
    glm::vec3 scale{1.0f};
    float scale_w = 0;  // padding (the GPU writes 0)
};
static_assert(sizeof(Transform) == 48 && offsetof(Transform, translation) == 16 && offsetof(Transform, scale) == 32);

// The 3×4 affine matrix [R·S | T] of rotation.hpp: rows[r][c] = m_rc (the CSV's m00…m23).
using quatvk::Mat3x4;
Mat3x4 to_mat3x4(const Transform& t);
Mat3x4 to_mat3x4(const glm::mat4& m);  // drops the last row
Mat3x4 multiply(const Mat3x4& a, const Mat3x4& b);  // a·b as 4×4 affine matrices

struct Skeleton {
    std::vector<std::string> joint_names;  // may be empty, else one per joint
    std::vector<int> parents;              // −1 for a root; parents[j] < j
    std::vector<Transform> rest_pose;      // one per joint
    std::vector<glm::mat4> inverse_bind;   // empty, or one per joint
    // Morph-target weights: one slot per joint (node) whose mesh has K morph targets, with K
    // default weights (node.weights, else mesh.weights, else 0) used where no weight track of the
    // clip drives it. An instance's weights are the slots' in this order (weight_offset).
    struct MorphSlot {
        int joint = 0;
        std::vector<float> defaults;
    };
    std::vector<MorphSlot> morph_slots;

    std::size_t weight_count() const;  // Σ K over the slots: weights per instance
    // Index of joint's first weight in an instance's weights; −1 when the joint has no slot.
    std::ptrdiff_t weight_offset(int joint) const;

    std::size_t joint_count() const { return parents.size(); }
    int depth() const;  // nodes on the longest root-to-leaf path (a lone root: 1)
    // Throws InvalidInput naming the joint: parent out of order, counts that differ, NaN, a
    // morph slot of a joint out of range, twice, without weights, or with non-finite defaults.
    void validate() const;
};

struct Track {
    int joint = 0;
    TrackPath path = TrackPath::rotation;
    Interpolation interpolation = Interpolation::linear;
    std::vector<float> times;  // strictly increasing, finite
    // Components per element: 4 for rotation (x,y,z,w), 3 for translation and scale.
    // LINEAR/STEP: one element per key. CUBICSPLINE: three per key, as glTF stores them:
    // in-tangent, value, out-tangent.
    std::vector<float> values;
    int source_channel = -1;  // index of the glTF channel it came from, −1 if none
};

// Morph-target weights of one joint's slot (Skeleton::MorphSlot): `targets` weights a key, stored
// key-major (the K weights of key k consecutive; CUBICSPLINE: in-tangents, values, out-tangents,
// K each, per key, as glTF stores them). Sampled like a translation component: held outside the
// key range, LINEAR lerped, not clamped to [0, 1].
struct WeightTrack {
    int joint = 0;
    std::uint32_t targets = 0;  // K
    Interpolation interpolation = Interpolation::linear;
    std::vector<float> times;
    std::vector<float> values;
    int source_channel = -1;
};

struct Clip {
    std::string name;
    std::vector<Track> tracks;
    std::vector<WeightTrack> weight_tracks;
    float start_time = 0;  // first key time over all tracks (weight tracks included)
    float end_time = 0;    // last key time over all tracks

    float duration() const { return end_time - start_time; }
    // Validates (key times strictly increasing and finite, values finite, counts that match the
    // interpolation, joint indices < joint_count, no zero rotation key; weight tracks: K ≥ 1, one
    // per joint) and normalizes rotation keys. Throws InvalidInput naming the clip, track and key
    // that fail.
    static Clip build(std::string name, std::vector<Track> tracks, std::size_t joint_count,
                      std::vector<WeightTrack> weight_tracks = {});
};

// One animated character: which clip on which skeleton, at what time.
struct Instance {
    std::uint32_t skeleton = 0;
    std::uint32_t clip = 0;
    float time = 0;
    WrapMode wrap = WrapMode::clamp;
};

// Everything sampling may read: skeletons and clips, indexed by Instance::skeleton / ::clip.
struct AnimationSet {
    std::vector<Skeleton> skeletons;
    std::vector<Clip> clips;
};

// Sampling output for a batch of instances; joints of instance i are at
// [first_joint[i], first_joint[i] + joint count of its skeleton).
struct PoseBatch {
    std::vector<std::uint32_t> first_joint;
    std::vector<Transform> local;   // sampled local transforms
    std::vector<Mat3x4> model;      // model[j] = model[parent[j]] · local[j]
    std::vector<Mat3x4> skinning;   // model[j] · inverse_bind[j] (identity bind when absent)
    // Morph weights: instance i's Skeleton::weight_count() weights from first_weight[i].
    std::vector<std::uint32_t> first_weight;
    std::vector<float> weights;
};

// Time actually sampled for an instance: clamped to, or wrapped into, the clip's range.
// loop: start + fmod(time − start, duration), made non-negative (a zero-length clip: start).
// Throws InvalidInput for a NaN time, and for an infinite time with WrapMode::loop.
float clip_time(const Clip& clip, float time, WrapMode wrap);
float clip_time(float start_time, float end_time, float time, WrapMode wrap);  // the same on a range

// The CPU reference: the same semantics as the GPU sampler (quatvk/anim_engine.hpp), on GLM,
// float. LINEAR rotations: the path by the sign of the dot product, then glm::slerp (within
// 3.5e-7 rad of a float64 slerp), normalized. Skeletons are validated (Skeleton::validate).
// An empty batch gives an empty pose. Throws InvalidInput for an instance whose skeleton or clip
// index is out of range, a NaN time, or a clip that animates a joint the instance's skeleton does not have.
// Weights: each slot's defaults, replaced by the clip's weight track of the slot's joint (one whose
// joint has no slot in the skeleton is not sampled); a track whose K differs from the slot's is
// refused, named.
PoseBatch sample_cpu(const AnimationSet& set, std::span<const Instance> instances);

}  // namespace quatvk::anim
