// Morph weights (quatvk/anim_jobs.hpp MorphWeights): the output, its check against a job's
// instances, and the one recorder of weight sampling that the sample and pose jobs and
// AnimationEngine::sample() share (shaders/anim_weights.comp).
#include <quatvk/anim_jobs.hpp>

#include "anim/engine_impl.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <cstring>

namespace quatvk::anim {

namespace detail {

std::unique_ptr<PoseBuffer> make_weights(AnimationEngine::Impl& e, std::span<const Instance> layout) {
    if (!e.set) throw InvalidInput("morph weights: nothing uploaded: call AnimationEngine::upload or use first");
    const ResidentSet::Impl& set = *e.set;
    auto b = std::make_unique<PoseBuffer>(e);
    b->weights = true;
    for (std::size_t i = 0; i < layout.size(); ++i) {
        const std::uint32_t s = layout[i].skeleton;
        if (s >= set.skeleton_info.size())
            throw InvalidInput("morph weights: instance " + std::to_string(i) + ": skeleton " + std::to_string(s) +
                               " out of range (" + std::to_string(set.skeleton_info.size()) + " skeletons)");
        b->first_joint.push_back(static_cast<std::uint32_t>(b->joints));
        b->skeletons.push_back(s);
        b->joints += set.skeleton_info[s].weights;
    }
    if (b->joints * sizeof(float) > e.ctx.limits().maxStorageBufferRange || b->joints >= (std::size_t(1) << 31))
        throw InvalidInput("morph weights: " + std::to_string(b->joints) +
                           " weights are more than one storage binding of this device covers: split the batch");
    b->data.resize(std::max<std::size_t>(16, b->joints * sizeof(float)));
    b->records.resize(16);  // unused: the job's instance records carry the first weights
    // The defaults until a job writes them (the values a skeleton's slots hold without a clip).
    float* w = b->data.as<float>();
    for (std::size_t i = 0; i < layout.size(); ++i) {
        const std::vector<float>& d = set.morph_defaults[b->skeletons[i]];
        std::copy(d.begin(), d.end(), w + b->first_joint[i]);
    }
    return b;
}

JobResult check_weights(const std::string& job, const PoseBuffer* weights, const PoseBuffer& out, bool gpu_input) {
    const std::vector<std::uint32_t>& skeletons = out.skeletons;
    if (!weights) return fail(job, "weights is missing (a MorphWeights made by default)");
    if (!weights->weights) return fail(job, "weights is not a MorphWeights output");
    if (weights->engine != out.engine) return fail(job, "weights and the pose output belong to different engines");
    if (weights->set_id != weights->engine->set->id)
        return fail(job, "weights were made before the engine's last upload() or use(): make them again");
    if (gpu_input)
        return fail(job, "weights with gpu_instances: morph weights are sampled from host instances only (a second "
                         "job with the same instances on the host)");
    if (weights->skeletons.size() != skeletons.size() ||
        !std::equal(skeletons.begin(), skeletons.end(), weights->skeletons.begin()))
        return fail(job, "weights have another layout than the instances (skeletons per instance)");
    return {};
}

void record_weights(FrameRecorder& f, std::span<const Instance> in, std::span<const float> times, const PoseBuffer& out) {
    AnimationEngine::Impl& e = f.engine;
    ResidentSet::Impl& set = *e.set;
    if (in.empty() || out.joints == 0) return;  // no instance has a morph slot: nothing to write
    gpu::Buffer& records = f.next_scratch(in.size() * sizeof(glm::uvec4));
    auto* r = records.as<glm::uvec4>();
    for (std::size_t i = 0; i < in.size(); ++i)
        r[i] = glm::uvec4(in[i].skeleton, in[i].clip, std::bit_cast<std::uint32_t>(times[i]), out.first_joint[i]);
    f.upload_scratch(records);
    gpu::ComputePipeline& p = e.ctx.pipeline(QUATVK_SHADER(anim_weights), {});
    shader::WeightsPush push{};
    std::uint32_t gy = 0;
    per_instance_groups(in.size(), push.groups_x, gy);
    push.instance_count = static_cast<std::uint32_t>(in.size());
    push.skeleton_count = static_cast<std::uint32_t>(set.skeleton_info.size());
    f.cmd->dispatch(p,
                    gpu::Bindings()
                        .set(QUATVK_WEIGHTS_BINDING_RECORDS, set.morph.range())
                        .set(QUATVK_WEIGHTS_BINDING_VALUES, set.morph_values.range())
                        .set(QUATVK_WEIGHTS_BINDING_INSTANCES, records.range())
                        .set(QUATVK_WEIGHTS_BINDING_OUT, out.data.range()),
                    &push, sizeof push, push.groups_x, gy);
}

}  // namespace detail

std::size_t MorphWeights::size() const {
    const detail::PoseBuffer* b = detail::buffer_of(this);
    return b ? b->joints : 0;
}
std::span<const std::uint32_t> MorphWeights::first_weight() const {
    const detail::PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<const std::uint32_t>(b->first_joint) : std::span<const std::uint32_t>();
}
std::span<float> MorphWeights::values() {
    const detail::PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<float>(b->data.as<float>(), b->joints) : std::span<float>();
}
std::span<const float> MorphWeights::values() const {
    const detail::PoseBuffer* b = detail::buffer_of(this);
    return b ? std::span<const float>(b->data.as<float>(), b->joints) : std::span<const float>();
}
std::size_t MorphWeights::offset_of(std::size_t instance, int joint) const {
    const detail::PoseBuffer* b = detail::buffer_of(this);
    if (!b || instance >= b->skeletons.size())
        throw InvalidInput("MorphWeights::offset_of: instance " + std::to_string(instance) + " out of range (" +
                           std::to_string(instances()) + " instances)");
    if (b->set_id != b->engine->set->id)
        throw InvalidInput("MorphWeights::offset_of: made before the engine's last upload() or use(): make it again");
    const std::uint32_t s = b->skeletons[instance];
    for (const glm::uvec2& slot : b->engine->set->morph_slots[s])
        if (static_cast<int>(slot.x) == joint) return b->first_joint[instance] + slot.y;
    throw InvalidInput("MorphWeights::offset_of: joint " + std::to_string(joint) + " has no morph slot in skeleton " +
                       std::to_string(s));
}

MorphWeights AnimationEngine::make_morph_weights(std::span<const Instance> layout) {
    MorphWeights w;
    w.buffer_ = detail::make_weights(*impl_, layout);
    return w;
}

}  // namespace quatvk::anim
