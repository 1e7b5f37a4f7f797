// AnimationEngine: the resident set it samples, and sample(), the one-call convenience: a pose job
// (the recorder of sampling.cpp) in a private frame, into pose buffers of its own.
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

AnimationEngine::Impl::Impl(const Device& device, const AnimationEngineOptions& o)
    : context(device.context()), ctx(*context), options(o), placeholder(ctx), read_placeholder(ctx) {
    placeholder.resize(256);
    read_placeholder.resize(256);
}

AnimationEngine::Impl::~Impl() {
    try {  // never destroy buffers under running work; errors cannot be reported from here
        wait_pending();
    } catch (...) {
    }
}

void AnimationEngine::Impl::wait_pending() {
    if (frame && frame->own.pending()) frame->own.wait();
}

void AnimationEngine::Impl::use(std::shared_ptr<ResidentSet::Impl> resident) {
    if (resident->context != context)
        throw InvalidInput("AnimationEngine: the resident set was uploaded to another Device (" +
                           resident->ctx.info().name + ") than the engine's");
    wait_pending();  // sample()'s work in flight reads the set used before (frames keep theirs alive)
    // The pipelines sample() takes, made now rather than on the first call.
    resident->grid_pipeline(true, options.write_local, options.int64_access, resident->any_bind);
    resident->serial_pipeline(true, options.write_local, resident->any_bind);
    set = std::move(resident);
    local.reset();  // sample()'s pose buffers are laid out for a set: made again on the next call
    model.reset();
    skin.reset();
    weights.reset();
    view = PoseView{};
}

namespace {

// Instance i's first element in `b` for `in` (contiguous, skeleton after skeleton), counting
// each skeleton's joints, or with `weights` its morph weights; returns the elements in all.
std::size_t lay_out_instances(AnimationEngine::Impl& e, detail::PoseBuffer& b, std::span<const Instance> in, bool weights) {
    b.skeletons.resize(in.size());
    b.first_joint.resize(in.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const SkeletonInfo& s = e.set->skeleton_info[in[i].skeleton];
        b.skeletons[i] = in[i].skeleton;
        b.first_joint[i] = static_cast<std::uint32_t>(total);
        total += weights ? s.weights : s.joints;
    }
    return total;
}

// sample()'s pose buffer `b` with room for `joints` (grown, never shrunk, so a repeated call
// allocates nothing); with `in`, also laid out for it: the model buffer carries the layout,
// local and skinning are storage beside it.
void lay_out(AnimationEngine::Impl& e, std::unique_ptr<detail::PoseBuffer>& b, std::size_t joints,
             std::span<const Instance> in = {}) {
    if (!b) b = std::make_unique<detail::PoseBuffer>(e);
    b->joints = joints;
    b->data.resize(std::max<std::size_t>(1, joints) * kJointBytes);
    if (!in.empty()) lay_out_instances(e, *b, in, false);
}

// sample()'s morph weights, laid out for `in` (grown, never shrunk).
void lay_out_weights(AnimationEngine::Impl& e, std::unique_ptr<detail::PoseBuffer>& b, std::span<const Instance> in) {
    if (!b) b = std::make_unique<detail::PoseBuffer>(e);
    b->weights = true;
    b->joints = lay_out_instances(e, *b, in, true);
    b->data.resize(std::max<std::size_t>(16, b->joints * sizeof(float)));
}

}  // namespace

void AnimationEngine::Impl::sample(std::span<const Instance> in) {
    const auto start = std::chrono::steady_clock::now();
    if (!set) throw InvalidInput("nothing uploaded: call AnimationEngine::upload or use first");
    if (!frame) frame = std::make_unique<FrameRecorder>(*this);
    FrameRecorder& f = *frame;
    wait_pending();
    view = PoseView{};
    timing = SampleTiming{};
    detail::clip_times(*set, in, f.times);  // validates (throws InvalidInput naming the instance)
    std::size_t total = 0;
    for (const Instance& x : in) total += set->skeleton_info[x.skeleton].joints;
    if (in.empty()) {  // a frame with nobody to pose: nothing to submit
        timing.call_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return;
    }
    lay_out(*this, model, total, in);
    if (options.write_local) lay_out(*this, local, total);
    if (set->any_bind) lay_out(*this, skin, total);
    const detail::SamplingOutputs out{options.write_local ? local.get() : nullptr, model.get(),
                                      set->any_bind ? skin.get() : nullptr};
    if (set->has_weights) lay_out_weights(*this, weights, in);

    f.own.begin();
    f.start(f.own);
    std::size_t dispatches = 0;
    try {
        dispatches = detail::record_sampling(f, in, f.times, model->first_joint, true, out);
        if (set->has_weights && weights->joints > 0) {
            detail::record_weights(f, in, f.times, *weights);
            f.outputs.push_back(weights.get());
            ++dispatches;
        }
    } catch (...) {
        f.recording = false;
        throw;
    }
    for (const detail::PoseBuffer* p : {out.local, out.model, out.skin})
        if (p) f.outputs.push_back(p);  // read back by submit (their records are not used)
    f.submit({});
    f.own.wait();

    view.first_joint = {model->first_joint.data(), in.size()};
    view.local = out.local ? std::span<const Transform>(local->data.as<Transform>(), total) : std::span<const Transform>();
    view.model = {model->data.as<Mat3x4>(), total};
    view.skinning = out.skin ? std::span<const Mat3x4>(skin->data.as<Mat3x4>(), total) : view.model;
    if (set->has_weights) {
        view.first_weight = {weights->first_joint.data(), in.size()};
        view.weights = {weights->data.as<float>(), weights->joints};
    }
    timing.instances = in.size();
    timing.joints = total;
    timing.dispatches = dispatches;
    timing.device_seconds = f.own.device_seconds();
    timing.call_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
    out.first_weight.assign(impl_->view.first_weight.begin(), impl_->view.first_weight.end());
    out.weights.assign(impl_->view.weights.begin(), impl_->view.weights.end());
    if (out.first_weight.empty()) out.first_weight.assign(instances.size(), 0);  // no morph slots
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
    out.first_weight.assign(view.first_weight.begin(), view.first_weight.end());
    out.weights.assign(view.weights.begin(), view.weights.end());
    if (out.first_weight.empty()) out.first_weight.assign(out.first_joint.size(), 0);  // no morph slots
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
