// quatvk/vulkan.hpp: a Device's raw handles and the barrier a reader of quatvk's results records.
// (The engines' buffer views and recording live beside each engine: engine.cpp, gpu_sampler.cpp.)
#include <quatvk/vulkan.hpp>

#include "gpu/context.hpp"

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
    if (reader_stages & ~transfer) mb.dstAccessMask |= VK_ACCESS_SHADER_READ_BIT;
    d.context()->fn().vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, reader_stages, 0, 1, &mb, 0,
                                           nullptr, 0, nullptr);
}

}  // namespace quatvk::vulkan
