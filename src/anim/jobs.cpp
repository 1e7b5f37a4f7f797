// The animation stages (quatvk/anim_jobs.hpp): pose buffers, the jobs' validation, and Frame,
// which records each job's dispatch into one command buffer with a barrier between jobs.
#include <quatvk/anim_jobs.hpp>
#include <quatvk/vulkan.hpp>  // GpuInstances (GPU-driven PoseJob)

#include "anim/engine_impl.hpp"
#include "anim/instance_check.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace quatvk::anim {


namespace {

using detail::PoseBuffer;

JobResult fail(const std::string& job, const std::string& why) { return JobResult::failure(job + ": " + why); }

constexpr std::uint32_t kSlotSkeleton = ~0u;  // a slot layout's skeleton: the GPU's choice

// `layout`'s skeletons, or with `slots` (layout empty) that many slots of the largest skeleton.
std::unique_ptr<PoseBuffer> make_buffer(AnimationEngine::Impl& e, std::span<const Instance> layout,
                                        std::size_t slots = 0) {
    if (!e.set) throw InvalidInput("pose buffers: nothing uploaded: call AnimationEngine::upload or use first");
    auto b = std::make_unique<PoseBuffer>(e);
    const std::size_t n = slots ? slots : layout.size();
    b->slots = slots != 0;
    b->first_joint.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!b->slots && layout[i].skeleton >= e.set->skeleton_info.size())
            throw InvalidInput("pose buffers: instance " + std::to_string(i) + ": skeleton " +
                               std::to_string(layout[i].skeleton) + " out of range (" +
                               std::to_string(e.set->skeleton_info.size()) + " skeletons)");
        b->first_joint.push_back(static_cast<std::uint32_t>(b->joints));
        b->skeletons.push_back(b->slots ? kSlotSkeleton : layout[i].skeleton);
        b->joints += b->slots ? e.set->max_joints : e.set->skeleton_info[layout[i].skeleton].joints;
    }
    const std::size_t bytes = b->joints * kJointBytes;
    if (bytes > e.ctx.limits().maxStorageBufferRange || b->joints >= (std::size_t(1) << 31))
        throw InvalidInput("pose buffers: " + std::to_string(b->joints) + " joints (" + std::to_string(bytes) +
                           " bytes) are more than one storage binding of this device covers (" +
                           std::to_string(e.ctx.limits().maxStorageBufferRange) + "): split the batch");
    b->data.resize(bytes);
    b->records.resize(std::max<std::size_t>(1, n) * sizeof(glm::uvec4));
    auto* r = b->records.as<glm::uvec4>();
    for (std::size_t i = 0; i < n; ++i) r[i] = glm::uvec4(b->skeletons[i], 0, 0, b->first_joint[i]);
    // Identity transforms / matrices until something writes them (never garbage).
    auto* v = b->data.as<glm::vec4>();
    for (std::size_t j = 0; j < b->joints; ++j) {
        v[3 * j] = glm::vec4(0, 0, 0, 1);
        v[3 * j + 1] = glm::vec4(0);
        v[3 * j + 2] = glm::vec4(1, 1, 1, 0);
    }
    return b;
}

// Common checks of a pose argument; a slot layout only where `slots` (a GPU-driven PoseJob's).
JobResult check_pose(const std::string& job, const char* what, const PoseBuffer* p, bool slots = false) {
    if (!p) return fail(job, std::string(what) + " is missing (null, or a pose buffer made by default)");
    if (p->set_id != p->engine->set->id)
        return fail(job, std::string(what) + " was made before the engine's last upload() or use(): make it again");
    if (p->slots != slots)
        return fail(job, std::string(what) + (slots ? " is not a slot layout (make_model_slots): GPU-driven input "
                                                      "writes instance i at i × the largest skeleton's joints"
                                                    : " is a slot layout (make_model_slots), whose skeletons only "
                                                      "the GPU knows: only a GPU-driven PoseJob writes it"));
    return {};
}

bool finite_nonnegative(float w) { return std::isfinite(w) && w >= 0.0f; }

JobResult check_layer(const std::string& job, const std::string& name, const BlendLayer& l, const PoseBuffer& out,
                      const PoseBuffer* shared) {
    const PoseBuffer* p = l.pose ? ::quatvk::detail::ImplAccess::pose(*l.pose) : nullptr;
    if (JobResult r = check_pose(job, name.c_str(), p); !r) return r;
    if (p->engine != out.engine) return fail(job, name + " belongs to another engine");
    if (shared && p != shared)
        return fail(job, name + " reads another LocalPoses than the first layer of its kind: all layers of a kind "
                         "read one LocalPoses (sub-ranges by first_instance)");
    if (p == &out) return fail(job, name + " is the output: blend into another LocalPoses");
    const std::size_t n = out.skeletons.size();
    if (l.first_instance > p->skeletons.size() || p->skeletons.size() - l.first_instance < n)
        return fail(job, name + ": instances [" + std::to_string(l.first_instance) + ", " +
                             std::to_string(l.first_instance + n) + ") of a pose of " +
                             std::to_string(p->skeletons.size()) + " instances");
    for (std::size_t i = 0; i < n; ++i)
        if (p->skeletons[l.first_instance + i] != out.skeletons[i])
            return fail(job, name + ": instance " + std::to_string(i) + " has skeleton " +
                                 std::to_string(p->skeletons[l.first_instance + i]) + ", the output's has " +
                                 std::to_string(out.skeletons[i]));
    if (l.weights.size() != n)
        return fail(job, name + ": " + std::to_string(l.weights.size()) + " weights for " + std::to_string(n) +
                             " instances");
    for (std::size_t i = 0; i < n; ++i)
        if (!finite_nonnegative(l.weights[i]))
            return fail(job, name + ": weight " + std::to_string(i) + " is " + std::to_string(l.weights[i]) +
                                 " (weights are finite and ≥ 0)");
    if (!l.joint_weights.empty()) {
        if (l.joint_weights.size() != out.joints)
            return fail(job, name + ": " + std::to_string(l.joint_weights.size()) + " joint weights for " +
                                 std::to_string(out.joints) + " output joints");
        for (std::size_t j = 0; j < l.joint_weights.size(); ++j)
            if (!finite_nonnegative(l.joint_weights[j]))
                return fail(job, name + ": joint weight " + std::to_string(j) + " is " +
                                     std::to_string(l.joint_weights[j]) + " (weights are finite and ≥ 0)");
    }
    return {};
}

// One invocation per instance, eight per workgroup, rows of at most 65535 workgroups.
void per_instance_groups(std::size_t n, std::uint32_t& gx, std::uint32_t& gy) {
    const std::size_t groups = std::max<std::size_t>(1, (n + QUATVK_STAGE_LOCAL_SIZE - 1) / QUATVK_STAGE_LOCAL_SIZE);
    gx = static_cast<std::uint32_t>(std::min<std::size_t>(groups, QUATVK_MAX_GROUPS));
    gy = static_cast<std::uint32_t>((groups + gx - 1) / gx);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Pose buffers
// ---------------------------------------------------------------------------------------------
#define QUATVK_POSES_COMMON(Type)                                                                                \
    Type::Type() = default;                                                                                      \
    Type::~Type() = default;                                                                                     \
    Type::Type(Type&&) noexcept = default;                                                                       \
    Type& Type::operator=(Type&&) noexcept = default;                                                            \
    std::size_t Type::instances() const { return buffer_ ? buffer_->skeletons.size() : 0; }                     \
    std::size_t Type::joints() const { return buffer_ ? buffer_->joints : 0; }                                  \
    std::span<const std::uint32_t> Type::first_joint() const {                                                  \
        return buffer_ ? std::span<const std::uint32_t>(buffer_->first_joint) : std::span<const std::uint32_t>(); \
    }                                                                                                            \
    std::span<const std::uint32_t> Type::skeletons() const {                                                    \
        return buffer_ ? std::span<const std::uint32_t>(buffer_->skeletons) : std::span<const std::uint32_t>();   \
    }
QUATVK_POSES_COMMON(LocalPoses)
QUATVK_POSES_COMMON(ModelPoses)
#undef QUATVK_POSES_COMMON

std::span<Transform> LocalPoses::transforms() {
    return buffer_ ? std::span<Transform>(buffer_->data.as<Transform>(), buffer_->joints) : std::span<Transform>();
}
std::span<const Transform> LocalPoses::transforms() const {
    return buffer_ ? std::span<const Transform>(buffer_->data.as<Transform>(), buffer_->joints)
                   : std::span<const Transform>();
}
std::span<Mat3x4> ModelPoses::matrices() {
    return buffer_ ? std::span<Mat3x4>(buffer_->data.as<Mat3x4>(), buffer_->joints) : std::span<Mat3x4>();
}
std::span<const Mat3x4> ModelPoses::matrices() const {
    return buffer_ ? std::span<const Mat3x4>(buffer_->data.as<Mat3x4>(), buffer_->joints) : std::span<const Mat3x4>();
}

LocalPoses AnimationEngine::make_local_poses(std::span<const Instance> layout) {
    LocalPoses p;
    p.buffer_ = make_buffer(*impl_, layout);
    return p;
}
ModelPoses AnimationEngine::make_model_poses(std::span<const Instance> layout) {
    ModelPoses p;
    p.buffer_ = make_buffer(*impl_, layout);
    return p;
}
ModelPoses AnimationEngine::make_model_slots(std::size_t capacity) {
    if (capacity == 0) throw InvalidInput("make_model_slots: capacity 0 (at least one slot)");
    ModelPoses p;
    p.buffer_ = make_buffer(*impl_, {}, capacity);
    return p;
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------
// The instances of a sample or pose job against the output's layout, checked as sample() checks them.
JobResult check_instances(const std::string& job, std::span<const Instance> instances, const PoseBuffer& out) {
    if (instances.size() != out.skeletons.size())
        return fail(job, std::to_string(instances.size()) + " instances for an output of " +
                             std::to_string(out.skeletons.size()));
    const AnimationEngine::Impl& e = *out.engine;
    try {
        for (std::size_t i = 0; i < instances.size(); ++i) {
            const Instance& x = instances[i];
            if (x.skeleton != out.skeletons[i])
                return fail(job, "instance " + std::to_string(i) + " has skeleton " + std::to_string(x.skeleton) +
                                     ", the output's layout has " + std::to_string(out.skeletons[i]));
            anim::detail::check_instance_indices(i, x, e.set->skeleton_info.size(), e.set->clip_info.size());
            anim::detail::check_instance_joints(i, x, e.set->clip_info[x.clip].min_joints, e.set->skeleton_info[x.skeleton].joints);
            anim::detail::instance_time(i, x, e.set->clip_info[x.clip].start, e.set->clip_info[x.clip].end);
        }
    } catch (const InvalidInput& err) {
        return fail(job, err.what());
    }
    return {};
}

JobResult SampleJob::validate() const {
    const std::string job = "SampleJob";
    const PoseBuffer* out = output ? ::quatvk::detail::ImplAccess::pose(*output) : nullptr;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    return check_instances(job, instances, *out);
}

// GPU-driven input's buffers: ranges long enough and aligned, for a slot layout of ≥ capacity.
JobResult check_gpu_instances(const std::string& job, const vulkan::GpuInstances& in, const PoseBuffer& out) {
    const auto& lim = out.engine->ctx.limits();
    if (in.capacity == 0) return fail(job, "gpu_instances has capacity 0");
    if (in.capacity > out.skeletons.size())
        return fail(job, "gpu_instances has capacity " + std::to_string(in.capacity) + ", the model's slot layout " +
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

JobResult PoseJob::validate() const {
    const std::string job = "PoseJob";
    const bool gpu = gpu_instances != nullptr;
    const PoseBuffer* out = model ? ::quatvk::detail::ImplAccess::pose(*model) : nullptr;
    if (JobResult r = check_pose(job, "model", out, gpu); !r) return r;
    if (skinning) {
        const PoseBuffer* s = ::quatvk::detail::ImplAccess::pose(*skinning);
        if (JobResult r = check_pose(job, "skinning", s, gpu); !r) return r;
        if (s == out) return fail(job, "model and skinning are the same buffer");
        if (s->skeletons != out->skeletons) return fail(job, "model and skinning have different layouts (skeletons per instance)");
    }
    if (!gpu) return check_instances(job, instances, *out);
    if (!instances.empty()) return fail(job, "both instances and gpu_instances are given (one input)");
    return check_gpu_instances(job, *gpu_instances, *out);
}

JobResult BlendJob::validate() const {
    const std::string job = "BlendJob";
    const PoseBuffer* out = output ? ::quatvk::detail::ImplAccess::pose(*output) : nullptr;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    if (layers.empty()) return fail(job, "no layers (at least one normal layer blends)");
    if (layers.size() > QUATVK_MAX_BLEND_LAYERS || additive.size() > QUATVK_MAX_BLEND_LAYERS)
        return fail(job, std::to_string(layers.size()) + " layers and " + std::to_string(additive.size()) +
                             " additive layers: at most " + std::to_string(QUATVK_MAX_BLEND_LAYERS) + " of each");
    if (!std::isfinite(threshold) || !(threshold > 0.0f))
        return fail(job, "threshold " + std::to_string(threshold) + " (it must be finite and > 0)");
    const PoseBuffer* first = nullptr;
    for (std::size_t l = 0; l < layers.size(); ++l) {
        if (JobResult r = check_layer(job, "layer " + std::to_string(l), layers[l], *out, first); !r) return r;
        first = ::quatvk::detail::ImplAccess::pose(*layers[l].pose);
    }
    first = nullptr;
    for (std::size_t a = 0; a < additive.size(); ++a) {
        if (JobResult r = check_layer(job, "additive layer " + std::to_string(a), additive[a], *out, first); !r)
            return r;
        first = ::quatvk::detail::ImplAccess::pose(*additive[a].pose);
    }
    return {};
}

JobResult LocalToModelJob::validate() const {
    const std::string job = "LocalToModelJob";
    const PoseBuffer* in = input ? ::quatvk::detail::ImplAccess::pose(*input) : nullptr;
    const PoseBuffer* out = output ? ::quatvk::detail::ImplAccess::pose(*output) : nullptr;
    if (JobResult r = check_pose(job, "input", in); !r) return r;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    if (in->engine != out->engine) return fail(job, "input and output belong to different engines");
    if (in->skeletons != out->skeletons) return fail(job, "input and output have different layouts (skeletons per instance)");
    if (!roots.empty()) {
        if (roots.size() != out->skeletons.size())
            return fail(job, std::to_string(roots.size()) + " root matrices for " +
                                 std::to_string(out->skeletons.size()) + " instances");
        for (std::size_t i = 0; i < roots.size(); ++i)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c)
                    if (!std::isfinite(roots[i].rows[r][c]))
                        return fail(job, "root matrix " + std::to_string(i) + " is not finite");
    }
    return {};
}

JobResult SkinJob::validate() const {
    const std::string job = "SkinJob";
    const PoseBuffer* in = input ? ::quatvk::detail::ImplAccess::pose(*input) : nullptr;
    const PoseBuffer* out = output ? ::quatvk::detail::ImplAccess::pose(*output) : nullptr;
    if (JobResult r = check_pose(job, "input", in); !r) return r;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    if (in == out) return fail(job, "input and output are the same ModelPoses: skin into another");
    if (in->engine != out->engine) return fail(job, "input and output belong to different engines");
    if (in->skeletons != out->skeletons) return fail(job, "input and output have different layouts (skeletons per instance)");
    return {};
}

// ---------------------------------------------------------------------------------------------
// Frame
// ---------------------------------------------------------------------------------------------

Frame::Frame(AnimationEngine& engine) : impl_(std::make_unique<Impl>(::quatvk::detail::ImplAccess::of(engine))) {}
Frame::~Frame() = default;
double Frame::device_seconds() const { return impl_->device_seconds; }

void Frame::begin() {
    impl_->own.begin();  // waits for the previous run of this frame
    impl_->start(impl_->own);
}

namespace {

// The instance records of a sample or pose job (grid-clip instances first, for the grid shader;
// each instance's first output joint from `layout`), then one dispatch of each path over them:
// local transforms only, or with `hierarchy` the fused pose (model, and skinning where `skin`).
void record_sampling(Frame::Impl& f, std::span<const Instance> instances, const PoseBuffer& layout, bool hierarchy,
                     const PoseBuffer* local, const PoseBuffer* model, const PoseBuffer* skin) {
    AnimationEngine::Impl& e = f.engine;
    const std::size_t n = instances.size();
    gpu::Buffer& records = f.next_scratch(std::max<std::size_t>(1, n) * sizeof(glm::uvec4));
    f.times.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Instance& x = instances[i];
        f.times[i] = anim::detail::instance_time(i, x, e.set->clip_info[x.clip].start, e.set->clip_info[x.clip].end);
    }
    const std::size_t grid = e.set->write_instance_records(records.as<glm::uvec4>(), instances, f.times.data(),
                                                           layout.first_joint.data(), 0, e.options.grid_fast_path);
    f.upload_scratch(records);
    auto range = [&](const PoseBuffer* p) { return p ? p->data.range() : e.placeholder.range(); };
    const std::uint32_t flags = local ? kWriteLocal : 0u;
    auto dispatch = [&](gpu::ComputePipeline& p, std::size_t first, std::size_t count) {
        if (count == 0) return;
        std::uint32_t gx = 0, gy = 0;
        per_instance_groups(count, gx, gy);
        const Push push{static_cast<std::uint32_t>(count), gx, 0, flags, 0, 0, 0, 0};
        f.cmd->dispatch(p,
                        {e.set->resident(p, 0), e.set->resident(p, 1), e.set->resident(p, 2), e.set->resident(p, 3),
                         e.set->resident(p, 4), e.set->resident(p, 5), e.set->resident(p, 6), e.set->resident(p, 7),
                         records.range(first * sizeof(glm::uvec4), count * sizeof(glm::uvec4)), range(local), range(model),
                         range(skin), e.set->resident(p, 12), e.set->resident(p, 13), e.placeholder.range(),
                         e.set->resident(p, 15)},
                        &push, sizeof push, gx, gy);
    };
    dispatch(e.set->grid_pipeline(hierarchy, local != nullptr, e.options.int64_access, skin != nullptr), 0, grid);
    dispatch(e.set->serial_pipeline(hierarchy, local != nullptr, skin != nullptr), grid, n - grid);
}

// GPU-driven input: after a barrier from the caller's writes, one dispatch of the general (serial)
// path over `capacity` records, the count and every record read and checked on the GPU
// (shaders/anim_sample.glsl, QUATVK_ANIM_FLAG_GPU_INPUT).
void record_gpu_sampling(Frame::Impl& f, const vulkan::GpuInstances& in, const PoseBuffer* model,
                         const PoseBuffer* skin) {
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
    push.flags = QUATVK_ANIM_FLAG_GPU_INPUT;
    push.skeleton_count = static_cast<std::uint32_t>(e.set->skeleton_info.size());
    push.clip_count = static_cast<std::uint32_t>(e.set->clip_info.size());
    push.stride = static_cast<std::uint32_t>(e.set->max_joints);
    gpu::ComputePipeline& p = e.set->serial_pipeline(true, false, skin != nullptr);
    f.cmd->dispatch(p,
                    {e.set->resident(p, 0), e.set->resident(p, 1), e.set->resident(p, 2), e.set->resident(p, 3),
                     e.set->resident(p, 4), e.set->resident(p, 5), e.set->resident(p, 6), e.set->resident(p, 7),
                     records.range(in.instances.offset, in.capacity * 16), e.placeholder.range(), model->data.range(),
                     skin ? skin->data.range() : e.placeholder.range(), e.set->resident(p, 12), e.set->resident(p, 13),
                     count.range(in.count.offset, 4), e.set->resident(p, 15)},
                    &push, sizeof push, gx, gy);
}

}  // namespace

JobResult Frame::add(const SampleJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    Impl& f = *impl_;
    PoseBuffer& out = *::quatvk::detail::ImplAccess::pose(*job.output);
    if (&f.engine != out.engine) return JobResult::failure("SampleJob: the output belongs to another engine");
    f.before_job({});
    record_sampling(f, job.instances, out, false, &out, nullptr, nullptr);
    f.wrote(&out);
    return {};
}

JobResult Frame::add(const PoseJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    Impl& f = *impl_;
    PoseBuffer& model = *::quatvk::detail::ImplAccess::pose(*job.model);
    PoseBuffer* skin = job.skinning ? ::quatvk::detail::ImplAccess::pose(*job.skinning) : nullptr;
    if (&f.engine != model.engine || (skin && &f.engine != skin->engine))
        return JobResult::failure("PoseJob: an output belongs to another engine");
    f.before_job({});
    if (job.gpu_instances)
        record_gpu_sampling(f, *job.gpu_instances, &model, skin);
    else
        record_sampling(f, job.instances, model, true, nullptr, &model, skin);
    f.wrote(&model);
    if (skin) f.wrote(skin);
    return {};
}

JobResult Frame::add(const BlendJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    Impl& f = *impl_;
    AnimationEngine::Impl& e = f.engine;
    PoseBuffer& out = *::quatvk::detail::ImplAccess::pose(*job.output);
    if (&e != out.engine) return JobResult::failure("BlendJob: the output belongs to another engine");
    const PoseBuffer& layers = *::quatvk::detail::ImplAccess::pose(*job.layers.front().pose);
    const PoseBuffer* additive = job.additive.empty() ? nullptr : ::quatvk::detail::ImplAccess::pose(*job.additive.front().pose);
    f.before_job({&layers, additive});
    const std::size_t n = out.skeletons.size(), total = job.layers.size() + job.additive.size();
    // Weights (layer-major) and, where any layer has a mask, every layer's joint weights (1 unmasked).
    gpu::Buffer& weights = f.next_scratch(std::max<std::size_t>(1, total * n) * sizeof(float));
    bool masks = false;
    for (const auto* kind : {&job.layers, &job.additive})
        for (const BlendLayer& l : *kind) masks = masks || !l.joint_weights.empty();
    gpu::Buffer& mask = masks ? f.next_scratch(total * out.joints * sizeof(float)) : e.placeholder;
    float* w = weights.as<float>();
    float* m = masks ? mask.as<float>() : nullptr;
    std::size_t k = 0;
    shader::BlendPush push{};
    for (const auto* kind : {&job.layers, &job.additive})
        for (const BlendLayer& l : *kind) {
            std::copy(l.weights.begin(), l.weights.end(), w + k * n);
            if (m) {
                if (l.joint_weights.empty()) std::fill_n(m + k * out.joints, out.joints, 1.0f);
                else std::copy(l.joint_weights.begin(), l.joint_weights.end(), m + k * out.joints);
            }
            ++k;
        }
    for (std::size_t l = 0; l < job.layers.size(); ++l) push.layer_first[l] = static_cast<std::uint32_t>(job.layers[l].first_instance);
    for (std::size_t a = 0; a < job.additive.size(); ++a) push.additive_first[a] = static_cast<std::uint32_t>(job.additive[a].first_instance);
    f.upload_scratch(weights);
    if (masks) f.upload_scratch(mask);
    gpu::ComputePipeline& blend =
        e.set->pipeline(e.set->blend, gpu::spirv(quatvk_spv_anim_blend, quatvk_spv_anim_blend_words),
                        gpu::PipelineDesc{.buffers = QUATVK_BLEND_BINDINGS, .push_constant_bytes = sizeof(shader::BlendPush)});
    per_instance_groups(n, push.groups_x, push.unused);
    const std::uint32_t gy = push.unused;
    push.unused = 0;
    push.instance_count = static_cast<std::uint32_t>(n);
    push.layers = static_cast<std::uint32_t>(job.layers.size());
    push.additive = static_cast<std::uint32_t>(job.additive.size());
    push.flags = masks ? QUATVK_BLEND_FLAG_MASKS : 0u;
    push.threshold = job.threshold;
    push.total_joints = static_cast<std::uint32_t>(out.joints);
    static_assert(QUATVK_BLEND_BINDING_SKELETONS == 0 && QUATVK_BLEND_BINDING_JOINTS == 1 &&
                  QUATVK_BLEND_BINDING_OUT_RECORDS == 2 && QUATVK_BLEND_BINDING_OUT == 3 &&
                  QUATVK_BLEND_BINDING_LAYER_RECORDS == 4 && QUATVK_BLEND_BINDING_LAYERS == 5 &&
                  QUATVK_BLEND_BINDING_ADDITIVE_RECORDS == 6 && QUATVK_BLEND_BINDING_ADDITIVE == 7 &&
                  QUATVK_BLEND_BINDING_WEIGHTS == 8 && QUATVK_BLEND_BINDING_MASKS == 9 && QUATVK_BLEND_BINDINGS == 10);
    f.cmd->dispatch(blend,
                    {e.set->skeletons.range(), e.set->joints.range(), out.records.range(), out.data.range(),
                     layers.records.range(), layers.data.range(),
                     additive ? additive->records.range() : e.placeholder.range(),
                     additive ? additive->data.range() : e.placeholder.range(), weights.range(), mask.range()},
                    &push, sizeof push, push.groups_x, gy);
    f.wrote(&out);
    return {};
}

namespace {

// local-to-model and skin: the same bindings (shared.h QUATVK_HIERARCHY_BINDING_*).
void record_hierarchy_stage(Frame::Impl& f, gpu::ComputePipeline& pipeline, const PoseBuffer& in, PoseBuffer& out,
                            gpu::Buffer* roots) {
    AnimationEngine::Impl& e = f.engine;
    const std::size_t n = out.skeletons.size();
    shader::HierarchyPush push{};
    std::uint32_t gy = 0;
    per_instance_groups(n, push.groups_x, gy);
    push.instance_count = static_cast<std::uint32_t>(n);
    push.flags = roots ? QUATVK_HIERARCHY_FLAG_ROOTS : 0u;
    static_assert(QUATVK_HIERARCHY_BINDING_SKELETONS == 0 && QUATVK_HIERARCHY_BINDING_JOINTS == 1 &&
                  QUATVK_HIERARCHY_BINDING_BINDS == 2 && QUATVK_HIERARCHY_BINDING_RECORDS == 3 &&
                  QUATVK_HIERARCHY_BINDING_IN == 4 && QUATVK_HIERARCHY_BINDING_ROOTS == 5 &&
                  QUATVK_HIERARCHY_BINDING_OUT == 6 && QUATVK_HIERARCHY_BINDINGS == 7);
    f.cmd->dispatch(pipeline,
                    {e.set->skeletons.range(), e.set->joints.range(), e.set->binds.range(), out.records.range(), in.data.range(),
                     roots ? roots->range() : e.placeholder.range(), out.data.range()},
                    &push, sizeof push, push.groups_x, gy);
}

gpu::ComputePipeline& hierarchy_pipeline(AnimationEngine::Impl& e, std::unique_ptr<gpu::ComputePipeline>& slot,
                                         std::span<const std::uint32_t> code) {
    return e.set->pipeline(
        slot, code, gpu::PipelineDesc{.buffers = QUATVK_HIERARCHY_BINDINGS, .push_constant_bytes = sizeof(shader::HierarchyPush)});
}

}  // namespace

JobResult Frame::add(const LocalToModelJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    Impl& f = *impl_;
    AnimationEngine::Impl& e = f.engine;
    const PoseBuffer& in = *::quatvk::detail::ImplAccess::pose(*job.input);
    PoseBuffer& out = *::quatvk::detail::ImplAccess::pose(*job.output);
    if (&e != out.engine) return JobResult::failure("LocalToModelJob: the output belongs to another engine");
    f.before_job({&in});
    gpu::Buffer* roots = nullptr;
    if (!job.roots.empty()) {
        roots = &f.next_scratch(job.roots.size() * sizeof(Mat3x4));
        std::memcpy(roots->data(), job.roots.data(), job.roots.size() * sizeof(Mat3x4));
        f.upload_scratch(*roots);
    }
    record_hierarchy_stage(f, hierarchy_pipeline(e, e.set->local_to_model, gpu::spirv(quatvk_spv_anim_local_to_model,
                                                                                   quatvk_spv_anim_local_to_model_words)),
                           in, out, roots);
    f.wrote(&out);
    return {};
}

JobResult Frame::add(const SkinJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    Impl& f = *impl_;
    AnimationEngine::Impl& e = f.engine;
    const PoseBuffer& in = *::quatvk::detail::ImplAccess::pose(*job.input);
    PoseBuffer& out = *::quatvk::detail::ImplAccess::pose(*job.output);
    if (&e != out.engine) return JobResult::failure("SkinJob: the output belongs to another engine");
    f.before_job({&in});
    record_hierarchy_stage(f, hierarchy_pipeline(e, e.set->skin_stage, gpu::spirv(quatvk_spv_anim_skin, quatvk_spv_anim_skin_words)),
                           in, out, nullptr);
    f.wrote(&out);
    return {};
}

void Frame::run() {
    submit();
    wait();
}

void Frame::submit() { impl_->submit({}); }

void Frame::wait() {
    Impl& f = *impl_;
    if (!f.own.pending()) return;  // nothing in flight (or already waited for)
    f.own.wait();
    f.device_seconds = f.own.device_seconds();
}

bool Frame::ready() {
    Impl& f = *impl_;
    if (!f.own.pending()) return true;
    if (!f.own.poll()) return false;
    f.device_seconds = f.own.device_seconds();
    return true;
}

}  // namespace quatvk::anim
