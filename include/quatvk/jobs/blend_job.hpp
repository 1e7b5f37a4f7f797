// BlendJob: layers of local poses blended by weight and mask, additive layers on top; and blend_cpu, its CPU reference.
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/blend_job.cpp; shader: shaders/anim_blend.comp.
#pragma once

#include <quatvk/anim_frame.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace quatvk::anim {

// One layer of a blend: instances [first_instance, first_instance + N) of `pose` (N = the
// output's instances, same skeletons), a weight per output instance, and optionally a weight per
// output joint (a mask: 0 leaves the joint to the other layers), both ≥ 0 and finite.
struct BlendLayer {
    const LocalPoses* pose = nullptr;
    std::size_t first_instance = 0;
    std::span<const float> weights;        // one per output instance
    std::span<const float> joint_weights;  // empty, or one per output joint (output.joints())
};

// blend: normalized-weight blending of the layers (rotations: weighted nlerp of sign-aligned
// quaternions; translations and scales: weighted means), the rest pose filling up to `threshold`
// of total weight (ozz's fallback: weights summing to ~0 give the rest pose), then the additive
// layers on top: rotation ← nlerp(identity, q, w) ⊗ rotation, translation += w·t,
// scale ∘= lerp(1, s, w). At most QUATVK_MAX_BLEND_LAYERS (8) layers of each kind; all normal
// layers read one LocalPoses, all additive layers one LocalPoses (sub-ranges by first_instance),
// and neither may be the output.
struct BlendJob {
    std::vector<BlendLayer> layers;
    std::vector<BlendLayer> additive;
    LocalPoses* output = nullptr;
    float threshold = 0.1f;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

// The CPU reference of BlendJob on host data: the layers' and the output's transforms as spans
// laid out like their LocalPoses (first_joint per instance), rest poses from the set's skeletons.
// Same formulas as the shader (shaders/anim_blend.comp), on the CPU library.
struct BlendLayerCpu {
    std::span<const Transform> pose;             // the layer's instances' transforms
    std::span<const std::uint32_t> first_joint;  // where instance i of the layer starts in `pose`
    std::span<const float> weights;
    std::span<const float> joint_weights;
};
void blend_cpu(const AnimationSet& set, std::span<const std::uint32_t> skeletons,
               std::span<const std::uint32_t> first_joint, std::span<const BlendLayerCpu> layers,
               std::span<const BlendLayerCpu> additive, float threshold, std::span<Transform> output);

}  // namespace quatvk::anim
