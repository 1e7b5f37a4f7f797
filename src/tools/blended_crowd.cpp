// The blended crowd of blended_crowd.hpp: the GPU stages and their CPU reference.
#include "tools/blended_crowd.hpp"

#include <quatvk/anim_engine.hpp>

#include <string>

namespace quatvk::tools {

using namespace quatvk::anim;

void cpu_local_to_model(const AnimationSet& set, std::span<const Instance> instances, std::span<const std::uint32_t> first_joint,
                        std::span<const Transform> local, std::span<const Mat3x4> roots, std::span<Mat3x4> model) {
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Skeleton& sk = set.skeletons[instances[i].skeleton];
        const std::size_t f = first_joint[i];
        for (std::size_t j = 0; j < sk.joint_count(); ++j) {
            const Mat3x4 m = to_mat3x4(local[f + j]);
            const int p = sk.parents[j];
            model[f + j] = p >= 0 ? multiply(model[f + std::size_t(p)], m) : roots.empty() ? m : multiply(roots[i], m);
        }
    }
}

BlendedCrowd::BlendedCrowd(AnimationEngine& engine, const Crowd& crowd, const BlendedCrowdOptions& o) : options(o) {
    const std::size_t n = crowd.instances.size(), k = o.layers;
    std::uint64_t state = o.seed * 0x9E3779B97F4A7C15ull + 1;
    auto uniform = [&state] {  // a fixed-seed generator, the same on every machine
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<float>(static_cast<double>(state >> 11) * 0x1.0p-53);
    };
    for (std::size_t l = 0; l < k + (o.additive ? 1 : 0); ++l) {
        weights.emplace_back(n);
        for (float& w : weights.back()) w = uniform();
        if (o.rest_fallback && l < k && n > 3) weights.back()[3] = 0.0f;
    }
    retime(crowd);
    sampled = engine.make_local_poses(sampled_instances);
    blended = engine.make_local_poses(crowd.instances);
    model = engine.make_model_poses(crowd.instances);
    if (o.masks)
        for (std::vector<float>* m : {&first_mask, &additive_mask}) {
            m->resize(blended.joints());
            for (float& x : *m) x = uniform() < 0.3f ? 0.0f : uniform();
        }
    for (std::size_t l = 0; l < k; ++l) job.layers.push_back({&sampled, l * n, weights[l], l == 0 ? std::span<const float>(first_mask) : std::span<const float>()});
    if (o.additive) job.additive.push_back({&sampled, k * n, weights[k], additive_mask});
    job.output = &blended;
    frame = std::make_unique<Frame>(engine);
}

void BlendedCrowd::retime(const Crowd& crowd) {
    const std::size_t n = crowd.instances.size(), clips = crowd.set.clips.size();
    sampled_instances.resize(n * weights.size());
    for (std::size_t l = 0; l < weights.size(); ++l)
        for (std::size_t i = 0; i < n; ++i) {
            Instance x = crowd.instances[i];
            x.clip = static_cast<std::uint32_t>((x.clip + l) % clips);
            sampled_instances[l * n + i] = x;
        }
}

void BlendedCrowd::run(const Crowd& crowd) {
    retime(crowd);
    frame->begin();
    for (const JobResult& r : {frame->add(SampleJob{sampled_instances, &sampled}), frame->add(job),
                               frame->add(LocalToModelJob{&blended, {}, &model})})
        if (!r) throw Error("blended crowd: " + r.message);
    frame->run();
}

PoseBatch BlendedCrowd::gpu_result() const {
    PoseBatch gpu;
    gpu.first_joint.assign(blended.first_joint().begin(), blended.first_joint().end());
    gpu.local.assign(blended.transforms().begin(), blended.transforms().end());
    gpu.model.assign(model.matrices().begin(), model.matrices().end());
    return gpu;
}

PoseBatch BlendedCrowd::cpu_reference(const Crowd& crowd) const {
    const PoseBatch layers_cpu = sample_cpu(crowd.set, sampled_instances);
    const std::size_t n = crowd.instances.size();
    std::vector<BlendLayerCpu> normal, add;
    for (std::size_t l = 0; l < weights.size(); ++l) {
        const bool additive = l >= options.layers;
        const std::span<const float> mask = additive ? std::span<const float>(additive_mask)
                                            : l == 0 ? std::span<const float>(first_mask)
                                                     : std::span<const float>();
        const BlendLayerCpu layer{layers_cpu.local, std::span<const std::uint32_t>(layers_cpu.first_joint).subspan(l * n, n),
                                  weights[l], mask};
        (additive ? add : normal).push_back(layer);
    }
    PoseBatch cpu;
    cpu.first_joint.assign(blended.first_joint().begin(), blended.first_joint().end());
    cpu.local.resize(blended.joints());
    blend_cpu(crowd.set, blended.skeletons(), blended.first_joint(), normal, add, job.threshold, cpu.local);
    cpu.model.resize(cpu.local.size());
    cpu_local_to_model(crowd.set, crowd.instances, cpu.first_joint, cpu.local, {}, cpu.model);
    return cpu;
}

}  // namespace quatvk::tools
