// The one recorder of sampling that the sample and pose jobs (sample_job.cpp, pose_job.cpp) and
// AnimationEngine::sample() share, with the checks of their instances: host instances chunked by
// output binding and page, or GPU-driven input (quatvk/vulkan.hpp GpuInstances).
#include <quatvk/vulkan.hpp>  // GpuInstances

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

JobResult check_input(const std::string& job, std::span<const Instance> instances, const vulkan::GpuInstances* gpu,
                      const PoseBuffer& out, std::vector<float>& times) {
    if (!gpu) return check_instances(job, instances, out, times);
    if (!instances.empty()) return fail(job, "both instances and gpu_instances are given (one input)");
    return check_gpu_instances(job, *gpu, out);
}

std::size_t record_sampling(FrameRecorder& f, std::span<const Instance> in, std::span<const float> times,
                            std::span<const std::uint32_t> first_joint, bool hierarchy, const SamplingOutputs& out) {
    AnimationEngine::Impl& e = f.engine;
    const ResidentSet::Impl& set = *e.set;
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
                const std::size_t r0 = (ch.first + first) * sizeof(glm::uvec4);
                gpu::Bindings b;
                set.bind_resident(b, p, page);
                b.set(QUATVK_ANIM_BINDING_INSTANCES, records.range(r0, count * sizeof(glm::uvec4)))
                    .set(QUATVK_ANIM_BINDING_LOCAL, range(out.local))
                    .set(QUATVK_ANIM_BINDING_MODEL, range(out.model))
                    .set(QUATVK_ANIM_BINDING_SKIN, range(out.skin))
                    .set(QUATVK_ANIM_BINDING_COUNT, e.read_placeholder.range());
                f.cmd->dispatch(p, b, &push, sizeof push, gx, gy, gz);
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
                dispatch(e.ctx.pipeline(QUATVK_SHADER(anim_pose_levels), {}), general, general_count, 0, gx, gy, 1, gx);
            } else {  // a dispatch per depth level
                const auto gy = static_cast<std::uint32_t>(std::min<std::size_t>(general_count, QUATVK_MAX_GROUPS));
                const auto gz = static_cast<std::uint32_t>((general_count + gy - 1) / gy);
                for (std::uint32_t d = 0; d < set.level_width.size(); ++d) {
                    if (d > 0) f.cmd->barrier();
                    dispatch(e.ctx.pipeline(QUATVK_SHADER(anim_pose_level), {}), general, general_count, d, (set.level_width[d] + kLocalSize - 1) / kLocalSize,
                             gy, gz, 0);
                }
            }
        }
    }
    return dispatches;
}


// GPU-driven input: after a barrier from the caller's writes, one dispatch of the general (serial)
// path over `capacity` records per page of the set, the count and every record read and checked
// on the GPU (shaders/anim_sample.glsl, QUATVK_ANIM_FLAG_GPU_INPUT); each page's dispatch poses
// the records of its clips.
void record_gpu_sampling(FrameRecorder& f, const vulkan::GpuInstances& in, bool hierarchy,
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
        gpu::Bindings b;
        set.bind_resident(b, p, page);
        b.set(QUATVK_ANIM_BINDING_INSTANCES, records.range(in.instances.offset, in.capacity * 16))
            .set(QUATVK_ANIM_BINDING_LOCAL, range(out.local))
            .set(QUATVK_ANIM_BINDING_MODEL, range(out.model))
            .set(QUATVK_ANIM_BINDING_SKIN, range(out.skin))
            .set(QUATVK_ANIM_BINDING_COUNT, count.range(in.count.offset, 4));
        f.cmd->dispatch(p, b,
                        &push, sizeof push, gx, gy);
    }
}

}  // namespace detail

}  // namespace quatvk::anim
