// AnimationEngine: resident skeleton/clip buffers, per-call instances, one submission.
// Buffer layouts are documented in shaders/anim_sample.glsl.
#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>

#include "anim/engine_impl.hpp"
#include "anim/instance_check.hpp"

#include <cstddef>
#include <string>
#include <cstdint>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>

namespace quatvk::anim {

std::string_view hierarchy_scheme_name(HierarchyScheme s) {
    switch (s) {
        case HierarchyScheme::automatic: return "auto";
        case HierarchyScheme::serial: return "serial";
        case HierarchyScheme::levels: return "levels";
        case HierarchyScheme::dispatch_per_level: return "dispatch-per-level";
    }
    return "?";
}

HierarchyScheme parse_hierarchy_scheme(std::string_view name) {
    for (HierarchyScheme s : {HierarchyScheme::automatic, HierarchyScheme::serial, HierarchyScheme::levels,
                              HierarchyScheme::dispatch_per_level})
        if (name == hierarchy_scheme_name(s)) return s;
    throw InvalidInput("unknown hierarchy scheme '" + std::string(name) +
                       "' (known: auto, serial, levels, dispatch-per-level)");
}

void AnimationEngine::Impl::use(std::shared_ptr<ResidentSet::Impl> resident) {
    if (resident->context != context)
        throw InvalidInput("AnimationEngine: the resident set was uploaded to another Device (" +
                           resident->ctx.info().name + ") than the engine's");
    wait_pending();  // the work in flight reads the set used before
    grid = &resident->grid_pipeline(true, options.write_local, options.int64_access);
    serial = &resident->serial_pipeline(true, options.write_local);
    set = std::move(resident);
}

void AnimationEngine::Impl::sample(std::span<const Instance> in) {
    const auto start = std::chrono::steady_clock::now();
    wait_pending();
    if (!prepare(in)) {  // a frame with nobody to pose: nothing to submit
        view = PoseView{};
        timing = SampleTiming{};
        timing.call_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return;
    }
    const std::size_t n = in.size(), total = batch_joints;
    cmd.begin();
    record(cmd);
    record_downloads(cmd);
    cmd.run();

    view.first_joint = {first_joint.data(), n};
    view.local = options.write_local ? std::span<const Transform>(local.as<Transform>(), total)
                                     : std::span<const Transform>();
    view.model = {model.as<Mat3x4>(), total};
    view.skinning = set->any_bind ? std::span<const Mat3x4>(skin.as<Mat3x4>(), total) : view.model;
    timing.instances = n;
    timing.joints = total;
    timing.device_seconds = cmd.device_seconds();
    timing.call_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void AnimationEngine::Impl::record_downloads(gpu::Commands& c) {
    if (options.write_local) c.download(local);
    c.download(model);
    if (set->any_bind) c.download(skin);
}

bool AnimationEngine::Impl::prepare(std::span<const Instance> in) {
    if (!set) throw InvalidInput("nothing uploaded: call AnimationEngine::upload or use first");
    batch_joints = 0;
    if (in.empty()) return false;
    const std::size_t n = in.size();
    const HierarchyScheme scheme = effective();
    const bool use_grid = scheme == HierarchyScheme::serial && options.grid_fast_path;
    // Instances whose outputs fit one binding (maxStorageBufferRange) form a chunk.
    std::size_t max_joints_per_chunk = ctx.limits().maxStorageBufferRange / kJointBytes;
    if (options.max_joints_per_binding != 0)
        max_joints_per_chunk = std::min(max_joints_per_chunk, options.max_joints_per_binding);
    const std::size_t max_instances_per_chunk = std::size_t(QUATVK_MAX_GROUPS) * kLocalSize * QUATVK_MAX_GROUPS;
    if (first_joint.size() < n) {
        first_joint.resize(n);
        clip_times.resize(n);
    }
    // Pass 1: validate, clamp/wrap the times, lay out the outputs and the chunks.
    chunks.clear();
    Chunk chunk;
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Instance& x = in[i];
        detail::check_instance_indices(i, x, set->skeleton_info.size(), set->clip_info.size());
        const SkeletonInfo& s = set->skeleton_info[x.skeleton];
        const ClipInfo& c = set->clip_info[x.clip];
        detail::check_instance_joints(i, x, c.min_joints, s.joints);
        const float t = detail::instance_time(i, x, c.start, c.end);
        if (chunk.joints + s.joints > max_joints_per_chunk || chunk.count == max_instances_per_chunk) {
            chunks.push_back(chunk);
            chunk = Chunk{i, 0, total, 0, 0};
        }
        clip_times[i] = t;
        first_joint[i] = static_cast<std::uint32_t>(total);
        chunk.count++;
        chunk.joints += s.joints;
        if (use_grid && c.grid) chunk.grid++;
        total += s.joints;
    }
    chunks.push_back(chunk);

    // Pass 2: the instance records, grid-clip instances first in each chunk.
    if (instances.size() < n * 16) instances.resize(n * 16);
    auto* dst = instances.as<glm::uvec4>();
    for (const Chunk& ch : chunks)
        set->write_instance_records(dst + ch.first, in.subspan(ch.first, ch.count), clip_times.data() + ch.first,
                                    first_joint.data() + ch.first, static_cast<std::uint32_t>(ch.joint0), use_grid);

    if (model.size() < total * kJointBytes) model.resize(total * kJointBytes);
    if (options.write_local && local.size() < total * kJointBytes) local.resize(total * kJointBytes);
    if (set->any_bind && skin.size() < total * kJointBytes) skin.resize(total * kJointBytes);
    batch_joints = total;
    return true;
}

void AnimationEngine::Impl::record(gpu::Commands& cmd) {
    const HierarchyScheme scheme = effective();
    const bool write_local = options.write_local;
    std::size_t dispatches = 0;
    cmd.upload(instances);
    const std::uint32_t flags = write_local ? kWriteLocal : 0u;
    for (const Chunk& ch : chunks) {
        const std::size_t out0 = ch.joint0 * kJointBytes, out_bytes = ch.joints * kJointBytes;
        auto out_range = [&](const gpu::Buffer& b, bool used) {
            return used ? b.range(out0, out_bytes) : b.range(0, std::min<std::size_t>(b.size(), 256));
        };
        // Instances [first, first + count) of the instance buffer, through pipeline p.
        auto dispatch = [&](const gpu::ComputePipeline& p, std::size_t first, std::size_t count, std::uint32_t level_,
                            std::uint32_t gx, std::uint32_t gy, std::uint32_t gz, std::uint32_t groups_x) {
            const Push push{static_cast<std::uint32_t>(count), groups_x, level_, flags, 0, 0, 0, 0};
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
            cmd.dispatch(p,
                         {set->resident(p, 0), set->resident(p, 1), set->resident(p, 2), set->resident(p, 3), set->resident(p, 4),
                          set->resident(p, 5), set->resident(p, 6), set->resident(p, 7), instances.range(first * 16, count * 16),
                          out_range(local, write_local), out_range(model, true), out_range(skin, set->any_bind),
                          set->resident(p, 12), set->resident(p, 13), placeholder.range(), set->resident(p, 15)},
                         &push, sizeof push, gx, gy, gz);
            ++dispatches;
        };
        // One invocation per instance, eight per workgroup, rows of at most 65535 workgroups.
        auto per_instance = [&](const gpu::ComputePipeline& p, std::size_t first, std::size_t count) {
            if (count == 0) return;
            const std::size_t groups = (count + kLocalSize - 1) / kLocalSize;
            const std::uint32_t gx = static_cast<std::uint32_t>(std::min<std::size_t>(groups, QUATVK_MAX_GROUPS));
            const std::uint32_t gy = static_cast<std::uint32_t>((groups + gx - 1) / gx);
            dispatch(p, first, count, 0, gx, gy, 1, gx);
        };
        const std::size_t general = ch.first + ch.grid, general_count = ch.count - ch.grid;
        if (scheme == HierarchyScheme::serial) {
            per_instance(*grid, ch.first, ch.grid);
            per_instance(*serial, general, general_count);
        } else if (scheme == HierarchyScheme::levels) {
            const std::uint32_t gx = static_cast<std::uint32_t>(std::min<std::size_t>(general_count, QUATVK_MAX_GROUPS));
            const std::uint32_t gy = static_cast<std::uint32_t>((general_count + gx - 1) / gx);
            dispatch(*set->levels, general, general_count, 0, gx, gy, 1, gx);
        } else {
            const std::uint32_t gy = static_cast<std::uint32_t>(std::min<std::size_t>(general_count, QUATVK_MAX_GROUPS));
            const std::uint32_t gz = static_cast<std::uint32_t>((general_count + gy - 1) / gy);
            for (std::uint32_t d = 0; d < set->level_width.size(); ++d) {
                if (d > 0) cmd.barrier();
                dispatch(*set->level, general, general_count, d, (set->level_width[d] + kLocalSize - 1) / kLocalSize, gy, gz, 0);
            }
        }
    }
    timing.dispatches = dispatches;
}

AnimationEngine::AnimationEngine(const AnimationEngineOptions& options)
    : AnimationEngine(Device(options.context), options) {}
AnimationEngine::AnimationEngine(const Device& device, const AnimationEngineOptions& options)
    : impl_(std::make_unique<Impl>(device, options)) {}
AnimationEngine::~AnimationEngine() = default;

AnimationEngine::AnimationEngine(const ResidentSet& set, const AnimationEngineOptions& options)
    : AnimationEngine(set.device(), options) {
    use(set);
}

void AnimationEngine::upload(const AnimationSet& set) { upload(build(set)); }
void AnimationEngine::upload(const GpuAnimationSet& set) {
    // A set of the engine's own; the one used before stays in use when this one is refused.
    impl_->use(std::make_shared<ResidentSet::Impl>(
        Device(impl_->context), set, ResidentSetOptions{impl_->options.max_set_buffer_bytes, impl_->options.texel_reads}));
}
void AnimationEngine::use(const ResidentSet& set) { impl_->use(set.impl_); }
ResidentSet AnimationEngine::resident_set() const {
    if (!impl_->set) throw InvalidInput("nothing uploaded: call AnimationEngine::upload or use first");
    return ResidentSet(impl_->set);
}

const PoseView& AnimationEngine::sample(std::span<const Instance> instances) {
    impl_->sample(instances);
    return impl_->view;
}

void AnimationEngine::sample(std::span<const Instance> instances, PoseBatch& out) {
    impl_->sample(instances);
    // As to_pose_batch, with the engine's own record of which skeletons have inverse binds.
    out.first_joint.assign(impl_->view.first_joint.begin(), impl_->view.first_joint.end());
    out.model.assign(impl_->view.model.begin(), impl_->view.model.end());
    out.local.assign(impl_->view.local.begin(), impl_->view.local.end());
    out.skinning = out.model;
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const SkeletonInfo& s = impl_->set->skeleton_info[instances[i].skeleton];
        if (!s.has_bind) continue;
        std::copy_n(impl_->view.skinning.begin() + out.first_joint[i], s.joints, out.skinning.begin() + out.first_joint[i]);
    }
}

void AnimationEngine::to_pose_batch(const PoseView& view, const AnimationSet& set, std::span<const Instance> instances,
                                    PoseBatch& out) {
    out.first_joint.assign(view.first_joint.begin(), view.first_joint.end());
    out.model.assign(view.model.begin(), view.model.end());
    out.local.assign(view.local.begin(), view.local.end());
    out.skinning = out.model;
    for (std::size_t i = 0; i < instances.size() && i < out.first_joint.size(); ++i) {
        const Skeleton& s = set.skeletons.at(instances[i].skeleton);
        if (s.inverse_bind.empty()) continue;
        std::copy_n(view.skinning.begin() + out.first_joint[i], s.joint_count(), out.skinning.begin() + out.first_joint[i]);
    }
}

void AnimationEngine::set_scheme(HierarchyScheme scheme) { impl_->options.scheme = scheme; }
HierarchyScheme AnimationEngine::scheme() const { return impl_->options.scheme; }
HierarchyScheme AnimationEngine::effective_scheme() const { return impl_->effective(); }
SampleTiming AnimationEngine::last_timing() const { return impl_->timing; }
const DeviceInfo& AnimationEngine::device() const { return impl_->ctx.info(); }
Device AnimationEngine::shared_device() const { return Device(impl_->context); }
bool AnimationEngine::device_lost() const { return impl_->context->lost(); }
bool AnimationEngine::validation_enabled() const { return impl_->ctx.validation_enabled(); }

}  // namespace quatvk::anim
