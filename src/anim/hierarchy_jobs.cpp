// The local-to-model and skin jobs (quatvk/anim_jobs.hpp): one dispatch each, the same bindings.
#include <quatvk/anim_jobs.hpp>

#include "anim/engine_impl.hpp"
#include "anim/instance_check.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace quatvk::anim {

using detail::check_pose;
using detail::fail;
using detail::PoseBuffer;
using detail::per_instance_groups;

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

namespace {

// local-to-model and skin, validated: the same bindings (shared.h QUATVK_HIERARCHY_BINDING_*) and
// one dispatch; `roots` (one matrix per instance, or empty) only for local-to-model.
JobResult record_hierarchy_stage(Frame::Impl& f, const char* job, const PoseBuffer& in, PoseBuffer& out,
                                 std::unique_ptr<gpu::ComputePipeline>& slot, std::span<const std::uint32_t> code,
                                 std::span<const Mat3x4> roots) {
    AnimationEngine::Impl& e = f.engine;
    if (&e != out.engine) return JobResult::failure(std::string(job) + ": the output belongs to another engine");
    f.before_job({&in});
    gpu::Buffer* root_buffer = nullptr;
    if (!roots.empty()) {
        root_buffer = &f.next_scratch(roots.size() * sizeof(Mat3x4));
        std::memcpy(root_buffer->data(), roots.data(), roots.size() * sizeof(Mat3x4));
        f.upload_scratch(*root_buffer);
    }
    gpu::ComputePipeline& pipeline = e.set->pipeline(
        slot, code, gpu::PipelineDesc{.buffers = QUATVK_HIERARCHY_BINDINGS, .push_constant_bytes = sizeof(shader::HierarchyPush)});
    const std::size_t n = out.skeletons.size();
    shader::HierarchyPush push{};
    std::uint32_t gy = 0;
    per_instance_groups(n, push.groups_x, gy);
    push.instance_count = static_cast<std::uint32_t>(n);
    push.flags = root_buffer ? QUATVK_HIERARCHY_FLAG_ROOTS : 0u;
    static_assert(QUATVK_HIERARCHY_BINDING_SKELETONS == 0 && QUATVK_HIERARCHY_BINDING_JOINTS == 1 &&
                  QUATVK_HIERARCHY_BINDING_BINDS == 2 && QUATVK_HIERARCHY_BINDING_RECORDS == 3 &&
                  QUATVK_HIERARCHY_BINDING_IN == 4 && QUATVK_HIERARCHY_BINDING_ROOTS == 5 &&
                  QUATVK_HIERARCHY_BINDING_OUT == 6 && QUATVK_HIERARCHY_BINDINGS == 7);
    f.cmd->dispatch(pipeline,
                    {e.set->skeletons.range(), e.set->joints.range(), e.set->binds.range(), out.records.range(), in.data.range(),
                     root_buffer ? root_buffer->range() : e.placeholder.range(), out.data.range()},
                    &push, sizeof push, push.groups_x, gy);
    f.wrote(&out);
    return {};
}

}  // namespace

JobResult Frame::add(const LocalToModelJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    return record_hierarchy_stage(*impl_, "LocalToModelJob", *detail::buffer_of(job.input), *detail::buffer_of(job.output),
                                  impl_->engine.set->local_to_model,
                                  gpu::spirv(quatvk_spv_anim_local_to_model, quatvk_spv_anim_local_to_model_words),
                                  job.roots);
}

JobResult Frame::add(const SkinJob& job) {
    if (JobResult r = job.validate(); !r) return r;
    return record_hierarchy_stage(*impl_, "SkinJob", *detail::buffer_of(job.input), *detail::buffer_of(job.output),
                                  impl_->engine.set->skin_stage,
                                  gpu::spirv(quatvk_spv_anim_skin, quatvk_spv_anim_skin_words), {});
}

}  // namespace quatvk::anim
