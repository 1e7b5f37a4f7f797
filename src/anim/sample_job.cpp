// SampleJob (quatvk/jobs/sample_job.hpp): validation, then the shared recorder of sampling
// (sampling.cpp) without the hierarchy, and of the morph weights (weights_job.cpp).
#include <quatvk/jobs/sample_job.hpp>
#include <quatvk/vulkan.hpp>  // GpuInstances

#include "anim/engine_impl.hpp"

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;

namespace {

// validate(), with the clip times it computes (kept by record(), which records them).
JobResult validate_sample(const SampleJob& j, std::vector<float>& times) {
    const std::string job = "SampleJob";
    const bool gpu = j.gpu_instances != nullptr;
    const PoseBuffer* out = detail::buffer_of(j.output);
    if (JobResult r = check_pose(job, "output", out, gpu); !r) return r;
    if (j.weights)
        if (JobResult r = detail::check_weights(job, detail::buffer_of(j.weights), *out, gpu); !r) return r;
    return detail::check_input(job, j.instances, j.gpu_instances, *out, times);
}

}  // namespace

JobResult SampleJob::validate() const {
    std::vector<float> times;
    return validate_sample(*this, times);
}

JobResult SampleJob::record(FrameRecorder& f) const {
    const SampleJob& job = *this;
    if (JobResult r = validate_sample(job, f.times); !r) return r;
    PoseBuffer& out = *detail::buffer_of(job.output);
    PoseBuffer* weights = detail::buffer_of(job.weights);
    if (JobResult r = f.begin_job("SampleJob", out.engine, {}); !r) return r;
    if (job.gpu_instances)
        detail::record_gpu_sampling(f, *job.gpu_instances, false, {&out, nullptr, nullptr});
    else
        detail::record_sampling(f, job.instances, f.times, out.first_joint, false, {&out, nullptr, nullptr});
    if (weights) {
        detail::record_weights(f, job.instances, f.times, *weights);
        f.wrote(weights);
    }
    f.wrote(&out);
    f.end_job();
    return {};
}

}  // namespace quatvk::anim
