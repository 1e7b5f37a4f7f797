// quatvk::anim::AnimationEngine: the device, the resident set it samples and the pipelines, for
// the jobs of anim_jobs.hpp — and sample(), the one-call convenience: key lookup, interpolation
// and the hierarchy of a batch of instances with the same semantics as sample_cpu()
// (quatvk/animation.hpp), within the tolerances below.
//
//   AnimationEngine gpu;                 // device, pipelines (once)
//   gpu.upload(set);                     // skeletons and clips into resident GPU buffers (once)
//   const PoseView& pose = gpu.sample(instances);   // per frame: only the instances travel
//   pose.model[pose.first_joint[i] + j]  // 3×4 model matrix of joint j of instance i
//
// sample() is a PoseJob (anim_jobs.hpp) run in a private Frame, into pose buffers of the engine's
// own that each call lays out for its instances: the same recording, the same bits, as a frame's
// pose job. It stays for the command line, the README and tests, and for what a one-off caller
// wants: any batch size (split across output bindings), the local transforms beside the matrices
// (write_local), and the hierarchy schemes kept for measurement. A renderer keeps Frames and pose
// buffers of its own instead (frames in flight, its command buffers, GPU-driven input).
//
// Per call the host validates the instances, clamps/wraps their times (clip_time, so both paths
// sample the very same time), writes them into mapped memory and submits once; outputs stay in
// the engine's mapped buffers (PoseView), valid until the next sample()/upload(). No allocation,
// pipeline or descriptor-pool creation per call once the output buffers are big enough.
//
// Tolerances vs sample_cpu() (tests/anim/test_gpu_sampler.cpp; measured maxima in
// docs/accuracy.md): local rotations 1e-6 rad (polynomial slerp: multiplies and adds only, so
// the bound does not depend on the driver's acos), local translations and scales 1e-6,
// model and skinning matrix elements 1e-5 relative to the matrix's largest element, at least 1
// (float rounding accumulates along a chain). A bigger difference is a bug.
//
// An engine is used by one thread at a time. Vulkan headers are not needed (pimpl). Pose buffers
// as VkBuffer ranges, and frames recorded into the caller's command buffer: quatvk/vulkan.hpp.
#pragma once

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_resident.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/device.hpp>

#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace quatvk::anim {

class LocalPoses;  // quatvk/anim_jobs.hpp
class ModelPoses;
class MorphWeights;
class ResidentMesh;
class SkinnedVertices;
struct Mesh;  // quatvk/mesh.hpp

// How the GPU walks the hierarchy (all compose model[j] = model[parent[j]] · local[j] after
// sampling joint j in the same invocation; they differ in which invocation poses which joint).
// serial measured fastest on lavapipe by far (docs/speed.md). On lavapipe masked-off lanes
// still execute and a barrier switches coroutines, so the narrow levels of a skeleton cost as
// much as full ones; one invocation per instance keeps all 8 lanes busy with no barrier. The
// model matrices live in the output buffer, never in shared memory, so every scheme takes any
// joint count (no shared-memory fallback needed). Pointer jumping was not built: it does
// O(J·log depth) work and needs two buffers, more than levels on the same barriers.
enum class HierarchyScheme {
    automatic,           // what measured fastest (docs/speed.md): serial
    serial,              // one invocation per instance walks its joints in parent-before-child order
    levels,              // one workgroup per instance, a depth level at a time, barriers between
    dispatch_per_level   // one dispatch per depth level, pipeline barriers between (one submit)
};
std::string_view hierarchy_scheme_name(HierarchyScheme s);  // "auto", "serial", "levels", "dispatch-per-level"
HierarchyScheme parse_hierarchy_scheme(std::string_view name);  // throws InvalidInput


// The results of the last sample(), in the engine's (mapped) memory.
struct PoseView {
    std::span<const std::uint32_t> first_joint;  // joints of instance i start here
    std::span<const Transform> local;         // empty unless AnimationEngineOptions::write_local
    std::span<const Mat3x4> model;
    // model · inverse bind, written only for instances whose skeleton has inverse bind matrices
    // (for the others it is model: read model, or use to_pose_batch).
    std::span<const Mat3x4> skinning;
    // Morph weights (empty when no skeleton of the set has morph slots): instance i's from
    // first_weight[i] (PoseBatch's layout).
    std::span<const std::uint32_t> first_weight;
    std::span<const float> weights;
};

struct AnimationEngineOptions {
    ContextOptions context;  // for an engine that makes its own device (ignored with a Device)
    HierarchyScheme scheme = HierarchyScheme::automatic;
    bool write_local = true;  // also write the local transforms (48 bytes per joint)
    // Grid clips (every track LINEAR on one shared key-time array, as the generator and
    // resampling exporters make them) take a leaner shader with the serial scheme: one key lookup
    // per instance instead of per track, dense key values. Same results. Off: the general path.
    bool grid_fast_path = true;
    // Most joints one output binding covers; 0: what maxStorageBufferRange allows (2.8 M joints
    // on lavapipe). Larger batches are split into chunks, one set of bindings each; a small value
    // lets tests exercise that split without gigabytes.
    std::size_t max_joints_per_binding = 0;
    // upload()'s ResidentSetOptions (anim_resident.hpp; ignored by use()). Most bytes one of the
    // uploaded set's buffers may have; 0: maxStorageBufferRange (128 MiB on lavapipe). A set over
    // it is refused by upload() with quatvk::InvalidInput naming the buffer, and the set uploaded
    // before stays in use.
    std::size_t max_set_buffer_bytes = 0;
    // Grid path: the shader with 64-bit buffer accesses where the device has shaderInt64 (same
    // results, fewer accesses on lavapipe). false: the 32-bit one (for A/B and tests).
    bool int64_access = true;
    // upload()'s ResidentSetOptions::texel_reads (ignored by use(): the set decides): grid and
    // serial paths read the resident buffers through uniform texel buffers where the device
    // supports them (same bits; on lavapipe a texel fetch gathers the lanes where a
    // storage-buffer read loops over them). false: storage buffers.
    bool texel_reads = true;
};

struct SampleTiming {
    std::size_t instances = 0, joints = 0;
    double call_seconds = 0;    // sample(): host clock, validation to results readable
    double device_seconds = 0;  // device timestamps around the recorded work
    std::size_t dispatches = 0;
};

class AnimationEngine {
public:
    explicit AnimationEngine(const AnimationEngineOptions& options = {});  // on a device of its own
    explicit AnimationEngine(const Device& device, const AnimationEngineOptions& options = {});
    // Samples a set uploaded once (anim_resident.hpp) on its device, shared with other engines.
    explicit AnimationEngine(const ResidentSet& set, const AnimationEngineOptions& options = {});
    ~AnimationEngine();
    AnimationEngine(const AnimationEngine&) = delete;
    AnimationEngine& operator=(const AnimationEngine&) = delete;

    // Validates (Skeleton::validate; clips re-checked as Clip::build does, against the largest
    // skeleton) and uploads everything sampling reads; replaces what was uploaded before. Throws
    // InvalidInput naming the skeleton/clip.
    void upload(const AnimationSet& set);  // = upload(build(set))
    // Copies a built set (anim_build.hpp: built once, or loaded from a .qvk file) as it is, into
    // a ResidentSet of this engine's own (options max_set_buffer_bytes and texel_reads). Throws
    // InvalidInput when an array is larger than one binding of this device may cover.
    void upload(const GpuAnimationSet& set);
    // Samples `set` from now on, shared with whoever else holds it (no copy, no upload). Throws
    // InvalidInput when it lives on another Device. Waits for this engine's work in flight.
    void use(const ResidentSet& set);
    // The set sampled: the last upload()'s or use()'s (shared ownership). Throws InvalidInput
    // before either.
    ResidentSet resident_set() const;

    // Samples every instance; an empty batch gives an empty pose. Throws InvalidInput for a
    // skeleton or clip index out of range, a NaN time (infinite with loop), a clip that animates
    // joints the skeleton lacks.
    const PoseView& sample(std::span<const Instance> instances);
    // The same, copied into the CPU reference's layout (skinning = model without inverse binds).
    void sample(std::span<const Instance> instances, PoseBatch& out);
    static void to_pose_batch(const PoseView& view, const AnimationSet& set,
                              std::span<const Instance> instances, PoseBatch& out);

    // Buffers for the stages (quatvk/anim_jobs.hpp), laid out for these instances' skeletons (only
    // .skeleton is read), identity until written. Made once, reused every frame. Throws
    // InvalidInput before upload(), for a skeleton out of range, or over one storage binding.
    LocalPoses make_local_poses(std::span<const Instance> layout);
    ModelPoses make_model_poses(std::span<const Instance> layout);
    // A slot layout for GPU-driven input (PoseJob::gpu_instances): `capacity` slots, instance i's
    // joints from i × the set's largest skeleton's joint count (vulkan.hpp GpuInstances). Only a
    // GPU-driven job writes it (the skeletons are the GPU's choice). Throws as above, and for
    // capacity 0.
    ModelPoses make_model_slots(std::size_t capacity);
    // Morph weights for `layout`'s skeletons (only .skeleton is read), their defaults until written.
    // Throws as above.
    MorphWeights make_morph_weights(std::span<const Instance> layout);
    LocalPoses make_local_slots(std::size_t capacity);  // the same, for a GPU-driven SampleJob

    // The skin cache (anim_jobs.hpp SkinMeshJob). upload_mesh: the mesh's vertices, influences and
    // morph deltas copied once into resident buffers, after Mesh::validate against the largest
    // skeleton of the set in use (a skinned mesh needs a set: upload() or use() first; a
    // morph-only mesh does not). The job checks each instance's own skeleton. Throws InvalidInput
    // naming the attribute and vertex, or over one storage binding.
    ResidentMesh upload_mesh(const Mesh& mesh);
    // Room for `vertices` skinned vertices (48 bytes each), a storage and a vertex buffer
    // (vulkan::buffer). Throws InvalidInput for 0 or more than one storage binding covers.
    SkinnedVertices make_skinned_vertices(std::size_t vertices);

    void set_scheme(HierarchyScheme scheme);
    HierarchyScheme scheme() const;             // as set (may be automatic)
    HierarchyScheme effective_scheme() const;   // what sample() runs
    SampleTiming last_timing() const;
    const DeviceInfo& device() const;
    Device shared_device() const;  // the device it runs on (a handle: shares ownership)
    // Vulkan reported the device lost (Device::lost()): every call now throws; make a new Device.
    // A call that merely timed out (ContextOptions::wait_timeout_seconds) leaves this false.
    bool device_lost() const;
    bool validation_enabled() const;

    struct Impl;

private:
    friend struct ::quatvk::detail::ImplAccess;
    std::unique_ptr<Impl> impl_;
};

}  // namespace quatvk::anim
