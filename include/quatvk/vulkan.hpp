// quatvk on the host application's Vulkan device, with results that stay on the GPU.
//
// The only public header that includes <vulkan/vulkan.h> (define VK_NO_PROTOTYPES before it when
// you use volk). Everything here is optional: the other headers work without it.
//
//   quatvk::AdoptInfo info{};                    // the renderer's own objects; it keeps them
//   info.instance = instance; info.physical_device = gpu; info.device = device;
//   info.queue_family = family; info.queue = queue;   // a family with VK_QUEUE_COMPUTE_BIT
//   info.get_instance_proc_addr = vkGetInstanceProcAddr;  // volk's, a static loader's, ...
//   info.shader_int64 = enabled_features.shaderInt64;     // what the device was created with
//   quatvk::Device device = quatvk::Device::adopt(info);
//   quatvk::anim::AnimationEngine crowd(device);
//   crowd.upload(set);
//   // per frame, in the renderer's command buffer (after the previous frame's fence):
//   quatvk::vulkan::PoseBuffers pose = quatvk::vulkan::record_sample(crowd, cmd, instances);
//   quatvk::vulkan::barrier_before_read(cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT);
//   // bind pose.skinning.buffer / offset / range as a storage buffer and draw
//
// Requirements on an adopted device: Vulkan 1.1, a queue family with compute (the one given), the
// core storage-buffer support every Vulkan device has. Optional: shaderInt64 (faster shaders on
// lavapipe, same results), timestamp queries (timings only). No extension is needed.
//
// Synchronisation of GPU-resident results, two ways:
//  1. quatvk submits: Engine and AnimationEngine calls submit to the given queue and wait on a
//     fence of their own before they return (sample(), interpolate_mapped()), or, with
//     submit_sample(), return at once and signal the caller's semaphore (binary, or timeline with
//     a value) for the renderer's submission to wait on.
//  2. quatvk records: record_sample() / record_interpolate_mapped() put quatvk's work into the
//     caller's command buffer (uploads on a discrete GPU included; nothing is submitted). Before
//     anything reads the results, the caller records the barrier barrier_before_read() records:
//     compute-shader write → the reader's stage, shader read (vertex shader, compute shader, or
//     transfer). quatvk's recorded work begins with an execution barrier after everything recorded
//     before it, so earlier reads of the same buffers in that command buffer are safe.
// Either way the engine's buffers are single-buffered: the work of one frame must have completed
// (the frame's fence) before the same engine records, submits or samples again, and the instance
// records are written by the host during record_sample(). A renderer with several frames in
// flight uses one AnimationEngine per frame slot, all over one anim::ResidentSet (the set
// uploaded once, its pipelines shared; quatvk/anim_resident.hpp).
#pragma once

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/vulkan_device.hpp>
#include <quatvk/device.hpp>
#include <quatvk/engine.hpp>

#include <vulkan/vulkan.h>

#include <cstdint>
#include <mutex>
#include <span>

namespace quatvk {

namespace vulkan {

// A storage-buffer range: bind it as VkDescriptorBufferInfo{buffer, offset, range}.
struct BufferRange {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize range = 0;
};

// The raw handles of a Device (for the caller's own work on quatvk's device).
VkInstance instance(const Device& device);
VkPhysicalDevice physical_device(const Device& device);
VkDevice device(const Device& device);
VkQueue queue(const Device& device);
std::uint32_t queue_family(const Device& device);

// Records the barrier that makes quatvk's compute-shader writes visible to shader reads (or
// transfer reads) at `reader_stages` later in the same queue: the one rule a reader must follow.
// reader_stages: shader stages (VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, ..._COMPUTE_SHADER_BIT, ...)
// and/or VK_PIPELINE_STAGE_TRANSFER_BIT; the access mask follows from them.
void barrier_before_read(const Device& device, VkCommandBuffer cmd, VkPipelineStageFlags reader_stages);

// ---- Animation: the pose of the last sample / record_sample / submit_sample ------------------
// Each output holds three vec4 rows per joint (Mat3x4 rows, or an anim::Transform), joints of
// instance i from first_joint[i]; ranges cover exactly the joints of that batch. `local` is empty
// (VK_NULL_HANDLE) unless write_local; `skinning` equals `model` where no skeleton has inverse
// binds. The buffers stay valid until the next call that samples, or upload().
struct PoseBuffers {
    std::span<const std::uint32_t> first_joint;
    BufferRange local, model, skinning;
};
PoseBuffers pose_buffers(const anim::AnimationEngine& engine);

// Validates the instances (as sample(); throws InvalidInput), writes them, and records the whole
// frame (instance upload where staged, sampling, hierarchy, skinning) into `cmd`, which the caller
// submits. The host view of sample() is not updated. Returns pose_buffers().
PoseBuffers record_sample(anim::AnimationEngine& engine, VkCommandBuffer cmd,
                          std::span<const anim::Instance> instances);

// GPU-driven input: a renderer that culls and picks its instances on the GPU hands quatvk its
// list and count as they lie in its own buffers; quatvk never reads them on the host.
//  - `instances`: capacity records, each an anim::Instance as laid out in C++ (skeleton, clip:
//    uint32; time: float; wrap: uint32, 0 clamp, 1 loop — 16 bytes).
//  - `count`: one uint32, the number of records this frame (records past min(count, capacity) are
//    not read, their output slots not written).
//  - Output: instance i's joints start at first_joint[i] = i · the set's largest skeleton's joint
//    count (the ranges cover capacity such slots). A record the host would refuse (skeleton or
//    clip out of range, NaN time, infinite time with loop, an unknown wrap, a clip animating
//    joints its skeleton lacks) gets identity transforms in its slot.
//  - Times are clamped/wrapped on the GPU as clip_time() does (loop: within float rounding of it).
//  - Every instance takes the general (serial) path, whatever its clip.
// Records, into `cmd`, a memory barrier from the caller's compute-shader and transfer writes
// recorded before it, then the frame. Throws InvalidInput for a capacity over one output binding,
// ranges too short or misaligned, a null buffer, or before upload/use.
struct GpuInstances {
    BufferRange instances;     // capacity × 16 bytes (storage buffer usage)
    BufferRange count;         // at least 4 bytes (storage buffer usage)
    std::size_t capacity = 0;  // 0: nothing is recorded
};
PoseBuffers record_sample_indirect(anim::AnimationEngine& engine, VkCommandBuffer cmd, const GpuInstances& input);

// quatvk submits the frame itself and returns without waiting, with `sync`'s semaphores
// (SubmitSync, quatvk/vulkan_device.hpp: what they are and how long they must live). The next
// call on the engine waits for the frame first.
PoseBuffers submit_sample(anim::AnimationEngine& engine, std::span<const anim::Instance> instances,
                          const SubmitSync& sync);

// ---- Animation stages (anim_jobs.hpp) ---------------------------------------------------------
// A pose buffer as a storage-buffer range (three vec4 per joint; instance i from first_joint()[i]).
BufferRange buffer(const anim::LocalPoses& poses);
BufferRange buffer(const anim::ModelPoses& poses);
// A frame recorded into the caller's command buffer: begin_frame instead of Frame::begin, the
// jobs added as usual, end_frame instead of Frame::run (nothing submitted, no read-back: the
// outputs stay on the GPU; the host views are not updated).
void begin_frame(anim::Frame& frame, VkCommandBuffer cmd);
void end_frame(anim::Frame& frame);
// Frame::submit with semaphores: the frame begun by Frame::begin is submitted by quatvk, waiting
// on / signalling `sync`'s semaphores; Frame::wait() or ready() then as after Frame::submit().
void submit_frame(anim::Frame& frame, const SubmitSync& sync);

// ---- Batch engine: the buffers of map_interpolate(n) -----------------------------------------
struct InterpolateBuffers {
    BufferRange a, b, t, out;  // 16, 16, 4 and 16 bytes per element
};
InterpolateBuffers mapped_buffers(const Engine& engine);
// Records interpolate_mapped(mode) into `cmd` (uploads where staged); out stays on the GPU.
void record_interpolate_mapped(Engine& engine, VkCommandBuffer cmd, GpuMode mode);

}  // namespace vulkan
}  // namespace quatvk
