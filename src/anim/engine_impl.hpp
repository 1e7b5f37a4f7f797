// The internals of the animation part: ResidentSet's (resident.cpp: the set's buffers, pages and
// the shader variants it needs, which engines share), AnimationEngine's (animation_engine.cpp),
// the frame recorder's and the pose buffers' (frame.cpp), which every job's record() uses (one
// source per job: sample_job.cpp, pose_job.cpp, blend_job.cpp, local_to_model_job.cpp,
// skin_job.cpp, skin_mesh_job.cpp) and quatvk/vulkan.hpp's implementation (src/vulkan/interop.cpp).
// Pipelines are not kept here: every job looks its own up in the device's one cache
// (gpu::Context::pipeline, keyed by shader and specialization). Internal header.
#pragma once

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/anim_resident.hpp>

#include "gpu/compute.hpp"
#include "gpu/impl_access.hpp"

#include <quatvk_shaders.hpp>  // the embedded SPIR-V (cmake/EmbedShaders.cmake)

#include "shared.h"  // shaders/shared.h: bindings, push layout, flags, specialization ids

#include <algorithm>
#include <bit>
#include <compare>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace quatvk::anim {

constexpr std::uint32_t kWriteLocal = QUATVK_ANIM_FLAG_WRITE_LOCAL;
constexpr std::uint32_t kLocalSize = QUATVK_ANIM_LOCAL_SIZE;
constexpr std::size_t kJointBytes = 48;  // three vec4 per joint in each output

using Push = shader::AnimPush;
static_assert(static_cast<std::uint32_t>(Interpolation::step) == QUATVK_INTERPOLATION_STEP &&
              static_cast<std::uint32_t>(Interpolation::linear) == QUATVK_INTERPOLATION_LINEAR &&
              static_cast<std::uint32_t>(Interpolation::cubic_spline) == QUATVK_INTERPOLATION_CUBIC);

using SkeletonInfo = GpuAnimationSet::SkeletonSummary;
using ClipInfo = GpuAnimationSet::ClipSummary;

// What a set needs of anim_pose_serial.comp: code it does not need is compiled out.
struct SerialVariant {
    bool write_local = true, has_bind = true, has_step = true, has_cubic = true, has_search = true, has_scale = true;
    std::uint32_t slerp_terms = 8;
    bool hierarchy = true;  // false: local transforms only (SampleJob)
    bool has_quantized = true;
    bool has_compact = true;
    bool texel = false;  // anim_pose_serial_texel: resident reads through texel buffers (kAnimTexelBindings)
    auto operator<=>(const SerialVariant&) const = default;
    gpu::Specialization specialization() const {
        return gpu::Specialization{}
            .set(QUATVK_SERIAL_SPEC_WRITE_LOCAL, write_local)
            .set(QUATVK_SERIAL_SPEC_HAS_BIND, has_bind)
            .set(QUATVK_SERIAL_SPEC_HAS_STEP, has_step)
            .set(QUATVK_SERIAL_SPEC_HAS_CUBIC, has_cubic)
            .set(QUATVK_SERIAL_SPEC_HAS_SEARCH, has_search)
            .set(QUATVK_SERIAL_SPEC_HAS_SCALE, has_scale)
            .set(QUATVK_SERIAL_SPEC_SLERP_TERMS, slerp_terms)
            .set(QUATVK_SERIAL_SPEC_HIERARCHY, hierarchy)
            .set(QUATVK_SERIAL_SPEC_HAS_QUANTIZED, has_quantized)
            .set(QUATVK_SERIAL_SPEC_HAS_COMPACT, has_compact);
    }
};

// What a set needs of anim_pose_grid.comp (or anim_pose_grid64.comp where int64).
struct GridVariant {
    bool write_local = true, has_bind = true, has_scale = true, int64 = false;
    std::uint32_t slerp_terms = 8;
    bool hierarchy = true;  // false: local transforms only (SampleJob)
    bool quantized_rotations = false, quantized_vectors = false;  // the set's grid key formats
    bool has_compact = false, has_float_grid = true;             // compact clips; float grid clips
    bool texel = false;  // anim_pose_grid_texel*: resident reads through texel buffers (kAnimTexelBindings)
    auto operator<=>(const GridVariant&) const = default;
    gpu::Specialization specialization() const {
        return gpu::Specialization{}
            .set(QUATVK_GRID_SPEC_WRITE_LOCAL, write_local)
            .set(QUATVK_GRID_SPEC_HAS_BIND, has_bind)
            .set(QUATVK_GRID_SPEC_HAS_SCALE, has_scale)
            .set(QUATVK_GRID_SPEC_SLERP_TERMS, slerp_terms)
            .set(QUATVK_GRID_SPEC_HIERARCHY, hierarchy)
            .set(QUATVK_GRID_SPEC_QUANTIZED_ROTATIONS, quantized_rotations)
            .set(QUATVK_GRID_SPEC_QUANTIZED_VECTORS, quantized_vectors)
            .set(QUATVK_GRID_SPEC_HAS_COMPACT, has_compact)
            .set(QUATVK_GRID_SPEC_HAS_FLOAT_GRID, has_float_grid);
    }
};

// One chunk of a batch: instances [first, first + count), output joints [joint0, joint0 + joints)
// (within one output binding).
struct Chunk {
    std::size_t first = 0, count = 0, joint0 = 0, joints = 0;
};

// The resident, read-only buffers the texel-read shaders (anim_pose_grid_texel*.comp,
// anim_pose_serial_texel.comp) may read as uniform texel buffers (which ones is each shader's
// declaration: ComputePipeline::texel_bindings): Times and Packed as R32_UINT words, the others
// R32G32B32A32_UINT.
constexpr std::uint32_t kAnimTexelBindings = 1u << QUATVK_ANIM_BINDING_JOINTS | 1u << QUATVK_ANIM_BINDING_BINDS |
                                             1u << QUATVK_ANIM_BINDING_TRACKS | 1u << QUATVK_ANIM_BINDING_TIMES |
                                             1u << QUATVK_ANIM_BINDING_VALUES | 1u << QUATVK_ANIM_BINDING_GRID_JOINTS |
                                             1u << QUATVK_ANIM_BINDING_PACKED;
inline VkFormat anim_texel_format(std::uint32_t binding) {
    return binding == QUATVK_ANIM_BINDING_PACKED || binding == QUATVK_ANIM_BINDING_TIMES ? VK_FORMAT_R32_UINT
                                                                                         : VK_FORMAT_R32G32B32A32_UINT;
}
// What a dispatch of pipeline p binds for resident buffer b at `binding`: the whole buffer, as a
// storage buffer or, where p reads that binding as texels, as one texel view (cached per buffer).
inline gpu::Buffer::Range resident_range(const gpu::ComputePipeline& p, std::uint32_t binding, const gpu::Buffer& b) {
    return (p.texel_bindings() >> binding) & 1u ? b.texels(anim_texel_format(binding), 0, b.size()) : b.range();
}

template <class T> inline void write(gpu::Buffer& b, const std::vector<T>& v) {
    b.resize(std::max<std::size_t>(v.size() * sizeof(T), 16));
    if (!v.empty()) std::memcpy(b.data(), v.data(), v.size() * sizeof(T));
}

// Where one page's records lie in a sampling's instance records: [first, first + count), the
// first `grid` of them grid-clip instances (ResidentSet::Impl::write_instance_records).
struct PageSegment {
    std::size_t first = 0, grid = 0, count = 0;
    std::size_t next_grid = 0, next_general = 0;  // write cursors
};

// A built set on one device (quatvk/anim_resident.hpp): its buffers and what sampling needs to
// know of it, shared by every engine sampling it. Written once, by the constructor; read-only
// after, so engines on several threads share it without a lock.
struct ResidentSet::Impl {
    // The clip data of clips [first_clip, first_clip + clip_count) in buffers of its own. A set
    // whose clip arrays fit one binding is one page (its arrays as built); a larger one is split
    // by clips into pages that each fit, their records rebased to the page's arrays, so a set is
    // bounded by device memory, not by maxStorageBufferRange. Instances are sampled page by page.
    struct Page {
        explicit Page(gpu::Context& c) : clips(c), tracks(c), times(c), values(c), grid_joints(c), packed(c) {}
        gpu::Buffer clips, tracks, times, values, grid_joints, packed;
        std::uint32_t first_clip = 0, clip_count = 0;
    };
    std::shared_ptr<gpu::Context> context;
    gpu::Context& ctx;
    gpu::Buffer skeletons, joints, binds, level_lists;  // the skeletons: every page's
    gpu::Buffer clip_ranges;  // per clip (start, end, bits of min_joints, 0): GPU-driven input's checks
    gpu::Buffer morph, morph_values;  // the morph records and values (anim_weights.comp), whole
    bool has_weights = false;         // some skeleton has morph slots
    std::vector<std::vector<glm::uvec2>> morph_slots;  // per skeleton: (joint, first weight) per slot
    std::vector<std::vector<float>> morph_defaults;    // per skeleton: its slots' defaults, in order
    std::vector<Page> pages;
    std::vector<std::uint32_t> clip_page;  // the page of each clip
    std::size_t max_joints = 0;  // of the largest skeleton: a GPU-driven instance's output slot
    std::vector<SkeletonInfo> skeleton_info;
    std::vector<ClipInfo> clip_info;
    std::vector<std::uint32_t> level_width;  // per depth level: widest over the skeletons
    bool any_bind = false;
    PipelineFeatures features;
    // The grid and serial reads go through texel buffers (ResidentSetOptions::texel_reads, the
    // device supports them, every buffer within maxTexelBufferElements); their views are made by
    // the constructor, so that dispatches on several threads only look them up.
    bool texel_reads = false;
    std::uint64_t id = 0;  // unique per set: pose buffers remember the set they were laid out for

    Impl(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options);

    // The resident buffer at anim binding `binding` (shared.h QUATVK_ANIM_BINDING_*) of `page`;
    // null for the bindings a dispatch's caller gives (instances, outputs, count).
    const gpu::Buffer* resident_buffer(std::uint32_t binding, std::size_t page) const {
        const Page& g = pages[page];
        switch (binding) {
        case QUATVK_ANIM_BINDING_SKELETONS: return &skeletons;
        case QUATVK_ANIM_BINDING_JOINTS: return &joints;
        case QUATVK_ANIM_BINDING_BINDS: return &binds;
        case QUATVK_ANIM_BINDING_LEVELS: return &level_lists;
        case QUATVK_ANIM_BINDING_CLIPS: return &g.clips;
        case QUATVK_ANIM_BINDING_TRACKS: return &g.tracks;
        case QUATVK_ANIM_BINDING_TIMES: return &g.times;
        case QUATVK_ANIM_BINDING_VALUES: return &g.values;
        case QUATVK_ANIM_BINDING_GRID_JOINTS: return &g.grid_joints;
        case QUATVK_ANIM_BINDING_PACKED: return &g.packed;
        case QUATVK_ANIM_BINDING_CLIP_RANGES: return &clip_ranges;
        default: return nullptr;
        }
    }
    // Binds every resident buffer of `page` that pipeline p declares, as p reads it (storage or texels).
    void bind_resident(gpu::Bindings& b, const gpu::ComputePipeline& p, std::size_t page) const {
        for (std::uint32_t i = 0; i < gpu::ShaderInterface::kMaxBindings; ++i)
            if (p.bindings() >> i & 1u)
                if (const gpu::Buffer* buffer = resident_buffer(i, page)) b.set(i, resident_range(p, i, *buffer));
    }
    std::size_t device_bytes() const;

    // Instance records in the order the sampling dispatches take them: page after page and, in
    // each, grid-clip instances first (the grid shader's, where `grid_path`), then the rest.
    // Record: (skeleton, the clip's index in its page, bits of times[i], first_joint[i] −
    // joint_base). segments (one per page) says where each page's records went.
    void write_instance_records(glm::uvec4* dst, std::span<const Instance> in, const float* times,
                                const std::uint32_t* first_joint, std::uint32_t joint_base, bool grid_path,
                                std::span<PageSegment> segments) const {
        for (PageSegment& s : segments) s = PageSegment{};
        for (const Instance& x : in) {
            PageSegment& s = segments[clip_page[x.clip]];
            s.count++;
            if (grid_path && clip_info[x.clip].grid) s.grid++;
        }
        std::size_t first = 0;
        for (PageSegment& s : segments) {
            s.first = s.next_grid = first;
            s.next_general = first + s.grid;
            first += s.count;
        }
        for (std::size_t i = 0; i < in.size(); ++i) {
            const Instance& x = in[i];
            const std::uint32_t page = clip_page[x.clip];
            PageSegment& s = segments[page];
            dst[grid_path && clip_info[x.clip].grid ? s.next_grid++ : s.next_general++] =
                glm::uvec4(x.skeleton, x.clip - pages[page].first_clip, std::bit_cast<std::uint32_t>(times[i]),
                           first_joint[i] - joint_base);
        }
    }

    // The sampling pipelines of this set (the device's cached ones for the variant the set needs),
    // with or without the hierarchy. write_skin false: no skinning output even where skeletons
    // have inverse binds (a PoseJob without a skinning buffer).
    gpu::ComputePipeline& serial_pipeline(bool hierarchy, bool write_local, bool write_skin = true) const;
    gpu::ComputePipeline& grid_pipeline(bool hierarchy, bool write_local, bool int64_access, bool write_skin = true) const;
};

namespace detail {
struct PoseBuffer;
}

struct AnimationEngine::Impl {
    std::shared_ptr<gpu::Context> context;  // shared with other engines on the same Device
    gpu::Context& ctx;
    // The set sampled (null until upload() or use()).
    std::shared_ptr<ResidentSet::Impl> set;
    AnimationEngineOptions options;
    gpu::Buffer placeholder;  // bound where a job has a binding it does not use
    // Bound only where a shader reads (a host-input dispatch's count binding): never where one may
    // write, so that consecutive dispatches without a barrier (pages, the grid and general paths)
    // do not write and then read the same buffer (synchronization validation reports that).
    gpu::Buffer read_placeholder;
    // sample(), the one-call convenience: a pose job in a private frame, into pose buffers of its
    // own that each call lays out for its instances (grown, never shrunk).
    std::unique_ptr<FrameRecorder> frame;
    std::unique_ptr<detail::PoseBuffer> local, model, skin, weights;
    PoseView view;
    SampleTiming timing;

    Impl(const Device& device, const AnimationEngineOptions& o);
    ~Impl();

    HierarchyScheme effective() const {
        return options.scheme == HierarchyScheme::automatic ? HierarchyScheme::serial : options.scheme;
    }

    // Samples `resident` from now on (its device must be this engine's).
    void use(std::shared_ptr<ResidentSet::Impl> resident);
    void sample(std::span<const Instance> in);
    void wait_pending();  // sample()'s frame, if in flight
};

namespace detail {

// A pose buffer of a layout: three vec4 per joint (data) and one instance record per instance
// (records: skeleton, 0, 0, first joint — the layout the stage shaders read).
struct PoseBuffer {
    AnimationEngine::Impl* engine = nullptr;
    std::uint64_t set_id = 0;  // the resident set it was laid out for
    gpu::Buffer data, records;
    std::vector<std::uint32_t> first_joint, skeletons;
    std::size_t joints = 0;
    // A slot layout (make_model_slots): instance i at i × the set's largest skeleton, its skeleton
    // chosen on the GPU (GPU-driven input); only a PoseJob with gpu_instances writes it.
    bool slots = false;
    // Morph weights (MorphWeights): data holds floats, first_joint each instance's first weight,
    // joints the weights of every instance.
    bool weights = false;
    PoseBuffer(AnimationEngine::Impl& e) : engine(&e), set_id(e.set->id), data(e.ctx), records(e.ctx) {}
};

// The buffer behind a pose argument (null for none, or one made by default): how the jobs and
// vulkan.hpp reach LocalPoses / ModelPoses internals (ImplAccess, in this one place).
template <class Poses> PoseBuffer* buffer_of(const Poses* poses) {
    return poses ? ::quatvk::detail::ImplAccess::pose(*poses) : nullptr;
}

}  // namespace detail

// What a job's record() records into (quatvk/anim_jobs.hpp Frame::add): the frame's command
// buffer (its own, or the caller's through quatvk/vulkan.hpp begin_frame), the transient memory
// it owns, and what the frame has touched. A job calls begin_job() first, then records its
// dispatches, then names its outputs with wrote(); nothing here knows which jobs exist.
class FrameRecorder {
public:
    AnimationEngine::Impl& engine;
    gpu::Commands own;
    gpu::Commands* cmd = &own;  // own, or the one recording into the caller's command buffer
    std::unique_ptr<gpu::Commands> external;
    std::vector<std::unique_ptr<gpu::Buffer>> scratch;  // the jobs' small buffers, reused
    std::size_t scratch_used = 0;
    std::vector<const detail::PoseBuffer*> touched;  // inputs uploaded or outputs written this frame
    std::vector<const detail::PoseBuffer*> outputs;
    // Outputs that are not pose buffers (the skin cache's vertices and counters), read back by
    // submit() too.
    std::vector<const gpu::Buffer*> read_back;
    std::vector<float> times;  // a sample or pose job's clip times, clamped/wrapped (reused)
    std::vector<Chunk> chunks;  // a sampling's chunks (one output binding each)
    std::vector<PageSegment> segments;  // per chunk and page of the set
    // The set the frame's work reads, kept alive until the frame has finished (an engine's use()
    // or upload() may replace it meanwhile).
    std::shared_ptr<ResidentSet::Impl> set;
    std::vector<std::unique_ptr<gpu::Buffer>> borrowed;  // the caller's buffers of GPU-driven jobs
    std::size_t borrowed_used = 0;
    bool recording = false;
    std::size_t jobs = 0;
    double device_seconds = 0;

    explicit FrameRecorder(AnimationEngine::Impl& e) : engine(e), own(e.ctx) {}

    // The start of every job's recording, after its validate(): refused (recording nothing) before
    // Frame::begin() and for a job whose buffers belong to another engine (`job_engine`: the
    // engine its validated buffers share). Then inputs the host may have written are uploaded
    // (no-op on unified memory) and the previous job's writes are made visible.
    JobResult begin_job(const char* job, const AnimationEngine::Impl* job_engine,
                        std::initializer_list<const detail::PoseBuffer*> inputs) {
        if (!recording) return JobResult::failure(std::string(job) + ": Frame::add() before Frame::begin()");
        if (job_engine != &engine)
            return JobResult::failure(std::string(job) + ": its buffers belong to another engine than the frame's");
        if (jobs > 0) cmd->barrier();
        for (const detail::PoseBuffer* p : inputs) {
            if (!p || std::find(touched.begin(), touched.end(), p) != touched.end()) continue;
            cmd->upload(p->records);
            cmd->upload(p->data);
            touched.push_back(p);
        }
        return {};
    }
    // After a job's dispatches: `p` is one of its outputs (read back by submit()).
    void wrote(const detail::PoseBuffer* p) {
        if (std::find(touched.begin(), touched.end(), p) == touched.end()) {
            cmd->upload(p->records);  // the records are host-written at creation
            touched.push_back(p);
        }
        if (std::find(outputs.begin(), outputs.end(), p) == outputs.end()) outputs.push_back(p);
    }
    void end_job() { ++jobs; }

    gpu::Buffer& next_scratch(std::size_t bytes) {
        if (scratch_used == scratch.size()) scratch.push_back(std::make_unique<gpu::Buffer>(engine.ctx));
        gpu::Buffer& b = *scratch[scratch_used++];
        b.resize(bytes);
        return b;
    }
    void upload_scratch(gpu::Buffer& b) { cmd->upload(b); }
    gpu::Buffer& borrow(VkBuffer buffer, std::size_t size) {
        if (borrowed_used == borrowed.size()) borrowed.push_back(std::make_unique<gpu::Buffer>(engine.ctx));
        gpu::Buffer& b = *borrowed[borrowed_used++];
        b = gpu::Buffer::borrow(engine.ctx, buffer, size);
        return b;
    }

    // Ends the frame begun by begin(): its outputs' host copies, then the submission.
    void submit(const gpu::Commands::Semaphores& sync) {
        if (!recording || cmd != &own) throw InvalidInput("anim::Frame: submit or run without begin()");
        for (const detail::PoseBuffer* p : outputs) own.download(p->data);
        for (const gpu::Buffer* b : read_back) own.download(*b);
        recording = false;
        own.submit(sync);
    }
    // Recording into the caller's command buffer (quatvk/vulkan.hpp begin_frame / end_frame).
    void begin_external(VkCommandBuffer caller) {
        if (!external) external = std::make_unique<gpu::Commands>(engine.ctx);
        if (own.pending()) own.wait();  // its last submission still reads this frame's buffers
        external->begin_external(caller);
        start(*external);
    }
    void end_external() {
        if (!recording || cmd != external.get()) throw InvalidInput("vulkan::end_frame without begin_frame()");
        recording = false;
        external->end_external();
        cmd = &own;
    }
    void start(gpu::Commands& c) {
        if (set != engine.set) set = engine.set;  // (a copy only when it changed: no atomics per frame)
        cmd = &c;
        scratch_used = 0;
        borrowed_used = 0;
        touched.clear();
        outputs.clear();
        read_back.clear();
        jobs = 0;
        recording = true;
    }
};

namespace detail {

JobResult fail(const std::string& job, const std::string& why);  // "job: why"
// Pose buffers for `layout`'s skeletons, or with `slots` (layout empty) that many slots of the
// set's largest skeleton; identity until written (identity transforms, or with `matrices` identity
// 3×4 matrices). Throws InvalidInput (over one binding, ...).
std::unique_ptr<PoseBuffer> make_buffer(AnimationEngine::Impl& e, std::span<const Instance> layout, std::size_t slots,
                                        bool matrices);
// Common checks of a pose argument; a slot layout only where `slots` (a GPU-driven PoseJob's).
JobResult check_pose(const std::string& job, const char* what, const PoseBuffer* p, bool slots = false);
// One invocation per instance, eight per workgroup, rows of at most 65535 workgroups.
void per_instance_groups(std::size_t n, std::uint32_t& gx, std::uint32_t& gy);

// Validates instances as sample() does (throws InvalidInput naming the instance) and writes each
// one's clip time, clamped or wrapped, into `times`.
void clip_times(const ResidentSet::Impl& set, std::span<const Instance> in, std::vector<float>& times);
// The one recorder of sampling (SampleJob, PoseJob, AnimationEngine::sample): the instance records,
// grid-clip instances first, then per chunk of outputs within one binding the dispatches of the
// engine's scheme (only local transforms without `hierarchy`). Returns the dispatches recorded.
struct SamplingOutputs {
    const PoseBuffer *local = nullptr, *model = nullptr, *skin = nullptr;
};
std::size_t record_sampling(FrameRecorder& f, std::span<const Instance> in, std::span<const float> times,
                            std::span<const std::uint32_t> first_joint, bool hierarchy, const SamplingOutputs& out);
// GPU-driven input (vulkan.hpp GpuInstances): after a barrier from the caller's writes, one
// dispatch of the general path per page over `capacity` records, read and checked on the GPU.
void record_gpu_sampling(FrameRecorder& f, const vulkan::GpuInstances& in, bool hierarchy, const SamplingOutputs& out);
// A sample or pose job's instances against its output's layout, checked as sample() checks them
// (their clip times into `times`); and GPU-driven input's ranges against a slot layout.
JobResult check_instances(const std::string& job, std::span<const Instance> instances, const PoseBuffer& out,
                          std::vector<float>& times);
JobResult check_gpu_instances(const std::string& job, const vulkan::GpuInstances& in, const PoseBuffer& out);
// A sample or pose job's one input: host instances (checked, their times into `times`) or GPU-driven.
JobResult check_input(const std::string& job, std::span<const Instance> instances, const vulkan::GpuInstances* gpu,
                      const PoseBuffer& out, std::vector<float>& times);

// Morph weights (weights_job.cpp): a weights output for `layout`'s skeletons (identity: the
// defaults); the check of a job's given weights (null: a MorphWeights made by default) against its instances' skeletons; and the one recorder
// of weight sampling (sample and pose jobs, sample()): one dispatch, clip times as computed.
std::unique_ptr<PoseBuffer> make_weights(AnimationEngine::Impl& e, std::span<const Instance> layout);
JobResult check_weights(const std::string& job, const PoseBuffer* weights, const PoseBuffer& out, bool gpu_input);
void record_weights(FrameRecorder& f, std::span<const Instance> in, std::span<const float> times, const PoseBuffer& out);

// The hierarchy stages (hierarchy_stage.cpp: LocalToModelJob, SkinJob), validated: begin_job, one
// dispatch of `shader` over the shared QUATVK_HIERARCHY_BINDING_* bindings, `roots` (one matrix
// per instance, or empty) only for local-to-model.
JobResult record_hierarchy_stage(FrameRecorder& f, const char* job, const gpu::Shader& shader, const PoseBuffer& in,
                                 PoseBuffer& out, std::span<const Mat3x4> roots);

}  // namespace detail

}  // namespace quatvk::anim
