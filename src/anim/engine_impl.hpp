// AnimationEngine's internals, shared by the fused sampler (gpu_sampler.cpp) and the stage jobs
// (jobs.cpp): the resident buffers of the uploaded set, the pipelines and their variants.
// Internal header.
#pragma once

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>

#include "gpu/compute.hpp"

#include <quatvk_shaders.hpp>  // the embedded SPIR-V (cmake/EmbedShaders.cmake)

#include "shared.h"  // shaders/shared.h: bindings, push layout, flags, specialization ids

#include <algorithm>
#include <compare>
#include <cstring>
#include <map>
#include <memory>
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
        return spec;
    }
};

// What a set needs of anim_pose_grid.comp (or anim_pose_grid64.comp where int64).
struct GridVariant {
    bool write_local = true, has_bind = true, has_scale = true, int64 = false;
    std::uint32_t slerp_terms = 8;
    bool hierarchy = true;  // false: local transforms only (SampleJob)
    bool quantized_rotations = false, quantized_vectors = false;  // the set's grid key formats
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
        return spec;
    }
};

// One chunk of a batch: instances [first, first + count), output joints [joint0, joint0 + joints);
// its first `grid` instance records are grid-clip instances.
struct Chunk {
    std::size_t first = 0, count = 0, joint0 = 0, joints = 0, grid = 0;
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

struct AnimationEngine::Impl {
    std::shared_ptr<gpu::Context> context;  // shared with other engines on the same Device
    gpu::Context& ctx;
    gpu::ComputePipeline levels, level;
    // anim_pose_serial variants, made by upload() for the set it uploads, kept for later uploads.
    std::map<SerialVariant, std::unique_ptr<gpu::ComputePipeline>> serial_variants;
    gpu::ComputePipeline* serial = nullptr;
    // anim_pose_grid variants, made by upload() for the set it uploads, kept for later uploads.
    std::map<GridVariant, std::unique_ptr<gpu::ComputePipeline>> grid_variants;
    gpu::ComputePipeline* grid = nullptr;
    gpu::Buffer skeletons, joints, binds, level_lists, clips, tracks, times, values, grid_joints, packed;
    gpu::Buffer instances, local, model, skin;
    gpu::Commands cmd;
    std::unique_ptr<gpu::Commands> external_cmd;  // recording into the caller's command buffers
    AnimationEngineOptions options;
    std::vector<SkeletonInfo> skeleton_info;
    std::vector<ClipInfo> clip_info;
    std::vector<std::uint32_t> level_width;  // per depth level: widest over the skeletons
    bool uploaded = false;
    bool any_bind = false;
    std::vector<std::uint32_t> first_joint;
    std::vector<float> clip_times;  // per instance, after clamping / wrapping
    std::vector<Chunk> chunks;
    PoseView view;
    SampleTiming timing;
    std::size_t batch_joints = 0;  // output joints of the last prepared batch
    // The stages (jobs.cpp): pipelines made on first use, the set's features for the sample
    // stage's variants, and the upload a pose buffer was made for.
    PipelineFeatures features;
    std::uint64_t generation = 0;  // counts uploads
    std::unique_ptr<gpu::ComputePipeline> blend, local_to_model, skin_stage;
    gpu::Buffer placeholder;  // bound where a stage has a binding it does not read
    // The uploaded set's grid and serial reads go through texel buffers (options.texel_reads, the
    // device supports them, every resident buffer within maxTexelBufferElements).
    bool texel_reads = false;
    // The resident bindings 0..7, 12 and 13 of a dispatch of p (the instance and output bindings
    // are the caller's), in binding order.
    gpu::Buffer::Range resident(const gpu::ComputePipeline& p, std::uint32_t binding) const {
        const gpu::Buffer* b[] = {&skeletons, &joints, &binds, &level_lists, &clips, &tracks, &times, &values,
                                  nullptr,    nullptr, nullptr, nullptr,     &grid_joints, &packed};
        return resident_range(p, binding, *b[binding]);
    }

    // The sampling pipelines of the uploaded set, with or without the hierarchy.
    gpu::ComputePipeline& serial_pipeline(bool hierarchy, bool write_local);
    gpu::ComputePipeline& grid_pipeline(bool hierarchy, bool write_local);

    Impl(const Device& device, const AnimationEngineOptions& o)
        : context(device.context()),
          ctx(*context),
          levels(ctx, gpu::spirv(quatvk_spv_anim_pose_levels, quatvk_spv_anim_pose_levels_words),
                 {.buffers = kBuffers, .push_constant_bytes = sizeof(Push)}),
          level(ctx, gpu::spirv(quatvk_spv_anim_pose_level, quatvk_spv_anim_pose_level_words),
                {.buffers = kBuffers, .push_constant_bytes = sizeof(Push)}),
          skeletons(ctx), joints(ctx), binds(ctx), level_lists(ctx), clips(ctx), tracks(ctx), times(ctx),
          values(ctx), grid_joints(ctx), packed(ctx), instances(ctx), local(ctx), model(ctx), skin(ctx), cmd(ctx), options(o),
          placeholder(ctx) {
        for (gpu::Buffer* b : {&instances, &local, &model, &skin, &placeholder}) b->resize(256);
    }

    HierarchyScheme effective() const {
        return options.scheme == HierarchyScheme::automatic ? HierarchyScheme::serial : options.scheme;
    }

    void upload(const GpuAnimationSet& set);
    void sample(std::span<const Instance> in);
    // The parts of a frame: prepare() validates and writes the instances and sizes the outputs
    // (false for an empty batch), record() records the instance upload and every dispatch.
    bool prepare(std::span<const Instance> in);
    void record(gpu::Commands& c);
    void record_downloads(gpu::Commands& c);
    void wait_pending() {
        if (cmd.pending()) cmd.wait();
    }
};


}  // namespace quatvk::anim
