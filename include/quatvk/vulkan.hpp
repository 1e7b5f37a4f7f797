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
//   quatvk::anim::AnimationEngine crowd(device);       // pipelines, once
//   crowd.upload(set);                                 // the resident set, once
//   // frames in flight: a Frame and its pose buffers per frame slot, over the one engine
//   struct Slot { quatvk::anim::Frame frame; quatvk::anim::ModelPoses model, skin; };
//   Slot slot[3] = {{quatvk::anim::Frame(crowd), crowd.make_model_poses(instances),
//                    crowd.make_model_poses(instances)}, ...};
//   // per frame k, in the renderer's command buffer (after slot k's fence):
//   Slot& s = slot[k % 3];
//   quatvk::vulkan::begin_frame(s.frame, cmd);
//   s.frame.add(quatvk::anim::PoseJob{instances, &s.model, &s.skin});  // a JobResult: check it
//   quatvk::vulkan::end_frame(s.frame);
//   quatvk::vulkan::barrier_before_read(device, cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT);
//   // bind quatvk::vulkan::buffer(s.skin) (buffer / offset / range) as a storage buffer and draw
//
// Requirements on an adopted device: Vulkan 1.1, a queue family with compute (the one given), the
// core storage-buffer support every Vulkan device has. Optional: shaderInt64 (faster shaders on
// lavapipe, same results), timestamp queries (timings only). No extension is needed.
//
// Synchronisation of GPU-resident results, two ways:
//  1. quatvk submits: Frame::run / Engine::run wait on a fence of their own; Frame::submit (or
//     submit_frame below, with the caller's semaphores) and Engine::submit return at once.
//  2. quatvk records: begin_frame / end_frame (and record_interpolate_mapped) put quatvk's work into
//     the caller's command buffer (uploads on a discrete GPU included; nothing is submitted).
//     Before anything reads the results, the caller records the barrier barrier_before_read()
//     records: compute-shader write → the reader's stage, shader read (vertex shader, compute
//     shader, or transfer). quatvk's recorded work begins with an execution barrier after
//     everything recorded before it, so earlier reads of the same buffers in that command buffer
//     are safe.
// A frame's buffers (its pose buffers, its instance records) are single-buffered: its work must
// have completed (the caller's fence for that frame) before the same Frame records again. Frames
// in flight are several Frames, each with its own pose buffers, over one engine (or engines over
// one anim::ResidentSet): the set is uploaded once and its pipelines are shared.
#pragma once

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/vulkan_device.hpp>
#include <quatvk/device.hpp>
#include <quatvk/engine.hpp>

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>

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
// reader_stages: shader stages (VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, ..._COMPUTE_SHADER_BIT, ...),
// VK_PIPELINE_STAGE_VERTEX_INPUT_BIT (the skin cache bound as vertices) and/or
// VK_PIPELINE_STAGE_TRANSFER_BIT; the access mask follows from them.
void barrier_before_read(const Device& device, VkCommandBuffer cmd, VkPipelineStageFlags reader_stages);

// ---- GPU-driven input (anim::PoseJob and anim::SampleJob gpu_instances) ---------------------
// A renderer that culls and picks its instances on the GPU hands quatvk its list and count as they
// lie in its own buffers; quatvk never reads them on the host.
//  - `instances`: capacity records, each an anim::Instance as laid out in C++ (skeleton, clip:
//    uint32; time: float; wrap: uint32, 0 clamp, 1 loop — 16 bytes).
//  - `count`: one uint32, the number of records this frame (records past min(count, capacity) are
//    not read, their output slots not written).
//  - Output: a slot layout (AnimationEngine::make_model_slots, make_local_slots): instance i's joints start at
//    i · the set's largest skeleton's joint count. A record the host would refuse (skeleton or
//    clip out of range, NaN time, infinite time with loop, an unknown wrap, a clip animating
//    joints its skeleton lacks) gets identity transforms in its slot.
//  - Times are clamped/wrapped on the GPU as clip_time() does (loop: within float rounding of it).
//  - Every instance takes the general (serial) path, whatever its clip.
// The job records a memory barrier from the caller's compute-shader and transfer writes recorded
// before it, then one dispatch per page of the set. validate() refuses a capacity over the slots
// or one binding, ranges too short or misaligned, and a null buffer.
struct GpuInstances {
    BufferRange instances;     // capacity × 16 bytes (storage buffer usage)
    BufferRange count;         // at least 4 bytes (storage buffer usage)
    std::size_t capacity = 0;
};

// ---- Animation stages (anim_jobs.hpp) ---------------------------------------------------------
// A pose buffer as a storage-buffer range (three vec4 per joint; instance i from first_joint()[i]).
BufferRange buffer(const anim::LocalPoses& poses);
BufferRange buffer(const anim::ModelPoses& poses);
// Morph weights (one float per weight; instance i from first_weight()[i]).
BufferRange buffer(const anim::MorphWeights& weights);
// The skin cache's output (anim::SkinMeshJob): anim::SkinnedVertex records (48 bytes: position,
// normal, tangent as vec4), a storage buffer with VK_BUFFER_USAGE_VERTEX_BUFFER_BIT: bind it with
// vkCmdBindVertexBuffers (offset) after barrier_before_read(..., VK_PIPELINE_STAGE_VERTEX_INPUT_BIT).
BufferRange buffer(const anim::SkinnedVertices& vertices);
// A frame recorded into the caller's command buffer: begin_frame instead of Frame::begin (it
// waits for the frame's own last submission, if any), the jobs added as usual, end_frame instead
// of Frame::run (nothing submitted, no read-back: the outputs stay on the GPU; the host views are
// not updated).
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
// Records run(MappedInterpolateJob{mode})'s work into `cmd` (uploads where staged); out stays on
// the GPU.
void record_interpolate_mapped(Engine& engine, VkCommandBuffer cmd, GpuMode mode);

// A batch job whose operands lie in the caller's storage buffers, n elements each, laid out as the
// host jobs' spans (engine.hpp): quaternions x,y,z,w (16 bytes); t one float (4); points and
// translations as vec4 (16, w ignored); to-matrix's output a Mat3x4 (48); normalize's status one
// uint32 per element (InputStatus values). Every operand is per element (constants are the host
// jobs'), interpolation takes the shader that extrapolates (any t), and invalid elements get each
// operation's documented output, not counted.
//   interpolate: a, b, t → out          compose: a ⊗ b → out       rotate: a (q), b (points) → out
//   to_matrix: a (q), b (translations; VK_NULL_HANDLE: none) → out   normalize: a → out, status
struct DeviceBatchJob {
    GpuOp op = GpuOp::interpolate;
    GpuMode mode = GpuMode::slerp;  // interpolate only
    BufferRange a = {}, b = {}, t = {}, out = {}, status = {};
    std::size_t n = 0;  // 0: nothing is recorded
};
// Records the job into `cmd`: a memory barrier after the caller's compute-shader and transfer
// writes, then its dispatches (chunks within one binding, at most 64 of them: about 1.8e8
// elements on lavapipe). out (and status) stay on the GPU: barrier_before_read before reading
// them. Throws InvalidInput for a null buffer, a range shorter than n elements, an offset not a
// multiple of minStorageBufferOffsetAlignment, or too many chunks. As record_interpolate_mapped,
// the work recorded by the engine's previous record call must have completed first.
void record_batch(Engine& engine, VkCommandBuffer cmd, const DeviceBatchJob& job);

}  // namespace vulkan
}  // namespace quatvk
