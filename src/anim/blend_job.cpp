// BlendJob (quatvk/jobs/blend_job.hpp): validation of its layers and its one dispatch of
// shaders/anim_blend.comp.
#include <quatvk/jobs/blend_job.hpp>

#include "anim/engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;
using detail::per_instance_groups;

namespace {

bool finite_nonnegative(float w) { return std::isfinite(w) && w >= 0.0f; }

JobResult check_layer(const std::string& job, const std::string& name, const BlendLayer& l, const PoseBuffer& out,
                      const PoseBuffer* shared) {
    const PoseBuffer* p = detail::buffer_of(l.pose);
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

}  // namespace

JobResult BlendJob::validate() const {
    const std::string job = "BlendJob";
    const PoseBuffer* out = detail::buffer_of(output);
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
        first = detail::buffer_of(layers[l].pose);
    }
    first = nullptr;
    for (std::size_t a = 0; a < additive.size(); ++a) {
        if (JobResult r = check_layer(job, "additive layer " + std::to_string(a), additive[a], *out, first); !r)
            return r;
        first = detail::buffer_of(additive[a].pose);
    }
    return {};
}

JobResult BlendJob::record(FrameRecorder& f) const {
    if (JobResult r = validate(); !r) return r;
    const BlendJob& job = *this;
    AnimationEngine::Impl& e = f.engine;
    PoseBuffer& out = *detail::buffer_of(job.output);
    const PoseBuffer& layers = *detail::buffer_of(job.layers.front().pose);
    const PoseBuffer* additive = job.additive.empty() ? nullptr : detail::buffer_of(job.additive.front().pose);
    if (JobResult r = f.begin_job("BlendJob", out.engine, {&layers, additive}); !r) return r;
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
    gpu::ComputePipeline& blend = e.ctx.pipeline(QUATVK_SHADER(anim_blend), {});
    per_instance_groups(n, push.groups_x, push.unused);
    const std::uint32_t gy = push.unused;
    push.unused = 0;
    push.instance_count = static_cast<std::uint32_t>(n);
    push.layers = static_cast<std::uint32_t>(job.layers.size());
    push.additive = static_cast<std::uint32_t>(job.additive.size());
    push.flags = masks ? QUATVK_BLEND_FLAG_MASKS : 0u;
    push.threshold = job.threshold;
    push.total_joints = static_cast<std::uint32_t>(out.joints);
    gpu::Bindings b;
    b.set(QUATVK_BLEND_BINDING_SKELETONS, e.set->skeletons.range())
        .set(QUATVK_BLEND_BINDING_JOINTS, e.set->joints.range())
        .set(QUATVK_BLEND_BINDING_OUT_RECORDS, out.records.range())
        .set(QUATVK_BLEND_BINDING_OUT, out.data.range())
        .set(QUATVK_BLEND_BINDING_LAYER_RECORDS, layers.records.range())
        .set(QUATVK_BLEND_BINDING_LAYERS, layers.data.range())
        .set(QUATVK_BLEND_BINDING_ADDITIVE_RECORDS, additive ? additive->records.range() : e.placeholder.range())
        .set(QUATVK_BLEND_BINDING_ADDITIVE, additive ? additive->data.range() : e.placeholder.range())
        .set(QUATVK_BLEND_BINDING_WEIGHTS, weights.range())
        .set(QUATVK_BLEND_BINDING_MASKS, mask.range());
    f.cmd->dispatch(blend, b, &push, sizeof push, push.groups_x, gy);
    f.wrote(&out);
    f.end_job();
    return {};
}

}  // namespace quatvk::anim
