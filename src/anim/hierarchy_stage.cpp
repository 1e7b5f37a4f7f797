// The one recording of the hierarchy stages (local-to-model_job.cpp, skin_job.cpp): their shaders
// share the bindings of shared.h QUATVK_HIERARCHY_BINDING_* and run one invocation per instance.
#include "anim/engine_impl.hpp"

#include <cstring>

namespace quatvk::anim::detail {

JobResult record_hierarchy_stage(FrameRecorder& f, const char* job, const gpu::Shader& shader, const PoseBuffer& in,
                                 PoseBuffer& out, std::span<const Mat3x4> roots) {
    AnimationEngine::Impl& e = f.engine;
    if (JobResult r = f.begin_job(job, out.engine, {&in}); !r) return r;
    gpu::Buffer* root_buffer = nullptr;
    if (!roots.empty()) {
        root_buffer = &f.next_scratch(roots.size() * sizeof(Mat3x4));
        std::memcpy(root_buffer->data(), roots.data(), roots.size() * sizeof(Mat3x4));
        f.upload_scratch(*root_buffer);
    }
    gpu::ComputePipeline& pipeline = e.ctx.pipeline(shader, {});
    const std::size_t n = out.skeletons.size();
    shader::HierarchyPush push{};
    std::uint32_t gy = 0;
    per_instance_groups(n, push.groups_x, gy);
    push.instance_count = static_cast<std::uint32_t>(n);
    push.flags = root_buffer ? QUATVK_HIERARCHY_FLAG_ROOTS : 0u;
    gpu::Bindings b;
    b.set(QUATVK_HIERARCHY_BINDING_SKELETONS, e.set->skeletons.range())
        .set(QUATVK_HIERARCHY_BINDING_JOINTS, e.set->joints.range())
        .set(QUATVK_HIERARCHY_BINDING_BINDS, e.set->binds.range())
        .set(QUATVK_HIERARCHY_BINDING_RECORDS, out.records.range())
        .set(QUATVK_HIERARCHY_BINDING_IN, in.data.range())
        .set(QUATVK_HIERARCHY_BINDING_ROOTS, root_buffer ? root_buffer->range() : e.placeholder.range())
        .set(QUATVK_HIERARCHY_BINDING_OUT, out.data.range());
    f.cmd->dispatch(pipeline, b, &push, sizeof push, push.groups_x, gy);
    f.wrote(&out);
    f.end_job();
    return {};
}

}  // namespace quatvk::anim::detail
