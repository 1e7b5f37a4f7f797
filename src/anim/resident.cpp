// ResidentSet: a built set's buffers on one device, written once, and the pipelines that sample
// it, made once per variant and shared by every engine over the set.
#include <quatvk/anim_resident.hpp>

#include "anim/engine_impl.hpp"

#include <atomic>
#include <bit>

namespace quatvk::anim {

namespace {
std::atomic<std::uint64_t> next_set_id{1};
}

ResidentSet::Impl::Impl(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options)
    : context(device.context()),
      ctx(*context),
      skeletons(ctx), joints(ctx), binds(ctx), level_lists(ctx), clips(ctx), tracks(ctx), times(ctx), values(ctx),
      grid_joints(ctx), packed(ctx), clip_ranges(ctx), id(next_set_id++) {
    // Refused before anything is allocated.
    const std::size_t device_limit = ctx.limits().maxStorageBufferRange;
    const std::size_t limit =
        options.max_set_buffer_bytes ? std::min(options.max_set_buffer_bytes, device_limit) : device_limit;
    auto fits = [&](const char* what, std::size_t bytes) {
        if (bytes > limit)
            throw InvalidInput("animation set too large for the GPU: its " + std::string(what) + " need " +
                               std::to_string(bytes) + " bytes in one buffer, over the " + std::to_string(limit) +
                               " bytes one binding may cover (" +
                               (limit < device_limit ? std::string("max_set_buffer_bytes")
                                                     : "maxStorageBufferRange of " + ctx.info().name) +
                               "): split its clips into several sets");
    };
    fits("key values", set.values.size() * sizeof(glm::vec4));
    fits("key times", set.times.size() * sizeof(float));
    fits("joint records", set.joints.size() * sizeof(GpuJoint));
    fits("track records", set.tracks.size() * sizeof(glm::uvec4));
    fits("grid joint records", set.grid_joints.size() * sizeof(glm::uvec4));
    fits("quantized keys", set.packed.size() * sizeof(std::uint32_t));
    write(skeletons, set.skeletons);
    write(joints, set.joints);
    write(binds, set.binds);
    write(level_lists, set.levels);
    write(clips, set.clips);
    write(tracks, set.tracks);
    write(times, set.times);
    write(values, set.values);
    write(grid_joints, set.grid_joints);
    write(packed, set.packed);
    features = set.features;
    skeleton_info = set.skeleton_summaries;
    clip_info = set.clip_summaries;
    level_width = set.level_width;
    any_bind = set.features.has_bind;
    std::vector<glm::vec4> ranges;
    for (const ClipInfo& c : clip_info)
        ranges.emplace_back(c.start, c.end, std::bit_cast<float>(static_cast<std::uint32_t>(c.min_joints)), 0.0f);
    write(clip_ranges, ranges);
    for (const SkeletonInfo& sk : skeleton_info) max_joints = std::max<std::size_t>(max_joints, sk.joints);
    // Texel reads where the device has them and every view stays within maxTexelBufferElements.
    const std::size_t max_texels = ctx.limits().maxTexelBufferElements;
    texel_reads = options.texel_reads && ctx.texel_reads() && std::max(packed.size(), times.size()) / 4 <= max_texels &&
                  std::max({joints.size(), binds.size(), tracks.size(), values.size(), grid_joints.size()}) / 16 <= max_texels;
    if (texel_reads) {  // made now, so that dispatches on several threads only look them up
        for (std::uint32_t binding = 0; binding < QUATVK_ANIM_BINDINGS; ++binding)
            if (kAnimTexelBindings >> binding & 1u) {
                const gpu::Buffer& b = *resident_buffer(binding);
                b.view(anim_texel_format(binding), 0, b.size());
            }
    }
    const gpu::PipelineDesc hierarchy_desc{.buffers = kBuffers, .push_constant_bytes = sizeof(Push)};
    levels = std::make_unique<gpu::ComputePipeline>(
        ctx, gpu::spirv(quatvk_spv_anim_pose_levels, quatvk_spv_anim_pose_levels_words), hierarchy_desc);
    level = std::make_unique<gpu::ComputePipeline>(
        ctx, gpu::spirv(quatvk_spv_anim_pose_level, quatvk_spv_anim_pose_level_words), hierarchy_desc);
    gpu::Commands cmd(ctx);
    cmd.begin();
    for (gpu::Buffer* buffer :
         {&skeletons, &joints, &binds, &level_lists, &clips, &tracks, &times, &values, &grid_joints, &packed, &clip_ranges})
        cmd.upload(*buffer);
    cmd.run();
}

std::size_t ResidentSet::Impl::device_bytes() const {
    std::size_t bytes = 0;
    for (const gpu::Buffer* b :
         {&skeletons, &joints, &binds, &level_lists, &clips, &tracks, &times, &values, &grid_joints, &packed, &clip_ranges})
        bytes += b->size();
    return bytes;
}

gpu::ComputePipeline& ResidentSet::Impl::grid_pipeline(bool hierarchy, bool write_local, bool int64_access,
                                                       bool write_skin) {
    // 64-bit buffer accesses where the device has shaderInt64 (anim_pose_grid64; same results).
    const PipelineFeatures& f = features;
    const GridVariant gv{write_local, f.has_bind && write_skin, f.scale_used, ctx.shader_int64() && int64_access,
                         f.slerp_terms, hierarchy, f.quantized_rotations, f.quantized_vectors, texel_reads};
    std::lock_guard lock(pipelines_mutex);
    auto& variant = grid_variants[gv];
    if (!variant) {
        static const gpu::ShaderBuilds builds{
            gpu::spirv(quatvk_spv_anim_pose_grid, quatvk_spv_anim_pose_grid_words),
            gpu::spirv(quatvk_spv_anim_pose_grid64, quatvk_spv_anim_pose_grid64_words),
            gpu::spirv(quatvk_spv_anim_pose_grid_texel, quatvk_spv_anim_pose_grid_texel_words),
            gpu::spirv(quatvk_spv_anim_pose_grid_texel64, quatvk_spv_anim_pose_grid_texel64_words)};
        const auto code = builds.pick(gv.texel, gv.int64);
        variant = std::make_unique<gpu::ComputePipeline>(
            ctx, code,
            gpu::PipelineDesc{.buffers = kBuffers, .push_constant_bytes = sizeof(Push), .specialization = gv.specialization(),
                              .texel_bindings = gv.texel ? kAnimTexelBindings : 0u});
    }
    return *variant;
}

gpu::ComputePipeline& ResidentSet::Impl::serial_pipeline(bool hierarchy, bool write_local, bool write_skin) {
    const PipelineFeatures& f = features;
    const SerialVariant sv{write_local, f.has_bind && write_skin, f.has_step, f.has_cubic, f.has_search, f.has_scale,
                           f.slerp_terms, hierarchy, f.has_quantized, texel_reads};
    std::lock_guard lock(pipelines_mutex);
    auto& variant = serial_variants[sv];
    if (!variant)
        variant = std::make_unique<gpu::ComputePipeline>(
            ctx,
            gpu::ShaderBuilds{gpu::spirv(quatvk_spv_anim_pose_serial, quatvk_spv_anim_pose_serial_words), {},
                              gpu::spirv(quatvk_spv_anim_pose_serial_texel, quatvk_spv_anim_pose_serial_texel_words), {}}
                .pick(sv.texel, false),
            gpu::PipelineDesc{.buffers = kBuffers, .push_constant_bytes = sizeof(Push), .specialization = sv.specialization(),
                              .texel_bindings = sv.texel ? kAnimTexelBindings : 0u});
    return *variant;
}

gpu::ComputePipeline& ResidentSet::Impl::pipeline(std::unique_ptr<gpu::ComputePipeline>& slot,
                                                  std::span<const std::uint32_t> code, const gpu::PipelineDesc& desc) {
    std::lock_guard lock(pipelines_mutex);
    if (!slot) slot = std::make_unique<gpu::ComputePipeline>(ctx, code, desc);
    return *slot;
}

ResidentSet::ResidentSet(const Device& device, const GpuAnimationSet& set, const ResidentSetOptions& options)
    : impl_(std::make_shared<Impl>(device, set, options)) {}
ResidentSet::ResidentSet(const Device& device, const AnimationSet& set, const ResidentSetOptions& options)
    : ResidentSet(device, build(set), options) {}
ResidentSet::ResidentSet(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::size_t ResidentSet::device_bytes() const { return impl_->device_bytes(); }
std::size_t ResidentSet::skeleton_count() const { return impl_->skeleton_info.size(); }
std::size_t ResidentSet::clip_count() const { return impl_->clip_info.size(); }
Device ResidentSet::device() const { return Device(impl_->context); }

}  // namespace quatvk::anim
