// quatvk::gpu::Context: one Vulkan instance + device + compute queue, its entry points, and what
// every GPU job on it shares (descriptor pool, pipeline cache, set layouts). Made by quatvk, or
// built on the host application's objects (adopted: quatvk destroys only what it created). See
// compute.hpp for how to run work. Internal header; the public face is quatvk::Device.
#pragma once

#include "gpu/vk.hpp"

#include <quatvk/device.hpp>
#include <quatvk/rotation.hpp>  // quatvk::Error
#include <quatvk/vulkan_device.hpp>  // AdoptInfo, vulkan::SubmitSync

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace quatvk::gpu {

class ComputePipeline;  // compute.hpp
class PipelineCache;
struct Shader;
struct Specialization;

class Context {
public:
    // Creates instance, picks a device (QUATVK_DEVICE or options.device, else discrete >
    // integrated > virtual > CPU), a compute queue and the pools. Throws quatvk::Error naming what
    // is missing (loader, driver, compute queue) and the Debian package that brings it.
    explicit Context(const ContextOptions& options = {});
    // On the caller's instance, device and queue, through the caller's vkGetInstanceProcAddr.
    // Throws quatvk::Error for missing handles, a queue family without compute, Vulkan < 1.1.
    explicit Context(const AdoptInfo& adopt);
    // Own: destroys device, then the debug messenger, then the instance. Adopted: only the pools,
    // cache and layouts made here.
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const Functions& fn() const { return fn_; }  // this instance's and device's entry points
    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family() const { return queue_family_; }
    VkDescriptorPool descriptor_pool() const { return descriptor_pool_; }
    VkPipelineCache pipeline_cache() const { return pipeline_cache_; }
    const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
    const DeviceInfo& info() const { return info_; }

    // True when every buffer can live in host-visible, host-coherent memory that the device uses
    // directly (lavapipe, integrated GPUs): buffers are mapped and written in place. False on a
    // discrete GPU (or with ContextOptions::force_staging): device-local buffers plus staging.
    bool unified_memory() const { return unified_memory_; }

    // A memory type index with all of `required` (and `preferred` if there is one); throws if none.
    std::uint32_t memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                              VkMemoryPropertyFlags preferred = 0) const;

    // The descriptor set layout with the bindings in `bindings` (bit i: binding i; compute stage):
    // storage buffers, except those in `texel_mask`, which are uniform texel buffers. Made once
    // per shape and shared by every pipeline with it, so descriptor sets are interchangeable
    // between them.
    VkDescriptorSetLayout set_layout(std::uint32_t bindings, std::uint32_t texel_mask = 0);

    // The pipeline of `shader` with `specialization` (compute.hpp), made on first use and kept
    // until the device goes: the one pipeline cache of the jobs and engines on this device.
    ComputePipeline& pipeline(const Shader& shader, const Specialization& specialization);

    // Uniform texel buffers of R32G32B32A32_UINT and R32_UINT (what the texel-read shaders use)
    // are supported: on lavapipe texelFetch goes through the texture path, which gathers the
    // lanes, where an SSBO read is a loop over them (shaders/interpolate.glsl).
    bool texel_reads() const { return texel_reads_; }
    // Compute pipelines created on this device so far (ComputePipeline counts itself): what shows
    // that an engine added over a resident set creates none.
    std::size_t pipelines_made() const { return pipelines_made_; }
    void count_pipeline() { ++pipelines_made_; }
    // Bytes of the device buffers gpu::Buffer holds on this device now (Device::buffer_bytes).
    std::size_t buffer_bytes() const { return buffer_bytes_; }
    void count_buffer_bytes(std::ptrdiff_t delta) { buffer_bytes_ += std::size_t(delta); }

    // Serializes vkQueueSubmit (the queue is externally synchronized in Vulkan); for an adopted
    // device the host application's mutex when it gave one (AdoptInfo::queue_mutex).
    std::mutex& queue_mutex() { return *queue_mutex_; }
    // Serializes allocation from the shared descriptor pool (externally synchronized too).
    std::mutex& descriptor_mutex() { return descriptor_mutex_; }
    bool adopted() const { return adopted_; }

    // Seconds per timestamp tick (0 when the queue has no timestamps).
    double timestamp_period_s() const { return timestamp_period_s_; }

    bool validation_enabled() const { return validation_; }

    // How long a fence wait may take before the call throws (ContextOptions / AdoptInfo).
    double wait_timeout_seconds() const { return wait_timeout_s_; }
    std::uint64_t wait_timeout_ns() const { return static_cast<std::uint64_t>(wait_timeout_s_ * 1e9); }
    // Set once Vulkan reports VK_ERROR_DEVICE_LOST (by any engine on this context): from then on
    // every begin() throws at once instead of touching the device again.
    bool lost() const { return lost_.load(std::memory_order_relaxed); }
    void mark_lost() { lost_.store(true, std::memory_order_relaxed); }
    // Throws quatvk::Error when lost() (names the device); `what` is the operation refused.
    void check_not_lost(const char* what) const;
    // check(r, what), marking the context lost first when r is VK_ERROR_DEVICE_LOST.
    void check_device(VkResult r, const char* what);

    // The most bytes one allocation of memory type `type` may have: the smaller of
    // maxMemoryAllocationSize (Vulkan 1.1; unknown before) and the size of the type's heap.
    std::uint64_t max_allocation_bytes(std::uint32_t type) const;
    // The largest such size over every memory type (a quick refusal before creating a buffer).
    std::uint64_t max_allocation_bytes() const;

    // Optional device features enabled at creation where the device supports them.
    bool shader_int64() const { return shader_int64_; }  // 64-bit integers in shaders

private:
    void pick_device(const std::string& request);
    void describe_device();       // properties, limits, memory, timestamps of physical_
    void create_shared_objects();  // descriptor pool, pipeline cache
    bool has_unified_memory(bool force_staging);  // reads memory_ too
    void destroy() noexcept;

    Functions fn_;
    bool adopted_ = false;

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    PFN_vkDestroyDebugUtilsMessengerEXT destroy_messenger_ = nullptr;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_ = 0;
    VkDescriptorPool descriptor_pool_ = VK_NULL_HANDLE;
    VkPipelineCache pipeline_cache_ = VK_NULL_HANDLE;
    std::vector<std::pair<std::uint64_t, VkDescriptorSetLayout>> set_layouts_;  // key: n << 32 | texel mask
    std::mutex layout_mutex_;
    std::unique_ptr<PipelineCache> pipelines_;
    std::mutex own_queue_mutex_;
    std::mutex* queue_mutex_ = &own_queue_mutex_;
    std::mutex descriptor_mutex_;
    bool unified_memory_ = false;
    bool validation_ = false;
    bool shader_int64_ = false;
    bool texel_reads_ = false;
    double timestamp_period_s_ = 0;
    double wait_timeout_s_ = 120.0;
    std::atomic<bool> lost_{false};
    std::atomic<std::size_t> pipelines_made_{0};
    std::atomic<std::size_t> buffer_bytes_{0};
    std::uint64_t max_memory_allocation_size_ = 0;  // 0: unknown (Vulkan 1.0)
    DeviceInfo info_;
};

// What the loader sees, without creating a device (for `quatvk devices`). Throws like Context.
std::vector<DeviceInfo> enumerate_devices();

}  // namespace quatvk::gpu
