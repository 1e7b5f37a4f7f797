// The blended path through the animation stages on a generated crowd — per instance K clips at its
// time with weights, optionally an additive layer and joint masks, blended, then the hierarchy —
// and its CPU reference: what `crowd --blend` times and checks and `verify` checks.
#pragma once

#include <quatvk/anim_jobs.hpp>
#include <quatvk/generator.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace quatvk::tools {

// The hierarchy on the CPU: model[f + j] = model[f + parent[j]] · [R·S | T](local[f + j]) for each
// instance (f = first_joint[i]), a root's parent being roots[i] where roots is given, else the
// identity. `model` has local's size.
void cpu_local_to_model(const anim::AnimationSet& set, std::span<const anim::Instance> instances,
                        std::span<const std::uint32_t> first_joint, std::span<const anim::Transform> local,
                        std::span<const Mat3x4> roots, std::span<Mat3x4> model);

struct BlendedCrowdOptions {
    std::size_t layers = 1;     // clips blended per instance (layer l: the instance's clip + l)
    bool additive = false;      // one more clip as an additive layer
    std::uint32_t seed = 7;     // the weights (and masks), a fixed-seed generator
    bool masks = false;         // a joint mask on the first layer and on the additive layer (30 % of joints 0)
    bool rest_fallback = false; // instance 3's normal layers weigh 0: the rest-pose fallback
};

// Buffers made once; run() records sample → blend → local-to-model into one frame.
struct BlendedCrowd {
    BlendedCrowdOptions options;
    std::vector<anim::Instance> sampled_instances;  // layer-major: layer l of instance i at l·N + i
    std::vector<std::vector<float>> weights;        // per layer (normal ones, then the additive one)
    std::vector<float> first_mask, additive_mask;   // per output joint, where options.masks
    anim::LocalPoses sampled, blended;
    anim::ModelPoses model;
    anim::BlendJob job;
    std::unique_ptr<anim::Frame> frame;

    BlendedCrowd(anim::AnimationEngine& engine, const anim::Crowd& crowd, const BlendedCrowdOptions& options);
    void retime(const anim::Crowd& crowd);  // the crowd's times, each layer on another clip
    void run(const anim::Crowd& crowd);     // throws Error naming a refused job
    // The last run's blended local transforms and model matrices, as a PoseBatch.
    anim::PoseBatch gpu_result() const;
    // The same on the CPU: sample_cpu of every layer, blend_cpu, cpu_local_to_model.
    anim::PoseBatch cpu_reference(const anim::Crowd& crowd) const;
};

}  // namespace quatvk::tools
