// What the importer harnesses do with a loaded model, as a user would: build the animation set,
// sample each clip (up to 4) at its start, middle and end on the CPU, and skin and morph every
// mesh at the first pose (skin_cpu, LBS and DQS). Throws what those throw (quatvk::Error).
#pragma once

#include <quatvk/anim_build.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace quatvk::fuzz {

inline void use_asset(const gltf::Asset& asset) {
    if (asset.clips.empty() || asset.skeleton.joint_count() == 0) return;
    anim::AnimationSet set{{asset.skeleton}, asset.clips};
    (void)anim::build(set);
    std::vector<anim::Instance> instances;
    for (std::uint32_t c = 0; c < set.clips.size() && c < 4; ++c)
        for (float t : {set.clips[c].start_time, 0.5f * (set.clips[c].start_time + set.clips[c].end_time), set.clips[c].end_time})
            instances.push_back({0, c, t, anim::WrapMode::loop});
    const anim::PoseBatch pose = anim::sample_cpu(set, instances);
    for (const anim::Mesh& mesh : asset.meshes) {
        mesh.validate(asset.skeleton.joint_count());
        std::vector<anim::SkinnedVertex> out(mesh.vertex_count());
        const std::ptrdiff_t slot = asset.skeleton.weight_offset(mesh.node_joint);
        std::span<const float> weights;
        if (!mesh.targets.empty() && slot >= 0)
            weights = std::span<const float>(pose.weights).subspan(pose.first_weight[0] + std::size_t(slot), mesh.targets.size());
        const std::span<const anim::Mat3x4> skinning(pose.skinning.data() + pose.first_joint[0], asset.skeleton.joint_count());
        for (anim::SkinningMethod m : {anim::SkinningMethod::lbs, anim::SkinningMethod::dqs})
            (void)anim::skin_cpu(mesh, skinning, weights, m, out);
    }
}

}  // namespace quatvk::fuzz
