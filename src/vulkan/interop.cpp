// quatvk/vulkan.hpp, the embedding interface, in one file: a Device's raw handles, the barrier a
// reader of quatvk's results records, pose and batch buffers as ranges, and frames recorded into
// the caller's command buffer or submitted with its semaphores. Every recording goes through the
// engines' one internal interface, gpu::Commands (begin_external / end_external: the caller's
// command buffer, nothing submitted).
#include <quatvk/vulkan.hpp>

#include "anim/engine_impl.hpp"
#include "anim/skin_impl.hpp"
#include "gpu/batch_recording.hpp"
#include "gpu/context.hpp"
#include "gpu/impl_access.hpp"

namespace quatvk::vulkan {

VkInstance instance(const Device& d) { return d.context()->instance(); }
VkPhysicalDevice physical_device(const Device& d) { return d.context()->physical_device(); }
VkDevice device(const Device& d) { return d.context()->device(); }
VkQueue queue(const Device& d) { return d.context()->queue(); }
std::uint32_t queue_family(const Device& d) { return d.context()->queue_family(); }

void barrier_before_read(const Device& d, VkCommandBuffer cmd, VkPipelineStageFlags reader_stages) {
    if (cmd == VK_NULL_HANDLE) throw InvalidInput("barrier_before_read: the command buffer is VK_NULL_HANDLE");
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    // Only the access types the reader's stages support (the validation layer checks this).
    const VkPipelineStageFlags transfer = reader_stages & VK_PIPELINE_STAGE_TRANSFER_BIT;
    if (transfer) mb.dstAccessMask |= VK_ACCESS_TRANSFER_READ_BIT;
    const VkPipelineStageFlags vertex_input = reader_stages & VK_PIPELINE_STAGE_VERTEX_INPUT_BIT;
    if (vertex_input) mb.dstAccessMask |= VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;  // the skin cache as vertices
    if (reader_stages & ~(transfer | vertex_input)) mb.dstAccessMask |= VK_ACCESS_SHADER_READ_BIT;
    d.context()->fn().vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, reader_stages, 0, 1, &mb, 0,
                                           nullptr, 0, nullptr);
}

// ---- Animation frames ---------------------------------------------------------------------------
namespace {
BufferRange range_of(const anim::detail::PoseBuffer* p) {
    if (!p) return {};
    return {p->data.handle(), 0, p->joints * (p->weights ? sizeof(float) : anim::kJointBytes)};
}
anim::FrameRecorder& frame_of(anim::Frame& frame) {
    if (!::quatvk::detail::ImplAccess::frame(frame)) throw InvalidInput("vulkan: a moved-from anim::Frame");
    return *::quatvk::detail::ImplAccess::frame(frame);
}
}  // namespace

BufferRange buffer(const anim::LocalPoses& poses) { return range_of(anim::detail::buffer_of(&poses)); }
BufferRange buffer(const anim::ModelPoses& poses) { return range_of(anim::detail::buffer_of(&poses)); }
BufferRange buffer(const anim::MorphWeights& weights) { return range_of(anim::detail::buffer_of(&weights)); }
BufferRange buffer(const anim::SkinnedVertices& vertices) {
    const anim::detail::VertexBuffer* b = ::quatvk::detail::ImplAccess::pose(vertices);
    if (!b) return {};
    return {b->data.handle(), 0, b->vertices * sizeof(anim::SkinnedVertex)};
}

void begin_frame(anim::Frame& frame, VkCommandBuffer cmd) {
    if (cmd == VK_NULL_HANDLE) throw InvalidInput("vulkan::begin_frame: the command buffer is VK_NULL_HANDLE");
    frame_of(frame).begin_external(cmd);
}
void end_frame(anim::Frame& frame) { frame_of(frame).end_external(); }
void submit_frame(anim::Frame& frame, const SubmitSync& sync) { frame_of(frame).submit(sync); }

// ---- Batch engine ---------------------------------------------------------------------------------
InterpolateBuffers mapped_buffers(const Engine& engine) {
    const detail::MappedBatch m = detail::mapped_batch(engine);
    if (m.n == 0) return {};
    return {{m.a, 0, m.n * 16}, {m.b, 0, m.n * 16}, {m.t, 0, m.n * 4}, {m.out, 0, m.n * 16}};
}

void record_batch(Engine& engine, VkCommandBuffer cmd, const DeviceBatchJob& job) {
    if (cmd == VK_NULL_HANDLE) throw InvalidInput("record_batch: the command buffer is VK_NULL_HANDLE");
    auto range = [](const BufferRange& r) { return detail::DeviceRange{r.buffer, r.offset, r.range}; };
    detail::record_device_batch(engine, cmd,
                                {job.op, job.mode, range(job.a), range(job.b), range(job.t), range(job.out), range(job.status), job.n});
}

void record_interpolate_mapped(Engine& engine, VkCommandBuffer cmd, GpuMode mode) {
    if (cmd == VK_NULL_HANDLE) throw InvalidInput("record_interpolate_mapped: the command buffer is VK_NULL_HANDLE");
    detail::record_mapped(engine, cmd, mode);
}

}  // namespace quatvk::vulkan
