// The sample and pose jobs (quatvk/anim_jobs.hpp): validation, and the one recorder of sampling
// that they and AnimationEngine::sample() share.
#include <quatvk/anim_jobs.hpp>
#include <quatvk/vulkan.hpp>  // GpuInstances (GPU-driven PoseJob)

#include "anim/engine_impl.hpp"
#include "anim/instance_check.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;
using detail::per_instance_groups;

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------
namespace detail {

void clip_times(const ResidentSet::Impl& set, std::span<const Instance> in, std::vector<float>& times) {
    times.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Instance& x = in[i];
        check_instance_indices(i, x, set.skeleton_info.size(), set.clip_info.size());
        const ClipInfo& c = set.clip_info[x.clip];
        check_instance_joints(i, x, c.min_joints, set.skeleton_info[x.skeleton].joints);
        times[i] = instance_time(i, x, c.start, c.end);
    }
}

}  // namespace detail

namespace {

// The instances of a sample or pose job against the output's layout, checked as sample() checks
// them; their clip times into `times`.
JobResult check_instances(const std::string& job, std::span<const Instance> instances, const PoseBuffer& out,
                          std::vector<float>& times) {
    if (instances.size() != out.skeletons.size())
        return fail(job, std::to_string(instances.size()) + " instances for an output of " +
                             std::to_string(out.skeletons.size()));
    for (std::size_t i = 0; i < instances.size(); ++i)
        if (instances[i].skeleton != out.skeletons[i])
            return fail(job, "instance " + std::to_string(i) + " has skeleton " + std::to_string(instances[i].skeleton) +
                                 ", the output's layout has " + std::to_string(out.skeletons[i]));
    try {
        detail::clip_times(*out.engine->set, instances, times);
    } catch (const InvalidInput& err) {
        return fail(job, err.what());
    }
    return {};
}

// validate() of each, with the clip times it computes (kept by Frame::add, which records them).
JobResult check_gpu_instances(const std::string& job, const vulkan::GpuInstances& in, const PoseBuffer& out);

JobResult validate_sample(const SampleJob& j, std::vector<float>& times) {
    const std::string job = "SampleJob";
    const bool gpu = j.gpu_instances != nullptr;
    const PoseBuffer* out = detail::buffer_of(j.output);
    if (JobResult r = check_pose(job, "output", out, gpu); !r) return r;
    if (j.weights)
        if (JobResult r = detail::check_weights(job, detail::buffer_of(j.weights), out->skeletons, gpu); !r) return r;
    if (!gpu) return check_instances(job, j.instances, *out, times);
    if (!j.instances.empty()) return fail(job, "both instances and gpu_instances are given (one input)");
    return check_gpu_instances(job, *j.gpu_instances, *out);
}

// GPU-driven input's buffers: ranges long enough and aligned, for a slot layout of ≥ capacity.
JobResult check_gpu_instances(const std::string& job, const vulkan::GpuInstances& in, const PoseBuffer& out) {
    const auto& lim = out.engine->ctx.limits();
    if (in.capacity == 0) return fail(job, "gpu_instances has capacity 0");
    if (in.capacity > out.skeletons.size())
        return fail(job, "gpu_instances has capacity " + std::to_string(in.capacity) + ", the output's slot layout " +
                             std::to_string(out.skeletons.size()) + " slots");
    if (in.instances.buffer == VK_NULL_HANDLE || in.count.buffer == VK_NULL_HANDLE)
        return fail(job, "the instance or count buffer is VK_NULL_HANDLE");
    if (in.instances.range / 16 < in.capacity)
        return fail(job, "the instance range has " + std::to_string(in.instances.range) + " bytes, less than " +
                             std::to_string(in.capacity) + " records of 16 bytes (the capacity)");
    if (in.capacity * 16 > lim.maxStorageBufferRange)
        return fail(job, "capacity " + std::to_string(in.capacity) + " records are more than one binding of this "
                             "device covers (" + std::to_string(lim.maxStorageBufferRange) + " bytes): split the list");
    if (in.count.range < 4) return fail(job, "the count range has fewer than 4 bytes");
    if (in.instances.offset % lim.minStorageBufferOffsetAlignment || in.count.offset % lim.minStorageBufferOffsetAlignment)
        return fail(job, "a range's offset is not a multiple of minStorageBufferOffsetAlignment (" +
                             std::to_string(lim.minStorageBufferOffsetAlignment) + ")");
    return {};
}

JobResult validate_pose(const PoseJob& j, std::vector<float>& times) {
    const auto& [instances, model, skinning, gpu_instances, weights] = j;
    const std::string job = "PoseJob";
    const bool gpu = gpu_instances != nullptr;
    const PoseBuffer* out = detail::buffer_of(model);
    if (JobResult r = check_pose(job, "model", out, gpu); !r) return r;
    if (skinning) {
        const PoseBuffer* s = detail::buffer_of(skinning);
        if (JobResult r = check_pose(job, "skinning", s, gpu); !r) return r;
        if (s == out) return fail(job, "model and skinning are the same buffer");
        if (s->skeletons != out->skeletons) return fail(job, "model and skinning have different layouts (skeletons per instance)");
    }
    if (weights)
        if (JobResult r = detail::check_weights(job, detail::buffer_of(weights), out->skeletons, gpu); !r) return r;
    if (!gpu) return check_instances(job, instances, *out, times);
    if (!instances.empty()) return fail(job, "both instances and gpu_instances are given (one input)");
    return check_gpu_instances(job, *gpu_instances, *out);
}

}  // namespace

JobResult SampleJob::validate() const {
    std::vector<float> times;
    return validate_sample(*this, times);
}
JobResult PoseJob::validate() const {
    std::vector<float> times;
    return validate_pose(*this, times);
}

namespace detail {

std::size_t record_sampling(Frame::Impl& f, std::span<const Instance> in, std::span<const float> times,
                            std::span<const std::uint32_t> first_joint, bool hierarchy, const SamplingOutputs& out) {
    AnimationEngine::Impl& e = f.engine;
    ResidentSet::Impl& set = *e.set;  // its pipeline cache is guarded
    const std::size_t n = in.size();
    if (n == 0) return 0;
    const HierarchyScheme scheme = hierarchy ? e.effective() : HierarchyScheme::serial;
    const bool use_grid = scheme == HierarchyScheme::serial && e.options.grid_fast_path;
    // Instances whose outputs fit one binding (maxStorageBufferRange, or the option) form a chunk.
    std::size_t max_joints = e.ctx.limits().maxStorageBufferRange / kJointBytes;
    if (e.options.max_joints_per_binding != 0) max_joints = std::min(max_joints, e.options.max_joints_per_binding);
    const std::size_t max_instances = std::size_t(QUATVK_MAX_GROUPS) * kLocalSize * QUATVK_MAX_GROUPS;
    f.chunks.clear();
    Chunk chunk;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t joints = set.skeleton_info[in[i].skeleton].joints;
        if (chunk.joints + joints > max_joints || chunk.count == max_instances) {
            f.chunks.push_back(chunk);
            chunk = Chunk{i, 0, first_joint[i], 0};
        }
        chunk.count++;
        chunk.joints += joints;
    }
    f.chunks.push_back(chunk);

    // The instance records (written chunk by chunk below, before the frame is submitted).
    gpu::Buffer& records = f.next_scratch(n * sizeof(glm::uvec4));
    auto* dst = records.as<glm::uvec4>();
    f.upload_scratch(records);

    const bool local = out.local != nullptr, skin = out.skin != nullptr;
    gpu::ComputePipeline& grid = set.grid_pipeline(hierarchy, local, e.options.int64_access, skin);
    gpu::ComputePipeline& serial = set.serial_pipeline(hierarchy, local, skin);
    const std::uint32_t flags = local ? kWriteLocal : 0u;
    std::size_t dispatches = 0;
    f.segments.resize(set.pages.size());
    for (const Chunk& ch : f.chunks) {
        // Page after page, grid-clip instances first in each, joints relative to the chunk.
        set.write_instance_records(dst + ch.first, in.subspan(ch.first, ch.count), times.data() + ch.first,
                                   first_joint.data() + ch.first, static_cast<std::uint32_t>(ch.joint0), use_grid,
                                   f.segments);
        auto range = [&](const PoseBuffer* p) {
            return p ? p->data.range(ch.joint0 * kJointBytes, ch.joints * kJointBytes) : e.placeholder.range();
        };
        for (std::size_t page = 0; page < set.pages.size(); ++page) {
            const PageSegment& seg = f.segments[page];
            if (seg.count == 0) continue;
            // Records [ch.first + first, + count) through pipeline p, over this page's clip buffers.
            auto dispatch = [&](const gpu::ComputePipeline& p, std::size_t first, std::size_t count, std::uint32_t level,
                                std::uint32_t gx, std::uint32_t gy, std::uint32_t gz, std::uint32_t groups_x) {
                const Push push{static_cast<std::uint32_t>(count), groups_x, level, flags, 0, 0, 0, 0};
                // Bindings in the order of shared.h's QUATVK_ANIM_BINDING_* numbers.
                static_assert(QUATVK_ANIM_BINDING_SKELETONS == 0 && QUATVK_ANIM_BINDING_JOINTS == 1 &&
                              QUATVK_ANIM_BINDING_BINDS == 2 && QUATVK_ANIM_BINDING_LEVELS == 3 &&
                              QUATVK_ANIM_BINDING_CLIPS == 4 && QUATVK_ANIM_BINDING_TRACKS == 5 &&
                              QUATVK_ANIM_BINDING_TIMES == 6 && QUATVK_ANIM_BINDING_VALUES == 7 &&
                              QUATVK_ANIM_BINDING_INSTANCES == 8 && QUATVK_ANIM_BINDING_LOCAL == 9 &&
                              QUATVK_ANIM_BINDING_MODEL == 10 && QUATVK_ANIM_BINDING_SKIN == 11 &&
                              QUATVK_ANIM_BINDING_GRID_JOINTS == 12 && QUATVK_ANIM_BINDING_PACKED == 13 &&
                              QUATVK_ANIM_BINDING_COUNT == 14 && QUATVK_ANIM_BINDING_CLIP_RANGES == 15 &&
                              QUATVK_ANIM_BINDINGS == 16);
                const std::size_t r0 = (ch.first + first) * sizeof(glm::uvec4);
                f.cmd->dispatch(p,
                                {set.resident(p, 0), set.resident(p, 1), set.resident(p, 2), set.resident(p, 3),
                                 set.resident(p, 4, page), set.resident(p, 5, page), set.resident(p, 6, page),
                                 set.resident(p, 7, page), records.range(r0, count * sizeof(glm::uvec4)),
                                 range(out.local), range(out.model), range(out.skin), set.resident(p, 12, page),
                                 set.resident(p, 13, page), e.read_placeholder.range(), set.resident(p, 15)},
                                &push, sizeof push, gx, gy, gz);
                ++dispatches;
            };
            // One invocation per instance, eight per workgroup, rows of at most 65535 workgroups.
            auto per_instance = [&](const gpu::ComputePipeline& p, std::size_t first, std::size_t count) {
                if (count == 0) return;
                std::uint32_t gx = 0, gy = 0;
                per_instance_groups(count, gx, gy);
                dispatch(p, first, count, 0, gx, gy, 1, gx);
            };
            const std::size_t general = seg.first + seg.grid, general_count = seg.count - seg.grid;
            if (scheme == HierarchyScheme::serial) {
                per_instance(grid, seg.first, seg.grid);
                per_instance(serial, general, general_count);
            } else if (scheme == HierarchyScheme::levels) {  // a workgroup per instance
                const auto gx = static_cast<std::uint32_t>(std::min<std::size_t>(general_count, QUATVK_MAX_GROUPS));
                const auto gy = static_cast<std::uint32_t>((general_count + gx - 1) / gx);
                dispatch(*set.levels, general, general_count, 0, gx, gy, 1, gx);
            } else {  // a dispatch per depth level
                const auto gy = static_cast<std::uint32_t>(std::min<std::size_t>(general_count, QUATVK_MAX_GROUPS));
                const auto gz = static_cast<std::uint32_t>((general_count + gy - 1) / gy);
                for (std::uint32_t d = 0; d < set.level_width.size(); ++d) {
                    if (d > 0) f.cmd->barrier();
                    dispatch(*set.level, general, general_count, d, (set.level_width[d] + kLocalSize - 1) / kLocalSize,
                             gy, gz, 0);
                }
            }
        }
    }
    return dispatches;
}

}  // namespace detail

namespace {

// GPU-driven input: after a barrier from the caller's writes, one dispatch of the general (serial)
// path over `capacity` records per page of the set, the count and every record read and checked
// on the GPU (shaders/anim_sample.glsl, QUATVK_ANIM_FLAG_GPU_INPUT); each page's dispatch poses
// the records of its clips.
void record_gpu_sampling(Frame::Impl& f, const vulkan::GpuInstances& in, bool hierarchy,
                         const detail::SamplingOutputs& out) {
    static_assert(sizeof(Instance) == 16 && offsetof(Instance, clip) == 4 && offsetof(Instance, time) == 8 &&
                      offsetof(Instance, wrap) == 12 && static_cast<int>(WrapMode::clamp) == 0 &&
                      static_cast<int>(WrapMode::loop) == 1,
                  "GPU-driven instance records are anim::Instance as laid out in C++ (vulkan.hpp)");
    AnimationEngine::Impl& e = f.engine;
    gpu::Buffer& records = f.borrow(in.instances.buffer, in.instances.offset + in.capacity * 16);
    gpu::Buffer& count = f.borrow(in.count.buffer, in.count.offset + 4);
    f.cmd->barrier_after_caller_writes();
    std::uint32_t gx = 0, gy = 0;
    per_instance_groups(in.capacity, gx, gy);
    Push push{};
    push.instance_count = static_cast<std::uint32_t>(in.capacity);
    push.groups_x = gx;
    push.flags = QUATVK_ANIM_FLAG_GPU_INPUT | (out.local ? kWriteLocal : 0u);
    push.skeleton_count = static_cast<std::uint32_t>(e.set->skeleton_info.size());
    push.clip_count = static_cast<std::uint32_t>(e.set->clip_info.size());
    push.stride = static_cast<std::uint32_t>(e.set->max_joints);
    gpu::ComputePipeline& p = e.set->serial_pipeline(hierarchy, out.local != nullptr, out.skin != nullptr);
    auto range = [&](const PoseBuffer* b) { return b ? b->data.range() : e.placeholder.range(); };
    const ResidentSet::Impl& set = *e.set;
    for (std::size_t page = 0; page < set.pages.size(); ++page) {
        push.clip_base = set.pages[page].first_clip;
        push.level = set.pages[page].clip_count;
        f.cmd->dispatch(p,
                        {set.resident(p, 0), set.resident(p, 1), set.resident(p, 2), set.resident(p, 3),
                         set.resident(p, 4, page), set.resident(p, 5, page), set.resident(p, 6, page),
                         set.resident(p, 7, page), records.range(in.instances.offset, in.capacity * 16),
                         range(out.local), range(out.model), range(out.skin),
                         set.resident(p, 12, page), set.resident(p, 13, page), count.range(in.count.offset, 4),
                         set.resident(p, 15)},
                        &push, sizeof push, gx, gy);
    }
}

}  // namespace

JobResult Frame::add(const SampleJob& job) {
    Impl& f = *impl_;
    if (JobResult r = validate_sample(job, f.times); !r) return r;
    PoseBuffer& out = *detail::buffer_of(job.output);
    PoseBuffer* weights = detail::buffer_of(job.weights);
    if (&f.engine != out.engine || (weights && &f.engine != weights->engine))
        return JobResult::failure("SampleJob: an output belongs to another engine");
    f.before_job({});
    if (job.gpu_instances)
        record_gpu_sampling(f, *job.gpu_instances, false, {&out, nullptr, nullptr});
    else
        detail::record_sampling(f, job.instances, f.times, out.first_joint, false, {&out, nullptr, nullptr});
    if (weights) {
        detail::record_weights(f, job.instances, f.times, *weights);
        f.wrote(weights);
    }
    f.wrote(&out);
    return {};
}

JobResult Frame::add(const PoseJob& job) {
    Impl& f = *impl_;
    if (JobResult r = validate_pose(job, f.times); !r) return r;
    PoseBuffer& model = *detail::buffer_of(job.model);
    PoseBuffer* skin = detail::buffer_of(job.skinning);
    PoseBuffer* weights = detail::buffer_of(job.weights);
    if (&f.engine != model.engine || (skin && &f.engine != skin->engine) || (weights && &f.engine != weights->engine))
        return JobResult::failure("PoseJob: an output belongs to another engine");
    f.before_job({});
    if (job.gpu_instances)
        record_gpu_sampling(f, *job.gpu_instances, true, {nullptr, &model, skin});
    else
        detail::record_sampling(f, job.instances, f.times, model.first_joint, true, {nullptr, &model, skin});
    if (weights) {
        detail::record_weights(f, job.instances, f.times, *weights);
        f.wrote(weights);
    }
    f.wrote(&model);
    if (skin) f.wrote(skin);
    return {};
}

}  // namespace quatvk::anim
