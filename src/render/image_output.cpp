// Pictures into an image that is read back (renderer.hpp Offscreen), and written as PNG: the
// offscreen target, the copy into the read-back buffer, Image::save_png.
#include "render/core.hpp"

#include <stb_image_write.h>

#include <algorithm>

namespace quatvk::render {

// The colour image (in TRANSFER_SRC_OPTIMAL) into the read-back buffer, host-readable after.
void Core::copy_to_readback(VkImage image, VkExtent2D extent) {
    ensure(readback, VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    fn.vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &region);
    auto mb = info<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    fn.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

Image Core::read_back(VkExtent2D extent, bool bgra) const {
    Image out;
    out.width = extent.width;
    out.height = extent.height;
    const auto* px = static_cast<const std::uint8_t*>(readback.mapped);
    out.rgba.assign(px, px + std::size_t(extent.width) * extent.height * 4);
    if (bgra)
        for (std::size_t i = 0; i < out.rgba.size(); i += 4) std::swap(out.rgba[i], out.rgba[i + 2]);
    return out;
}

// ---------------------------------------------------------------------------------------------
// Offscreen
// ---------------------------------------------------------------------------------------------
struct Offscreen::Impl {
    Core core;
    VkExtent2D extent{};
    VkImage color = VK_NULL_HANDLE, depth = VK_NULL_HANDLE;
    VkDeviceMemory color_memory = VK_NULL_HANDLE, depth_memory = VK_NULL_HANDLE;
    VkImageView color_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;

    void destroy() noexcept {
        Core& c = core;
        if (c.dev) {
            c.fn.vkDeviceWaitIdle(c.dev);
            if (framebuffer) c.fn.vkDestroyFramebuffer(c.dev, framebuffer, nullptr);
            for (VkImageView v : {color_view, depth_view})
                if (v) c.fn.vkDestroyImageView(c.dev, v, nullptr);
            for (VkImage i : {color, depth})
                if (i) c.fn.vkDestroyImage(c.dev, i, nullptr);
            for (VkDeviceMemory m : {color_memory, depth_memory})
                if (m) c.fn.vkFreeMemory(c.dev, m, nullptr);
        }
        c.destroy();
    }
};

Offscreen::Offscreen(std::uint32_t width, std::uint32_t height) : impl_(std::make_unique<Impl>()) {
    Impl& r = *impl_;
    Core& c = r.core;
    try {
        c.create_instance({});
        c.create_device(false, {});
        const std::uint32_t limit = c.properties.limits.maxImageDimension2D;
        if (width == 0 || height == 0 || width > limit || height > limit)
            throw Error("render: image size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1.." +
                        std::to_string(limit) + " (this device's maxImageDimension2D)");
        r.extent = {width, height};
        c.create_pipelines(VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        c.image(r.extent, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                VK_IMAGE_ASPECT_COLOR_BIT, r.color, r.color_memory, r.color_view);
        c.image(r.extent, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT,
                r.depth, r.depth_memory, r.depth_view);
        const VkImageView views[2] = {r.color_view, r.depth_view};
        auto fb = info<VkFramebufferCreateInfo>(VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO);
        fb.renderPass = c.pass;
        fb.attachmentCount = 2;
        fb.pAttachments = views;
        fb.width = width;
        fb.height = height;
        fb.layers = 1;
        ok(c.fn.vkCreateFramebuffer(c.dev, &fb, nullptr, &r.framebuffer), "vkCreateFramebuffer");
    } catch (...) {
        r.destroy();
        throw;
    }
}

Offscreen::~Offscreen() { impl_->destroy(); }
Device& Offscreen::device() { return *impl_->core.quatvk; }
std::string Offscreen::device_name() const { return impl_->core.properties.deviceName; }
std::uint64_t Offscreen::validation_messages() const { return g_messages.load(); }

Image Offscreen::draw(const Scene& scene) {
    Impl& r = *impl_;
    Core& c = r.core;
    begin_commands(c);
    c.record(r.framebuffer, r.extent, scene);
    c.copy_to_readback(r.color, r.extent);
    ok(c.fn.vkEndCommandBuffer(c.cmd), "vkEndCommandBuffer");
    auto si = info<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
    si.commandBufferCount = 1;
    si.pCommandBuffers = &c.cmd;
    ok(c.fn.vkResetFences(c.dev, 1, &c.fence), "vkResetFences");
    ok(c.fn.vkQueueSubmit(c.queue, 1, &si, c.fence), "vkQueueSubmit");
    ok(c.fn.vkWaitForFences(c.dev, 1, &c.fence, VK_TRUE, 60'000'000'000ull), "vkWaitForFences");
    return c.read_back(r.extent, false);
}

void Image::save_png(const std::filesystem::path& file) const {
    if (!stbi_write_png(file.string().c_str(), int(width), int(height), 4, rgba.data(), int(width * 4)))
        throw Error(file.string() + ": cannot write the PNG");
}

}  // namespace quatvk::render
