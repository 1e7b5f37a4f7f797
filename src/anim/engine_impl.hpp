// The internals of the animation part: ResidentSet's (resident.cpp: the set's buffers, pages,
// pipelines and their variants, which engines share), AnimationEngine's (animation_engine.cpp),
// Frame's and the pose buffers' (frame.cpp), shared by the jobs (sample_jobs.cpp, blend_job.cpp,
// hierarchy_jobs.cpp) and quatvk/vulkan.hpp's implementation (src/vulkan/interop.cpp).
// Internal header.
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
constexpr std::uint32_t kBuffers = QUATVK_ANIM_BINDINGS;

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
    std::vector<std::uint32_t> specialization() const {
        std::vector<std::uint32_t> spec(QUATVK_SERIAL_SPECS);
        spec[QUATVK_SERIAL_SPEC_WRITE_LOCAL] = write_local;
        spec[QUATVK_SERIAL_SPEC_HAS_BIND] = has_bind;
        spec[QUATVK_SERIAL_SPEC_HAS_STEP] = has_step;
        spec[QUATVK_SERIAL_SPEC_HAS_CUBIC] = has_cubic;
        spec[QUATVK_SERIAL_SPEC_HAS_SEARCH] = has_search;
        spec[QUATVK_SERIAL_SPEC_HAS_SCALE] = has_scale;
        spec[QUATVK_SERIAL_SPEC_SLERP_TERMS] = slerp_terms;
        spec[QUATVK_SERIAL_SPEC_HIERARCHY] = hierarchy;
        spec[QUATVK_SERIAL_SPEC_HAS_QUANTIZED] = has_quantized;
        spec[QUATVK_SERIAL_SPEC_HAS_COMPACT] = has_compact;
        return spec;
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
    std::vector<std::uint32_t> specialization() const {
        std::vector<std::uint32_t> spec(QUATVK_GRID_SPECS);
        spec[QUATVK_GRID_SPEC_WRITE_LOCAL] = write_local;
        spec[QUATVK_GRID_SPEC_HAS_BIND] = has_bind;
        spec[QUATVK_GRID_SPEC_HAS_SCALE] = has_scale;
        spec[QUATVK_GRID_SPEC_SLERP_TERMS] = slerp_terms;
        spec[QUATVK_GRID_SPEC_HIERARCHY] = hierarchy;
        spec[QUATVK_GRID_SPEC_QUANTIZED_ROTATIONS] = quantized_rotations;
        spec[QUATVK_GRID_SPEC_QUANTIZED_VECTORS] = quantized_vectors;
        spec[QUATVK_GRID_SPEC_HAS_COMPACT] = has_compact;
        spec[QUATVK_GRID_SPEC_HAS_FLOAT_GRID] = has_float_grid;
        return spec;
    }
};

// One chunk of a batch: instances [first, first + count), output joints [joint0, joint0 + joints)
// (within one output binding).
struct Chunk {
    std::size_t first = 0, count = 0, joint0 = 0, joints = 0;
};

// The bindings the texel-read shaders (anim_pose_grid_texel*.comp, anim_pose_serial_texel.comp)
// read as uniform texel buffers: the resident, read-only buffers (Times and Packed as R32_UINT
// words, the others R32G32B32A32_UINT).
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

// A built set on one device (quatvk/anim_resident.hpp): its buffers, what sampling needs to know
// of it, and the pipelines made for it, shared by every engine sampling it. The buffers and
// records are written once, by the constructor; only the pipeline caches change later, under
// `pipelines_mutex` (engines on several threads).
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

    std::mutex pipelines_mutex;
    std::map<SerialVariant, std::unique_ptr<gpu::ComputePipeline>> serial_variants;
    std::map<GridVariant, std::unique_ptr<gpu::ComputePipeline>> grid_variants;
    std::unique_ptr<gpu::ComputePipeline> levels, level, blend, local_to_model, skin_stage, weights;

    Impl(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options);

    // The resident bindings 0..7, 12, 13 and 15 of a dispatch of p over `page` (the instance,
    // output and count bindings are the caller's).
    gpu::Buffer::Range resident(const gpu::ComputePipeline& p, std::uint32_t binding, std::size_t page = 0) const {
        return resident_range(p, binding, *resident_buffer(binding, page));
    }
    const gpu::Buffer* resident_buffer(std::uint32_t binding, std::size_t page) const {
        const Page& g = pages[page];
        const gpu::Buffer* b[QUATVK_ANIM_BINDINGS] = {&skeletons, &joints,      &binds,  &level_lists, &g.clips, &g.tracks,
                                                      &g.times,   &g.values,    nullptr, nullptr,      nullptr,  nullptr,
                                                      &g.grid_joints, &g.packed, nullptr, &clip_ranges};
        return b[binding];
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

    // The sampling pipelines of this set, with or without the hierarchy (made on first use).
    // write_skin false: no skinning output even where skeletons have inverse binds (a PoseJob
    // without a skinning buffer).
    gpu::ComputePipeline& serial_pipeline(bool hierarchy, bool write_local, bool write_skin = true);
    gpu::ComputePipeline& grid_pipeline(bool hierarchy, bool write_local, bool int64_access, bool write_skin = true);
    // One of the set's other pipelines, made from `code` and `desc` on first use.
    gpu::ComputePipeline& pipeline(std::unique_ptr<gpu::ComputePipeline>& slot, std::span<const std::uint32_t> code,
                                   const gpu::PipelineDesc& desc);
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
    // SkinMeshJob's pipelines (skin_job.cpp), [method][influences / 4], made on first use: they do
    // not depend on the set (a morph-only mesh needs none).
    std::unique_ptr<gpu::ComputePipeline> skin_mesh[2][3][2];  // [method][influences / 4][texel reads]
    // sample(), the one-call convenience: a pose job in a private frame, into pose buffers of its
    // own that each call lays out for its instances (grown, never shrunk).
    std::unique_ptr<Frame::Impl> frame;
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

// A frame: the command buffer its jobs record into (its own, or the caller's through
// quatvk/vulkan.hpp begin_frame), and the transient memory it owns.
struct Frame::Impl {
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

    explicit Impl(AnimationEngine::Impl& e) : engine(e), own(e.ctx) {}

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

    // Before a job: inputs the host may have written are uploaded (no-op on unified memory), and
    // the previous job's writes are made visible.
    void before_job(std::initializer_list<const detail::PoseBuffer*> inputs) {
        if (!recording) throw InvalidInput("anim::Frame: add() before begin()");
        if (jobs > 0) cmd->barrier();
        for (const detail::PoseBuffer* p : inputs) {
            if (!p || std::find(touched.begin(), touched.end(), p) != touched.end()) continue;
            cmd->upload(p->records);
            cmd->upload(p->data);
            touched.push_back(p);
        }
    }
    void wrote(const detail::PoseBuffer* p) {
        if (std::find(touched.begin(), touched.end(), p) == touched.end()) {
            cmd->upload(p->records);  // the records are host-written at creation
            touched.push_back(p);
        }
        if (std::find(outputs.begin(), outputs.end(), p) == outputs.end()) outputs.push_back(p);
        ++jobs;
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
std::size_t record_sampling(Frame::Impl& f, std::span<const Instance> in, std::span<const float> times,
                            std::span<const std::uint32_t> first_joint, bool hierarchy, const SamplingOutputs& out);

// Morph weights (weights_job.cpp): a weights output for `layout`'s skeletons (identity: the
// defaults); the check of a job's given weights (null: a MorphWeights made by default) against its instances' skeletons; and the one recorder
// of weight sampling (sample and pose jobs, sample()): one dispatch, clip times as computed.
std::unique_ptr<PoseBuffer> make_weights(AnimationEngine::Impl& e, std::span<const Instance> layout);
JobResult check_weights(const std::string& job, const PoseBuffer* weights, std::span<const std::uint32_t> skeletons,
                        bool gpu_input);
void record_weights(Frame::Impl& f, std::span<const Instance> in, std::span<const float> times, const PoseBuffer& out);

}  // namespace detail

}  // namespace quatvk::anim
