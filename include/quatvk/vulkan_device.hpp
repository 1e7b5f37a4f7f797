// The Vulkan-typed parts of the device level: AdoptInfo (the host application's objects that
// Device::adopt builds a quatvk Device on) and vulkan::SubmitSync (the semaphores of a frame
// quatvk submits). quatvk/vulkan.hpp, which includes this, has the rest of the embedding
// interface; this header stands alone so that the GPU layer (src/gpu) includes no engine header.
// Threading: plain data.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <mutex>

namespace quatvk {

// The host application's Vulkan objects for Device::adopt. They must outlive every quatvk Device
// handle and engine made from them; quatvk destroys none of them.
struct AdoptInfo {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;  // must have VK_QUEUE_COMPUTE_BIT
    VkQueue queue = VK_NULL_HANDLE;  // a queue of that family
    // The caller's loader entry point; nullptr: the one of libvulkan.so.1. Every other function
    // quatvk calls is obtained through it and vkGetDeviceProcAddr.
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    // Features the caller enabled at vkCreateDevice that quatvk may use.
    bool shader_int64 = false;
    // Held around every vkQueueSubmit of quatvk's when the caller submits to the same queue from
    // other threads; nullptr: quatvk's own mutex (the caller then must not submit to the queue
    // while a quatvk call runs on another thread).
    std::mutex* queue_mutex = nullptr;
    // Device-local buffers with staging even where memory is host-visible (tests the discrete path).
    bool force_staging = false;
    // As ContextOptions::wait_timeout_seconds: how long quatvk waits for its own submissions.
    double wait_timeout_seconds = 120.0;
};

namespace vulkan {

// quatvk submits the frame itself and returns without waiting: `signal` (if not null) is signalled
// when the pose is written — a timeline semaphore to `signal_value` when that is non-zero, else a
// binary one; `wait` (if not null) is waited on at `wait_stage` before the frame starts (value
// `wait_value` for a timeline semaphore). The next call on the engine waits for the frame first.
// The semaphores must outlive quatvk's submission, not just the signal: destroy them only after
// the engine's next call (or its destruction) has waited for the frame — seeing the signal on
// the host's side is not enough (lavapipe may still be signalling when the waiter wakes).
struct SubmitSync {
    VkSemaphore wait = VK_NULL_HANDLE;
    std::uint64_t wait_value = 0;
    VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    VkSemaphore signal = VK_NULL_HANDLE;
    std::uint64_t signal_value = 0;
};

}  // namespace vulkan
}  // namespace quatvk
