// LocalToModelJob (quatvk/jobs/local_to_model_job.hpp): validation and its one dispatch of
// shaders/anim_local_to_model.comp (detail::record_hierarchy_stage).
#include <quatvk/jobs/local_to_model_job.hpp>

#include "anim/engine_impl.hpp"

#include <cmath>

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;

JobResult LocalToModelJob::validate() const {
    const std::string job = "LocalToModelJob";
    const PoseBuffer* in = detail::buffer_of(input);
    const PoseBuffer* out = detail::buffer_of(output);
    if (JobResult r = check_pose(job, "input", in); !r) return r;
    if (JobResult r = check_pose(job, "output", out); !r) return r;
    if (in->engine != out->engine) return fail(job, "input and output belong to different engines");
    if (in->skeletons != out->skeletons) return fail(job, "input and output have different layouts (skeletons per instance)");
    if (!roots.empty()) {
        if (roots.size() != out->skeletons.size())
            return fail(job, std::to_string(roots.size()) + " root matrices for " +
                                 std::to_string(out->skeletons.size()) + " instances");
        for (std::size_t i = 0; i < roots.size(); ++i)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c)
                    if (!std::isfinite(roots[i].rows[r][c]))
                        return fail(job, "root matrix " + std::to_string(i) + " is not finite");
    }
    return {};
}

JobResult LocalToModelJob::record(FrameRecorder& f) const {
    if (JobResult r = validate(); !r) return r;
    return detail::record_hierarchy_stage(f, "LocalToModelJob", QUATVK_SHADER(anim_local_to_model),
                                          *detail::buffer_of(input), *detail::buffer_of(output), roots);
}

}  // namespace quatvk::anim
