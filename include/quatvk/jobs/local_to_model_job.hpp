// LocalToModelJob: local transforms to model matrices through the hierarchy.
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/local_to_model_job.cpp; shader: shaders/anim_local_to_model.comp.
#pragma once

#include <quatvk/anim_frame.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace quatvk::anim {

// local-to-model: model[j] = model[parent[j]] · [R·S | T](local[j]); a root's parent is
// roots[i] where roots is given (one per instance), else the identity.
struct LocalToModelJob {
    const LocalPoses* input = nullptr;
    std::span<const Mat3x4> roots;
    ModelPoses* output = nullptr;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

}  // namespace quatvk::anim
