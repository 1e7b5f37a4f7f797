// SkinJob (quatvk/jobs/skin_job.hpp): validation and its one dispatch of shaders/anim_skin.comp
// (detail::record_hierarchy_stage).
#include <quatvk/jobs/skin_job.hpp>

#include "anim/engine_impl.hpp"

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;

JobResult SkinJob::validate() const {
    const std::string job = "SkinJob";
    const PoseBuffer* in = detail::buffer_of(input);
    const PoseBuffer* out = detail::buffer_of(output);
    if (JobResult r = check_pose(job, "input", in); !r) return r;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    if (in == out) return fail(job, "input and output are the same ModelPoses: skin into another");
    if (in->engine != out->engine) return fail(job, "input and output belong to different engines");
    if (in->skeletons != out->skeletons) return fail(job, "input and output have different layouts (skeletons per instance)");
    return {};
}

JobResult SkinJob::record(FrameRecorder& f) const {
    if (JobResult r = validate(); !r) return r;
    return detail::record_hierarchy_stage(f, "SkinJob", QUATVK_SHADER(anim_skin), *detail::buffer_of(input),
                                          *detail::buffer_of(output), {});
}

}  // namespace quatvk::anim
