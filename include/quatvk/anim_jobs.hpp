// Animation as stages on the GPU: sample → blend → local-to-model → skin, each a job with its
// inputs and caller-visible outputs, recorded one after another into one submission (a Frame),
// as ozz-animation's SamplingJob, BlendingJob and LocalToModelJob are run one after another.
//
//   anim::AnimationEngine engine;  engine.upload(set);
//   // once: buffers for a layout of instances (their skeletons), reused every frame
//   anim::LocalPoses sampled = engine.make_local_poses(layers_layout);   // K × N instances
//   anim::LocalPoses blended = engine.make_local_poses(layout);          // N instances
//   anim::ModelPoses model = engine.make_model_poses(layout), skin = engine.make_model_poses(layout);
//   anim::Frame frame(engine);
//   // per frame:
//   frame.begin();
//   frame.add(anim::SampleJob{layer_instances, &sampled});
//   frame.add(anim::BlendJob{{layers}, {additive}, &blended});
//   frame.add(anim::LocalToModelJob{&blended, roots, &model});
//   frame.add(anim::SkinJob{&model, &skin});
//   frame.run();                                  // one submission; outputs readable on the host
//   skin.matrices()[skin.first_joint()[i] + j]    // or as VkBuffers (quatvk/vulkan.hpp)
//
// Each job's validate() returns a JobResult (no exception: the per-frame path need not throw);
// Frame::add validates and returns the same result, recording nothing when it fails. Between
// two jobs of a frame, the barrier that makes the first one's writes visible is recorded. A job
// may read what an earlier job of the same frame wrote, or what the caller wrote into a pose's
// host view before run() (for instance IK edits of `blended` between frames, or a caller-made
// pose as a blend layer).
//
// AnimationEngine::sample() is the one-call convenience: a PoseJob in a private frame (the fused
// sampler), whose results the stages reproduce bit for bit (tests/anim/test_jobs.cpp).
// Frames in flight: N Frames over one engine, each with its own pose buffers; each is finished
// by run(), submit() + wait()/ready(), or recorded into the caller's command buffer
// (vulkan::begin_frame / end_frame), and its begin() waits only for its own last submission.
// Threading: a Frame and the pose buffers it records into belong to their AnimationEngine; one
// thread at a time records a given Frame, and its engine is not changed (upload, use) meanwhile.
// Jobs are plain structs.

#pragma once

#include <quatvk/anim_engine.hpp>
#include <quatvk/job.hpp>
#include <quatvk/mesh.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace quatvk::vulkan {
struct GpuInstances;  // quatvk/vulkan.hpp
struct BufferRange;
}

namespace quatvk::anim {

using quatvk::JobResult;  // quatvk/job.hpp

namespace detail {
struct PoseBuffer;  // src/anim/engine_impl.hpp
struct MeshBuffers;  // src/anim/skin_impl.hpp
struct VertexBuffer;
}

// One local transform (anim::Transform) per joint of each instance of a layout: the instances'
// skeletons fix the joint counts; instance i starts at first_joint()[i]. Made by an engine, tied
// to its upload (a new upload invalidates it); movable, not copyable.
class LocalPoses {
public:
    LocalPoses();
    ~LocalPoses();
    LocalPoses(LocalPoses&&) noexcept;
    LocalPoses& operator=(LocalPoses&&) noexcept;

    std::size_t instances() const;
    std::size_t joints() const;
    std::span<const std::uint32_t> first_joint() const;
    std::span<const std::uint32_t> skeletons() const;  // the layout: skeleton of each instance
    // Host view: the results of the last Frame::run() that wrote it; what the caller writes here
    // before run() is what the frame's jobs read (uploaded first on a discrete GPU).
    std::span<Transform> transforms();
    std::span<const Transform> transforms() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::PoseBuffer> buffer_;
};

// One 3×4 matrix per joint of each instance of a layout (model or skinning matrices).
class ModelPoses {
public:
    ModelPoses();
    ~ModelPoses();
    ModelPoses(ModelPoses&&) noexcept;
    ModelPoses& operator=(ModelPoses&&) noexcept;

    std::size_t instances() const;
    std::size_t joints() const;
    std::span<const std::uint32_t> first_joint() const;
    std::span<const std::uint32_t> skeletons() const;
    std::span<Mat3x4> matrices();
    std::span<const Mat3x4> matrices() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::PoseBuffer> buffer_;
};

// Morph-target weights of each instance of a layout (AnimationEngine::make_morph_weights): its
// skeleton's Skeleton::weight_count() floats from first_weight()[i], slot after slot as the
// skeleton lists its morph slots; the defaults until a sample or pose job writes them. Tied to
// the engine's upload, movable, not copyable.
class MorphWeights {
public:
    MorphWeights();
    ~MorphWeights();
    MorphWeights(MorphWeights&&) noexcept;
    MorphWeights& operator=(MorphWeights&&) noexcept;

    std::size_t instances() const;
    std::size_t size() const;  // weights of every instance
    std::span<const std::uint32_t> first_weight() const;
    std::span<const std::uint32_t> skeletons() const;
    // Index of the first weight of `joint`'s slot for instance i (a mesh's node_joint). Throws
    // InvalidInput for an instance out of range or a joint without a slot in its skeleton.
    std::size_t offset_of(std::size_t instance, int joint) const;
    // Host view: the results of the last Frame::run() that wrote it (as LocalPoses).
    std::span<float> values();
    std::span<const float> values() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::PoseBuffer> buffer_;
};

// sample: the instances' clips at their times (clamped or wrapped as sample() does) → local
// transforms. instances[i].skeleton must be output's layout skeleton i. GPU-driven input as the
// pose job's (below): with `gpu_instances` instead of `instances`, into a slot layout of at least
// its capacity (AnimationEngine::make_local_slots).
// With `weights` (a layout of the same skeletons), also each instance's morph weights: its clip's
// weight tracks, the slots' defaults where none drives them (one more dispatch; host instances only).
struct SampleJob {
    std::span<const Instance> instances = {};
    LocalPoses* output = nullptr;
    const vulkan::GpuInstances* gpu_instances = nullptr;
    MorphWeights* weights = nullptr;
    JobResult validate() const;
};

// pose: the fused path of AnimationEngine::sample() as a job — sampling, the hierarchy and
// skinning in one dispatch per instance, the same bits — into `model` (model matrices) and, where
// given, `skinning` (model · inverse bind, written for instances whose skeleton has inverse bind
// matrices; the others' are left as they were). instances[i].skeleton must be the layout's
// skeleton i; skinning has model's layout.
//
// GPU-driven input: with `gpu_instances` (quatvk/vulkan.hpp: the caller's VkBuffer ranges of
// instance records and their count) instead of `instances`, the GPU reads the list and its count
// (no host read-back); model and skinning are then slot layouts of at least its capacity
// (AnimationEngine::make_model_slots). vulkan.hpp states the record layout and what a bad record
// gets.
// `weights`: the morph weights, as SampleJob's.
struct PoseJob {
    std::span<const Instance> instances = {};
    ModelPoses* model = nullptr;
    ModelPoses* skinning = nullptr;
    const vulkan::GpuInstances* gpu_instances = nullptr;
    MorphWeights* weights = nullptr;
    JobResult validate() const;
};

// One layer of a blend: instances [first_instance, first_instance + N) of `pose` (N = the
// output's instances, same skeletons), a weight per output instance, and optionally a weight per
// output joint (a mask: 0 leaves the joint to the other layers), both ≥ 0 and finite.
struct BlendLayer {
    const LocalPoses* pose = nullptr;
    std::size_t first_instance = 0;
    std::span<const float> weights;        // one per output instance
    std::span<const float> joint_weights;  // empty, or one per output joint (output.joints())
};

// blend: normalized-weight blending of the layers (rotations: weighted nlerp of sign-aligned
// quaternions; translations and scales: weighted means), the rest pose filling up to `threshold`
// of total weight (ozz's fallback: weights summing to ~0 give the rest pose), then the additive
// layers on top: rotation ← nlerp(identity, q, w) ⊗ rotation, translation += w·t,
// scale ∘= lerp(1, s, w). At most QUATVK_MAX_BLEND_LAYERS (8) layers of each kind; all normal
// layers read one LocalPoses, all additive layers one LocalPoses (sub-ranges by first_instance),
// and neither may be the output.
struct BlendJob {
    std::vector<BlendLayer> layers;
    std::vector<BlendLayer> additive;
    LocalPoses* output = nullptr;
    float threshold = 0.1f;
    JobResult validate() const;
};

// local-to-model: model[j] = model[parent[j]] · [R·S | T](local[j]); a root's parent is
// roots[i] where roots is given (one per instance), else the identity.
struct LocalToModelJob {
    const LocalPoses* input = nullptr;
    std::span<const Mat3x4> roots;
    ModelPoses* output = nullptr;
    JobResult validate() const;
};

// skin: output[j] = input[j] · inverse bind[j] of the instance's skeleton (input[j] where it has
// no inverse binds).
struct SkinJob {
    const ModelPoses* input = nullptr;
    ModelPoses* output = nullptr;
    JobResult validate() const;
};

// A mesh resident on the engine's device for the skin cache (AnimationEngine::upload_mesh):
// vertices, influences and morph deltas, uploaded once, read by any number of SkinMeshJobs and
// frames. Movable, not copyable.
class ResidentMesh {
public:
    ResidentMesh();
    ~ResidentMesh();
    ResidentMesh(ResidentMesh&&) noexcept;
    ResidentMesh& operator=(ResidentMesh&&) noexcept;

    const std::string& name() const;
    std::size_t vertex_count() const;
    std::size_t targets() const;      // morph targets
    std::size_t influences() const;   // 0 (not skinned), 4 or 8
    bool skinned() const;
    std::span<const float> default_weights() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::MeshBuffers> buffer_;
};

// The skin cache's output (AnimationEngine::make_skinned_vertices): SkinnedVertex records, a
// storage buffer and a vertex buffer (quatvk/vulkan.hpp buffer()). Movable, not copyable.
class SkinnedVertices {
public:
    SkinnedVertices();
    ~SkinnedVertices();
    SkinnedVertices(SkinnedVertices&&) noexcept;
    SkinnedVertices& operator=(SkinnedVertices&&) noexcept;

    std::size_t size() const;  // vertices
    // Host view: what the last Frame::run() (or wait()) that wrote it left.
    std::span<SkinnedVertex> vertices();
    std::span<const SkinnedVertex> vertices() const;
    // DQS: vertices skinned by LBS instead because an influence was not rigid (mesh.hpp), summed
    // over the jobs of the last frame that wrote this output (read after run() or wait()).
    std::size_t rigid_fallbacks() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::VertexBuffer> buffer_;
};

// skin mesh (the skin cache): instances [first_instance, first_instance + instances) of
// `skinning`'s layout (its skinning matrices: PoseJob's or SkinJob's output) skin `mesh`, morphed
// first, by `method` (quatvk/mesh.hpp states the formulas; skin_cpu is the reference). Instance
// k of the job (0 ≤ k < instances) writes its vertex v at k × mesh.vertex_count() + v of the
// output. An unskinned mesh is only morphed (skinning null, `instances` copies).
// Morph weights: `weights`, targets × instances floats (instance-major); or `sampled_weights`,
// a sample or pose job's MorphWeights over the same instances (its instance first_instance + k,
// the slot of the mesh's node_joint: read on the GPU, written earlier in the frame or by the
// caller); or neither: the mesh's default weights for every instance.
// Output: `output` (quatvk's), or `caller_output`, a range of the caller's VkBuffer with storage
// usage and an offset a multiple of minStorageBufferOffsetAlignment; with it the rigid
// fallbacks are not counted. At most one storage binding (maxStorageBufferRange) of output.
struct SkinMeshJob {
    const ResidentMesh* mesh = nullptr;
    const ModelPoses* skinning = nullptr;
    std::size_t first_instance = 0, instances = 1;
    std::span<const float> weights = {};
    SkinningMethod method = SkinningMethod::lbs;
    SkinnedVertices* output = nullptr;
    const vulkan::BufferRange* caller_output = nullptr;
    const MorphWeights* sampled_weights = nullptr;
    JobResult validate() const;
};

// The CPU reference of BlendJob on host data: the layers' and the output's transforms as spans
// laid out like their LocalPoses (first_joint per instance), rest poses from the set's skeletons.
// Same formulas as the shader (shaders/anim_blend.comp), on the CPU library.
struct BlendLayerCpu {
    std::span<const Transform> pose;             // the layer's instances' transforms
    std::span<const std::uint32_t> first_joint;  // where instance i of the layer starts in `pose`
    std::span<const float> weights;
    std::span<const float> joint_weights;
};
void blend_cpu(const AnimationSet& set, std::span<const std::uint32_t> skeletons,
               std::span<const std::uint32_t> first_joint, std::span<const BlendLayerCpu> layers,
               std::span<const BlendLayerCpu> additive, float threshold, std::span<Transform> output);

// The jobs of one submission, recorded in the order added. Reusable: begin() starts the next
// frame (waiting for the previous one), so nothing is allocated per frame once the jobs' small
// buffers (weights, masks, roots) are big enough.
class Frame {
public:
    explicit Frame(AnimationEngine& engine);
    ~Frame();
    Frame(const Frame&) = delete;
    Frame& operator=(const Frame&) = delete;

    void begin();
    JobResult add(const SampleJob& job);
    JobResult add(const PoseJob& job);
    JobResult add(const BlendJob& job);
    JobResult add(const LocalToModelJob& job);
    JobResult add(const SkinJob& job);
    JobResult add(const SkinMeshJob& job);
    // Three ways to finish a frame (Kompute's eval / evalAsync + evalAwait / record):
    void run();     // submits and waits; every output's host view is then current
    void submit();  // submits and returns at once (with semaphores: vulkan::submit_frame)
    void wait();    // after submit(): waits for it; the host views are then current
    bool ready();   // after submit(): whether it has finished (then as wait()), without waiting
    // or vulkan::begin_frame / end_frame: recorded into the caller's command buffer.
    // Frames in flight are several Frames (each with its own pose buffers) over one engine or
    // resident set; begin() of a frame still in flight waits for it first.
    double device_seconds() const;  // of the last run or wait (timestamps; 0 where the queue has none)

    struct Impl;

private:
    friend struct ::quatvk::detail::ImplAccess;
    std::unique_ptr<Impl> impl_;
};

}  // namespace quatvk::anim
