// SkinJob: model matrices to skinning matrices (times the inverse binds).
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/skin_job.cpp; shader: shaders/anim_skin.comp.
#pragma once

#include <quatvk/anim_frame.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace quatvk::anim {

// skin: output[j] = input[j] · inverse bind[j] of the instance's skeleton (input[j] where it has
// no inverse binds).
struct SkinJob {
    const ModelPoses* input = nullptr;
    ModelPoses* output = nullptr;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

}  // namespace quatvk::anim
