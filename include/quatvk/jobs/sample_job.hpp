// SampleJob: the instances' clips sampled into local transforms (and morph weights).
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/sample_job.cpp; shader: shaders/anim_pose_grid*.comp, anim_pose_serial*.comp (without the hierarchy), anim_weights.comp.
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

// sample: the instances' clips at their times (clamped or wrapped as sample() does) → local
// transforms. instances[i].skeleton must be output's layout skeleton i. GPU-driven input as the
// pose job's (below): with `gpu_instances` instead of `instances`, into a slot layout of at least
// its capacity (AnimationEngine::make_local_slots).
// With `weights` (a layout of the same skeletons), also each instance's morph weights: its clip's
// weight tracks, the slots' defaults where none drives them (one more dispatch; host instances only).
struct SampleJob {
    std::span<const Instance> instances = {};
    LocalPoses* output = nullptr;
    const vulkan::GpuInstances* gpu_instances = nullptr;
    MorphWeights* weights = nullptr;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

}  // namespace quatvk::anim
