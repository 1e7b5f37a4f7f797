// PoseJob (quatvk/jobs/pose_job.hpp): validation, then the shared recorder of sampling
// (sampling.cpp) with the hierarchy and skinning fused, and of the morph weights (weights_job.cpp).
#include <quatvk/jobs/pose_job.hpp>
#include <quatvk/vulkan.hpp>  // GpuInstances

#include "anim/engine_impl.hpp"

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;

namespace {

// validate(), with the clip times it computes (kept by record(), which records them).
JobResult validate_pose(const PoseJob& j, std::vector<float>& times) {
    const auto& [instances, model, skinning, gpu_instances, weights] = j;
    const std::string job = "PoseJob";
    const bool gpu = gpu_instances != nullptr;
    const PoseBuffer* out = detail::buffer_of(model);
    if (JobResult r = check_pose(job, "model", out, gpu); !r) return r;
    if (skinning) {
        const PoseBuffer* s = detail::buffer_of(skinning);
        if (JobResult r = check_pose(job, "skinning", s, gpu); !r) return r;
        if (s == out) return fail(job, "model and skinning are the same buffer");
        if (s->engine != out->engine) return fail(job, "model and skinning belong to different engines");
        if (s->skeletons != out->skeletons) return fail(job, "model and skinning have different layouts (skeletons per instance)");
    }
    if (weights)
        if (JobResult r = detail::check_weights(job, detail::buffer_of(weights), *out, gpu); !r) return r;
    return detail::check_input(job, instances, gpu_instances, *out, times);
}

}  // namespace

JobResult PoseJob::validate() const {
    std::vector<float> times;
    return validate_pose(*this, times);
}

JobResult PoseJob::record(FrameRecorder& f) const {
    const PoseJob& job = *this;
    if (JobResult r = validate_pose(job, f.times); !r) return r;
    PoseBuffer& model = *detail::buffer_of(job.model);
    PoseBuffer* skin = detail::buffer_of(job.skinning);
    PoseBuffer* weights = detail::buffer_of(job.weights);
    if (JobResult r = f.begin_job("PoseJob", model.engine, {}); !r) return r;
    if (job.gpu_instances)
        detail::record_gpu_sampling(f, *job.gpu_instances, true, {nullptr, &model, skin});
    else
        detail::record_sampling(f, job.instances, f.times, model.first_joint, true, {nullptr, &model, skin});
    if (weights) {
        detail::record_weights(f, job.instances, f.times, *weights);
        f.wrote(weights);
    }
    f.wrote(&model);
    if (skin) f.wrote(skin);
    f.end_job();
    return {};
}

}  // namespace quatvk::anim
