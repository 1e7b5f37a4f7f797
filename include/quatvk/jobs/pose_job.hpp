// PoseJob: sampling, the hierarchy and skinning fused, into model and skinning matrices.
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/pose_job.cpp; shader: shaders/anim_pose_*.comp, anim_weights.comp.
#pragma once

#include <quatvk/anim_frame.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace quatvk::vulkan {
struct GpuInstances;  // quatvk/vulkan.hpp
struct BufferRange;
}

namespace quatvk::anim {

// pose: the fused path of AnimationEngine::sample() as a job — sampling, the hierarchy and
// skinning in one dispatch per instance, the same bits — into `model` (model matrices) and, where
// given, `skinning` (model · inverse bind, written for instances whose skeleton has inverse bind
// matrices; the others' are left as they were). instances[i].skeleton must be the layout's
// skeleton i; skinning has model's layout.
//
// GPU-driven input: with `gpu_instances` (quatvk/vulkan.hpp: the caller's VkBuffer ranges of
// instance records and their count) instead of `instances`, the GPU reads the list and its count
// (no host read-back); model and skinning are then slot layouts of at least its capacity
// (AnimationEngine::make_model_slots). vulkan.hpp states the record layout and what a bad record
// gets.
// `weights`: the morph weights, as SampleJob's.
struct PoseJob {
    std::span<const Instance> instances = {};
    ModelPoses* model = nullptr;
    ModelPoses* skinning = nullptr;
    const vulkan::GpuInstances* gpu_instances = nullptr;
    MorphWeights* weights = nullptr;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

}  // namespace quatvk::anim
