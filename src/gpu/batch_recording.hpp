// What quatvk/vulkan.hpp's implementation (src/vulkan/interop.cpp) asks of the batch engine, whose
// Impl stays private to engine.cpp. Internal header.
#pragma once

#include <quatvk/engine.hpp>

#include <vulkan/vulkan.h>

#include <cstddef>

namespace quatvk::detail {

// The zero-copy buffers of Engine::map_interpolate(n): a, b, t, out (n = 0 before any).
struct MappedBatch {
    VkBuffer a = VK_NULL_HANDLE, b = VK_NULL_HANDLE, t = VK_NULL_HANDLE, out = VK_NULL_HANDLE;
    std::size_t n = 0;
};
MappedBatch mapped_batch(const Engine& engine);
// run(MappedInterpolateJob{mode})'s work recorded into the caller's command buffer (a pending
// batch finished first); out stays on the device.
void record_mapped(Engine& engine, VkCommandBuffer cmd, GpuMode mode);

// A batch operation on the caller's buffers (quatvk/vulkan.hpp DeviceBatchJob, without its
// header's types): each operand a buffer, offset and byte range.
struct DeviceRange {
    VkBuffer buffer = VK_NULL_HANDLE;
    std::size_t offset = 0, range = 0;
};
struct DeviceBatch {
    GpuOp op = GpuOp::interpolate;
    GpuMode mode = GpuMode::slerp;
    DeviceRange a, b, t, out, status;
    std::size_t n = 0;
};
// Checks it (InvalidInput naming the operand) and records it into `cmd`: a barrier after the
// caller's writes, then its dispatches, chunk by chunk within one binding.
void record_device_batch(Engine& engine, VkCommandBuffer cmd, const DeviceBatch& job);

}  // namespace quatvk::detail
