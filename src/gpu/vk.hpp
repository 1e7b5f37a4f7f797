// The Vulkan API as quatvk's GPU layer sees it: headers without prototypes, and the core entry
// points as function pointers in namespace quatvk::gpu, filled from libvulkan.so.1 opened at run
// time. A machine without the Vulkan loader therefore gets a quatvk::Error naming the missing
// package (libvulkan1) instead of a program that does not start.
//
// Internal header: only src/gpu/*.cpp and other parts' GPU code include it, never include/quatvk/*.hpp.
// Code in namespace quatvk::gpu calls ctx.fn().vkCreateBuffer(...): the context's own table.
#pragma once

#ifndef VK_NO_PROTOTYPES
#define VK_NO_PROTOTYPES
#endif
#include <vulkan/vulkan.h>

namespace quatvk::gpu {

// Entry points by level. The loader-level ones are process-wide, from libvulkan.so.1 (or
// $QUATVK_VULKAN_LIBRARY) opened at run time. Instance- and device-level ones live in a table per
// Context (Functions), filled through vkGetInstanceProcAddr / vkGetDeviceProcAddr of that
// context's instance and device: an adopted device (quatvk/vulkan.hpp) is driven through the
// host application's loader functions (volk, a static loader, layers), never through a global
// table that another device filled. Add an entry point here (one line) to use it anywhere.
#define QUATVK_VK_LOADER_FUNCTIONS(X)           \
    X(vkGetInstanceProcAddr)                    \
    X(vkEnumerateInstanceVersion)               \
    X(vkEnumerateInstanceLayerProperties)       \
    X(vkEnumerateInstanceExtensionProperties)   \
    X(vkCreateInstance)

#define QUATVK_VK_INSTANCE_FUNCTIONS(X)         \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceProperties2)           \
    X(vkGetPhysicalDeviceFeatures)              \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkGetPhysicalDeviceFormatProperties)      \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)

#define QUATVK_VK_DEVICE_FUNCTIONS(X)           \
    X(vkDestroyDevice)                          \
    X(vkGetDeviceQueue)                         \
    X(vkDeviceWaitIdle)                         \
    X(vkQueueSubmit)                            \
    X(vkCreateCommandPool)                      \
    X(vkDestroyCommandPool)                     \
    X(vkAllocateCommandBuffers)                 \
    X(vkFreeCommandBuffers)                     \
    X(vkBeginCommandBuffer)                     \
    X(vkEndCommandBuffer)                       \
    X(vkResetCommandBuffer)                     \
    X(vkCmdBindPipeline)                        \
    X(vkCmdBindDescriptorSets)                  \
    X(vkCmdPushConstants)                       \
    X(vkCmdDispatch)                            \
    X(vkCmdPipelineBarrier)                     \
    X(vkCmdCopyBuffer)                          \
    X(vkCmdFillBuffer)                          \
    X(vkCreateFence)                            \
    X(vkDestroyFence)                           \
    X(vkWaitForFences)                          \
    X(vkResetFences)                            \
    X(vkGetFenceStatus)                         \
    X(vkCreateBuffer)                           \
    X(vkDestroyBuffer)                          \
    X(vkCreateBufferView)                       \
    X(vkDestroyBufferView)                      \
    X(vkGetBufferMemoryRequirements)            \
    X(vkAllocateMemory)                         \
    X(vkFreeMemory)                             \
    X(vkBindBufferMemory)                       \
    X(vkMapMemory)                              \
    X(vkUnmapMemory)                            \
    X(vkCreateShaderModule)                     \
    X(vkDestroyShaderModule)                    \
    X(vkCreatePipelineCache)                    \
    X(vkDestroyPipelineCache)                   \
    X(vkCreatePipelineLayout)                   \
    X(vkDestroyPipelineLayout)                  \
    X(vkCreateDescriptorSetLayout)              \
    X(vkDestroyDescriptorSetLayout)             \
    X(vkCreateComputePipelines)                 \
    X(vkDestroyPipeline)                        \
    X(vkCreateDescriptorPool)                   \
    X(vkDestroyDescriptorPool)                  \
    X(vkAllocateDescriptorSets)                 \
    X(vkFreeDescriptorSets)                     \
    X(vkUpdateDescriptorSets)                   \
    X(vkCreateQueryPool)                        \
    X(vkDestroyQueryPool)                       \
    X(vkCmdResetQueryPool)                      \
    X(vkCmdWriteTimestamp)                      \
    X(vkGetQueryPoolResults)

#define QUATVK_VK_DECLARE(name) extern PFN_##name name;
QUATVK_VK_LOADER_FUNCTIONS(QUATVK_VK_DECLARE)
#undef QUATVK_VK_DECLARE

// The instance- and device-level entry points of one instance and device.
struct Functions {
#define QUATVK_VK_MEMBER(name) PFN_##name name = nullptr;
    QUATVK_VK_INSTANCE_FUNCTIONS(QUATVK_VK_MEMBER)
    QUATVK_VK_DEVICE_FUNCTIONS(QUATVK_VK_MEMBER)
#undef QUATVK_VK_MEMBER
    // Fills the instance-level pointers through `gipa` (throws quatvk::Error naming a missing one).
    void load_instance(PFN_vkGetInstanceProcAddr gipa, VkInstance instance);
    // Fills the device-level pointers through vkGetDeviceProcAddr (load_instance first).
    void load_device(VkDevice device);
};

// Opens libvulkan.so.1 (or $QUATVK_VULKAN_LIBRARY) and fills the loader-level pointers (once;
// thread-safe). Throws quatvk::Error "Vulkan loader libvulkan.so.1 not found: install the Debian
// package libvulkan1 ..." when it is missing.
void load_vulkan();

// "VK_ERROR_DEVICE_LOST", ...
const char* result_name(VkResult r);

// Throws quatvk::Error for any result other than VK_SUCCESS (and VK_INCOMPLETE): the message
// names the call and the result, and says what it means for device loss and out-of-memory.
void check(VkResult r, const char* what);

}  // namespace quatvk::gpu
