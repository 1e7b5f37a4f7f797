// The renderer's window target (renderer.hpp): GLFW for the window and its Vulkan surface, a
// swapchain on the renderer's device, which quatvk shares (Device::adopt).
#include "render/core.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstring>

namespace quatvk::render {

struct Window::Impl {
    Core core;
    GLFWwindow* window = nullptr;
    bool glfw = false;
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    bool bgra = false, copyable = false;
    VkExtent2D extent{};
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    VkImage depth = VK_NULL_HANDLE;
    VkDeviceMemory depth_memory = VK_NULL_HANDLE;
    VkImageView depth_view = VK_NULL_HANDLE;
    VkSemaphore acquired[Core::kSlots] = {};  // per frame slot: the next frame may acquire while the last waits
    std::uint64_t frames = 0;                  // frames submitted; frame k uses slot k % kSlots
    std::vector<VkSemaphore> rendered;  // one per swapchain image: present may still wait on the last one
    WindowInput input;
    bool stale = false;  // the swapchain no longer matches the window
    double last_x = 0, last_y = 0;

    void destroy_swapchain() noexcept {
        Core& c = core;
        if (!c.dev) return;
        c.fn.vkDeviceWaitIdle(c.dev);
        for (VkFramebuffer f : framebuffers) c.fn.vkDestroyFramebuffer(c.dev, f, nullptr);
        for (VkSemaphore s : rendered) c.fn.vkDestroySemaphore(c.dev, s, nullptr);
        rendered.clear();
        for (VkImageView v : views) c.fn.vkDestroyImageView(c.dev, v, nullptr);
        framebuffers.clear();
        views.clear();
        images.clear();
        if (depth_view) c.fn.vkDestroyImageView(c.dev, depth_view, nullptr);
        if (depth) c.fn.vkDestroyImage(c.dev, depth, nullptr);
        if (depth_memory) c.fn.vkFreeMemory(c.dev, depth_memory, nullptr);
        depth_view = VK_NULL_HANDLE;
        depth = VK_NULL_HANDLE;
        depth_memory = VK_NULL_HANDLE;
    }

    // (Re)creates the swapchain for the window's current size; a minimized window has none.
    void create_swapchain() {
        Core& c = core;
        destroy_swapchain();
        VkSurfaceCapabilitiesKHR caps{};
        ok(c.fn.vkGetPhysicalDeviceSurfaceCapabilitiesKHR(c.physical, surface, &caps), "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
        int w = 0, h = 0;
        glfwGetFramebufferSize(window, &w, &h);
        extent = caps.currentExtent.width != 0xffffffffu ? caps.currentExtent : VkExtent2D{std::uint32_t(w), std::uint32_t(h)};
        extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
        if (w == 0 || h == 0 || extent.width == 0 || extent.height == 0) {
            extent = {0, 0};
            return;
        }
        copyable = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
        auto si = info<VkSwapchainCreateInfoKHR>(VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR);
        si.surface = surface;
        si.minImageCount = caps.maxImageCount ? std::min(caps.minImageCount + 1, caps.maxImageCount) : caps.minImageCount + 1;
        si.imageFormat = format;
        si.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
        si.imageExtent = extent;
        si.imageArrayLayers = 1;
        si.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (copyable ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
        si.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
        si.preTransform = caps.currentTransform;
        si.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                                ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                                : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
        si.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always there
        si.clipped = VK_TRUE;
        si.oldSwapchain = swapchain;
        VkSwapchainKHR next = VK_NULL_HANDLE;
        ok(c.fn.vkCreateSwapchainKHR(c.dev, &si, nullptr, &next), "vkCreateSwapchainKHR");
        if (swapchain) c.fn.vkDestroySwapchainKHR(c.dev, swapchain, nullptr);
        swapchain = next;
        std::uint32_t n = 0;
        c.fn.vkGetSwapchainImagesKHR(c.dev, swapchain, &n, nullptr);
        images.resize(n);
        c.fn.vkGetSwapchainImagesKHR(c.dev, swapchain, &n, images.data());
        c.image(extent, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, depth,
                depth_memory, depth_view);
        for (VkImage image : images) {
            auto vi = info<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
            vi.image = image;
            vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
            vi.format = format;
            vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            VkImageView view = VK_NULL_HANDLE;
            ok(c.fn.vkCreateImageView(c.dev, &vi, nullptr, &view), "vkCreateImageView");
            views.push_back(view);
            const VkImageView attachments[2] = {view, depth_view};
            auto fb = info<VkFramebufferCreateInfo>(VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO);
            fb.renderPass = c.pass;
            fb.attachmentCount = 2;
            fb.pAttachments = attachments;
            fb.width = extent.width;
            fb.height = extent.height;
            fb.layers = 1;
            VkFramebuffer framebuffer = VK_NULL_HANDLE;
            ok(c.fn.vkCreateFramebuffer(c.dev, &fb, nullptr, &framebuffer), "vkCreateFramebuffer");
            framebuffers.push_back(framebuffer);
            auto sem = info<VkSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO);
            VkSemaphore done = VK_NULL_HANDLE;
            ok(c.fn.vkCreateSemaphore(c.dev, &sem, nullptr, &done), "vkCreateSemaphore");
            rendered.push_back(done);
        }
        stale = false;
    }

    void destroy() noexcept {
        Core& c = core;
        destroy_swapchain();
        if (c.dev) {
            if (swapchain) c.fn.vkDestroySwapchainKHR(c.dev, swapchain, nullptr);
            for (VkSemaphore a : acquired)
                if (a) c.fn.vkDestroySemaphore(c.dev, a, nullptr);
        }
        if (surface && c.instance) c.fn.vkDestroySurfaceKHR(c.instance, surface, nullptr);
        c.destroy();
        if (window) glfwDestroyWindow(window);
        if (glfw) glfwTerminate();
    }

    static Impl& of(GLFWwindow* w) { return *static_cast<Impl*>(glfwGetWindowUserPointer(w)); }
};

Window::Window(std::uint32_t width, std::uint32_t height, const std::string& title) : impl_(std::make_unique<Impl>()) {
    Impl& r = *impl_;
    Core& c = r.core;
    try {
        if (!glfwInit())
            throw Error("view: no display to open a window on (DISPLAY unset?): use `quatvk render` for pictures "
                        "without one, or run the viewer under xvfb-run");
        r.glfw = true;
        if (!glfwVulkanSupported())
            throw Error("view: GLFW finds no Vulkan surface support (loader or window-system extensions missing)");
        std::uint32_t n = 0;
        const char** names = glfwGetRequiredInstanceExtensions(&n);
        c.create_instance(std::vector<const char*>(names, names + n));
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        r.window = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
        if (!r.window) throw Error("view: cannot create a " + std::to_string(width) + "x" + std::to_string(height) + " window");
        ok(glfwCreateWindowSurface(c.instance, r.window, nullptr, &r.surface), "glfwCreateWindowSurface");
        c.create_device(true, [&](VkPhysicalDevice pd, std::uint32_t family) {
            VkBool32 yes = VK_FALSE;
            return c.fn.vkGetPhysicalDeviceSurfaceSupportKHR(pd, family, r.surface, &yes) == VK_SUCCESS && yes;
        });
        std::uint32_t count = 0;
        c.fn.vkGetPhysicalDeviceSurfaceFormatsKHR(c.physical, r.surface, &count, nullptr);
        std::vector<VkSurfaceFormatKHR> formats(count);
        c.fn.vkGetPhysicalDeviceSurfaceFormatsKHR(c.physical, r.surface, &count, formats.data());
        if (formats.empty()) throw Error("view: the window's surface offers no format");
        r.format = formats.front().format;
        for (VkFormat want : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM})
            for (const VkSurfaceFormatKHR& f : formats)
                if (f.format == want) r.format = want;
        r.bgra = r.format == VK_FORMAT_B8G8R8A8_UNORM || r.format == VK_FORMAT_B8G8R8A8_SRGB;
        c.create_pipelines(r.format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
        auto si = info<VkSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO);
        for (VkSemaphore& a : r.acquired) ok(c.fn.vkCreateSemaphore(c.dev, &si, nullptr, &a), "vkCreateSemaphore");
        r.create_swapchain();
        glfwSetWindowUserPointer(r.window, &r);
        glfwSetKeyCallback(r.window, [](GLFWwindow* w, int key, int, int action, int) {
            if (action == GLFW_PRESS || action == GLFW_REPEAT) Impl::of(w).input.keys.push_back(key);
        });
        glfwSetScrollCallback(r.window, [](GLFWwindow* w, double, double dy) { Impl::of(w).input.scroll += float(dy); });
        glfwSetCursorPosCallback(r.window, [](GLFWwindow* w, double x, double y) {
            Impl& me = Impl::of(w);
            if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
                me.input.drag += glm::vec2(float(x - me.last_x), float(y - me.last_y));
            me.last_x = x;
            me.last_y = y;
        });
        glfwSetFramebufferSizeCallback(r.window, [](GLFWwindow* w, int, int) {
            Impl::of(w).stale = true;
            Impl::of(w).input.resized = true;
        });
    } catch (...) {
        r.destroy();
        throw;
    }
}

Window::~Window() { impl_->destroy(); }
Device& Window::device() { return *impl_->core.quatvk; }
std::string Window::device_name() const { return impl_->core.properties.deviceName; }
bool Window::open() const { return !glfwWindowShouldClose(impl_->window); }
void Window::close() { glfwSetWindowShouldClose(impl_->window, GLFW_TRUE); }
void Window::set_title(const std::string& title) { glfwSetWindowTitle(impl_->window, title.c_str()); }
void Window::resize(std::uint32_t width, std::uint32_t height) {
    glfwSetWindowSize(impl_->window, int(width), int(height));
    impl_->stale = true;
}
void Window::minimize() {
    glfwIconifyWindow(impl_->window);
    impl_->stale = true;
}
void Window::restore() {
    glfwRestoreWindow(impl_->window);
    impl_->stale = true;
}
glm::uvec2 Window::size() const { return {impl_->extent.width, impl_->extent.height}; }
std::uint64_t Window::validation_messages() const { return g_messages.load(); }
std::size_t Window::frame_slot() const { return std::size_t(impl_->frames % Core::kSlots); }

WindowInput Window::poll() {
    glfwPollEvents();
    WindowInput out = std::move(impl_->input);
    impl_->input = WindowInput{};
    return out;
}

void Window::draw(const Scene& scene, Image* keep) {
    Impl& r = *impl_;
    Core& c = r.core;
    if (r.stale || r.extent.width == 0) r.create_swapchain();
    if (r.extent.width == 0) return;  // minimized: nothing to draw into
    // Two frames in flight: this one waits only for the frame that last used its slot.
    const std::size_t slot = std::size_t(r.frames % Core::kSlots);
    c.use_slot(slot);
    ok(c.fn.vkWaitForFences(c.dev, 1, &c.fence, VK_TRUE, 60'000'000'000ull), "vkWaitForFences");
    std::uint32_t index = 0;
    VkResult got =
        c.fn.vkAcquireNextImageKHR(c.dev, r.swapchain, 60'000'000'000ull, r.acquired[slot], VK_NULL_HANDLE, &index);
    if (got == VK_ERROR_OUT_OF_DATE_KHR) {
        r.stale = true;
        return;
    }
    if (got != VK_SUBOPTIMAL_KHR) ok(got, "vkAcquireNextImageKHR");
    begin_commands(c);
    c.record(r.framebuffers[index], r.extent, scene);
    const bool screenshot = keep && r.copyable;
    if (screenshot) {  // present layout → copy → present layout
        auto b = info<VkImageMemoryBarrier>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER);
        b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = r.images[index];
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        c.fn.vkCmdPipelineBarrier(c.cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                                  nullptr, 0, nullptr, 1, &b);
        c.copy_to_readback(r.images[index], r.extent);
        b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.dstAccessMask = 0;
        b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        c.fn.vkCmdPipelineBarrier(c.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                                  nullptr, 1, &b);
    }
    ok(c.fn.vkEndCommandBuffer(c.cmd), "vkEndCommandBuffer");
    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    auto si = info<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &r.acquired[slot];
    si.pWaitDstStageMask = &wait_stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &c.cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &r.rendered[index];
    ok(c.fn.vkResetFences(c.dev, 1, &c.fence), "vkResetFences");
    ok(c.fn.vkQueueSubmit(c.queue, 1, &si, c.fence), "vkQueueSubmit");
    ++r.frames;
    auto pi = info<VkPresentInfoKHR>(VK_STRUCTURE_TYPE_PRESENT_INFO_KHR);
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &r.rendered[index];
    pi.swapchainCount = 1;
    pi.pSwapchains = &r.swapchain;
    pi.pImageIndices = &index;
    const VkResult presented = c.fn.vkQueuePresentKHR(c.queue, &pi);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) r.stale = true;
    else ok(presented, "vkQueuePresentKHR");
    if (keep) {
        if (!r.copyable) throw Error("view: this surface's images cannot be read back for a screenshot: use `quatvk render`");
        ok(c.fn.vkWaitForFences(c.dev, 1, &c.fence, VK_TRUE, 60'000'000'000ull), "vkWaitForFences");
        *keep = c.read_back(r.extent, r.bgra);
    }
}

}  // namespace quatvk::render
