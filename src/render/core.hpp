// The renderer's core, shared by its targets (image_output.cpp: offscreen; window.cpp: a GLFW
// window): the host application's own Vulkan entry points, instance and device with quatvk
// adopted onto it (device.cpp), one render pass and its pipelines (pipelines.cpp), the scene's
// buffers, and the recording of a frame (record.cpp). Internal header.
#pragma once

#include "render/renderer.hpp"

#include <quatvk/vulkan.hpp>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace quatvk::render {

// The entry points this host application uses, loaded from its own dlopen of the loader.
#define QUATVK_RENDER_FUNCTIONS(X)                                                                        \
    X(vkDestroyInstance) X(vkEnumeratePhysicalDevices) X(vkGetPhysicalDeviceProperties)                 \
    X(vkGetPhysicalDeviceQueueFamilyProperties) X(vkGetPhysicalDeviceMemoryProperties)                  \
    X(vkGetPhysicalDeviceFeatures) X(vkGetPhysicalDeviceFormatProperties) X(vkCreateDevice)             \
    X(vkGetDeviceProcAddr) X(vkDestroyDevice) X(vkGetDeviceQueue) X(vkDeviceWaitIdle) X(vkQueueSubmit)  \
    X(vkCreateCommandPool) X(vkDestroyCommandPool) X(vkAllocateCommandBuffers) X(vkBeginCommandBuffer)  \
    X(vkEndCommandBuffer) X(vkResetCommandBuffer) X(vkCreateFence) X(vkDestroyFence)                    \
    X(vkWaitForFences) X(vkResetFences) X(vkCreateBuffer) X(vkDestroyBuffer)                            \
    X(vkGetBufferMemoryRequirements) X(vkAllocateMemory) X(vkFreeMemory) X(vkBindBufferMemory)          \
    X(vkMapMemory) X(vkCreateImage) X(vkDestroyImage) X(vkGetImageMemoryRequirements)                   \
    X(vkBindImageMemory) X(vkCreateImageView) X(vkDestroyImageView) X(vkCreateRenderPass)               \
    X(vkDestroyRenderPass) X(vkCreateFramebuffer) X(vkDestroyFramebuffer) X(vkCreateShaderModule)       \
    X(vkDestroyShaderModule) X(vkCreatePipelineLayout) X(vkDestroyPipelineLayout)                       \
    X(vkCreateDescriptorSetLayout) X(vkDestroyDescriptorSetLayout) X(vkCreateGraphicsPipelines)         \
    X(vkDestroyPipeline) X(vkCreateDescriptorPool) X(vkDestroyDescriptorPool)                           \
    X(vkAllocateDescriptorSets) X(vkUpdateDescriptorSets) X(vkCmdBeginRenderPass)                       \
    X(vkCmdEndRenderPass) X(vkCmdBindPipeline) X(vkCmdBindDescriptorSets) X(vkCmdBindVertexBuffers)     \
    X(vkCmdPushConstants) X(vkCmdDraw) X(vkCmdCopyImageToBuffer) X(vkCmdPipelineBarrier)                \
    X(vkCmdSetViewport) X(vkCmdSetScissor) X(vkCmdBindIndexBuffer) X(vkCmdDrawIndexed) X(vkCreateSemaphore) X(vkDestroySemaphore)                  \
    X(vkGetPhysicalDeviceSurfaceSupportKHR) X(vkGetPhysicalDeviceSurfaceCapabilitiesKHR)                \
    X(vkGetPhysicalDeviceSurfaceFormatsKHR) X(vkDestroySurfaceKHR) X(vkCreateSwapchainKHR)              \
    X(vkDestroySwapchainKHR) X(vkGetSwapchainImagesKHR) X(vkAcquireNextImageKHR) X(vkQueuePresentKHR)

struct Fn {
    PFN_vkGetInstanceProcAddr gipa = nullptr;
#define QUATVK_RENDER_MEMBER(name) PFN_##name name = nullptr;
    QUATVK_RENDER_FUNCTIONS(QUATVK_RENDER_MEMBER)
#undef QUATVK_RENDER_MEMBER
};

inline std::atomic<std::uint64_t> g_messages{0};  // to the renderer's own messenger

inline VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++g_messages;
    std::fprintf(stderr, "quatvk render: vulkan: %s\n", data && data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

inline void ok(VkResult r, const char* what) {
    if (r != VK_SUCCESS) throw Error(std::string("render: ") + what + " failed (VkResult " + std::to_string(r) + ")");
}

// A Vulkan create-info with its sType and everything else zero.
template <class T> T info(VkStructureType type) {
    T t{};
    t.sType = type;
    return t;
}

struct Allocation {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkDeviceSize size = 0;
};

// The push constants of render_text.vert.
struct TextPush {
    glm::vec4 color;
    glm::vec2 extent;  // the picture's size in pixels
};
static_assert(sizeof(TextPush) == 24);

// The push constants of render_vertices.vert (128 bytes: Vulkan's guaranteed minimum).
struct VerticesPush {
    glm::mat4 view_projection;
    glm::vec4 color;
    Mat3x4 model;
};
static_assert(sizeof(VerticesPush) == 128);

// The push constants of render_bones.vert.
struct LinePush {
    glm::mat4 view_projection;
    glm::vec4 color;
    glm::vec4 grid;
    std::uint32_t mode;
    float triad;
};
static_assert(sizeof(LinePush) == 104);

// What both targets share: the renderer's instance and device with quatvk adopted onto it, a
// render pass and pipelines for one colour format, and the scene's buffers (kept, grown as needed).
struct Core {
    Fn fn;
    void* lib = nullptr;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory{};
    VkDevice dev = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkRenderPass pass = VK_NULL_HANDLE;
    VkDescriptorSetLayout mesh_layout = VK_NULL_HANDLE, bones_layout = VK_NULL_HANDLE;
    VkPipelineLayout mesh_pipeline_layout = VK_NULL_HANDLE, bones_pipeline_layout = VK_NULL_HANDLE;
    VkPipeline mesh_pipeline = VK_NULL_HANDLE, bones_pipeline = VK_NULL_HANDLE;
    // Labels (render_text.vert: pixels in, one colour) and meshes from a vertex buffer of
    // anim::SkinnedVertex (render_vertices.vert): push constants only, no descriptor set.
    VkPipelineLayout text_pipeline_layout = VK_NULL_HANDLE, vertices_pipeline_layout = VK_NULL_HANDLE;
    VkPipeline text_pipeline = VK_NULL_HANDLE, vertices_pipeline = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet mesh_set = VK_NULL_HANDLE, bones_set = VK_NULL_HANDLE;
    VkCommandPool command_pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    Allocation vertices, instances, ends, readback;
    Allocation text, mesh_vertices, mesh_indices;  // the labels' triangles, Scene::vertex_meshes
    // Frames in flight: what a frame's commands use while the frame before may still be drawn —
    // its command buffer, fence, descriptor sets and the buffers the host writes each frame. The
    // members above (cmd, fence, the two sets, vertices, instances, ends, text, mesh_vertices,
    // mesh_indices) are the current slot's; use_slot() puts them back and takes another slot's.
    static constexpr std::size_t kSlots = Window::frame_slots;
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkDescriptorSet mesh_set = VK_NULL_HANDLE, bones_set = VK_NULL_HANDLE;
        Allocation vertices, instances, ends, text, mesh_vertices, mesh_indices;
    };
    std::vector<Slot> slots;  // kSlots, slots[current] is stale while it is current
    std::size_t current = 0;
    void use_slot(std::size_t k) {
        auto swap_state = [this](Slot& s) {
            std::swap(cmd, s.cmd);
            std::swap(fence, s.fence);
            std::swap(mesh_set, s.mesh_set);
            std::swap(bones_set, s.bones_set);
            std::swap(vertices, s.vertices);
            std::swap(instances, s.instances);
            std::swap(ends, s.ends);
            std::swap(text, s.text);
            std::swap(mesh_vertices, s.mesh_vertices);
            std::swap(mesh_indices, s.mesh_indices);
        };
        if (k == current) return;
        swap_state(slots[current]);  // the current state back into its slot
        swap_state(slots[k]);        // and slot k's out
        current = k;
    }
    enum class Input { none, mesh, text, vertices };
    std::unique_ptr<Device> quatvk;  // adopted; destroyed before the device

    std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags want) const {
        for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
            if ((bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want) return i;
        throw Error("render: no memory type for a buffer or image");
    }

    // A host-visible buffer of at least `bytes`, reallocated only when it must grow.
    Allocation& ensure(Allocation& a, VkDeviceSize bytes, VkBufferUsageFlags usage) {
        bytes = std::max<VkDeviceSize>(bytes, 256);
        if (a.buffer && a.size >= bytes) return a;
        release(a);
        auto bi = info<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
        bi.size = bytes;
        bi.usage = usage;
        ok(fn.vkCreateBuffer(dev, &bi, nullptr, &a.buffer), "vkCreateBuffer");
        VkMemoryRequirements req{};
        fn.vkGetBufferMemoryRequirements(dev, a.buffer, &req);
        auto ai = info<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
        ai.allocationSize = req.size;
        ai.memoryTypeIndex =
            memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        ok(fn.vkAllocateMemory(dev, &ai, nullptr, &a.memory), "vkAllocateMemory");
        ok(fn.vkBindBufferMemory(dev, a.buffer, a.memory, 0), "vkBindBufferMemory");
        ok(fn.vkMapMemory(dev, a.memory, 0, VK_WHOLE_SIZE, 0, &a.mapped), "vkMapMemory");
        a.size = bytes;
        return a;
    }
    void release(Allocation& a) noexcept {
        if (a.buffer) fn.vkDestroyBuffer(dev, a.buffer, nullptr);
        if (a.memory) fn.vkFreeMemory(dev, a.memory, nullptr);
        a = Allocation{};
    }

    void image(VkExtent2D extent, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect, VkImage& img,
               VkDeviceMemory& mem, VkImageView& view) {
        auto ii = info<VkImageCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO);
        ii.imageType = VK_IMAGE_TYPE_2D;
        ii.format = format;
        ii.extent = {extent.width, extent.height, 1};
        ii.mipLevels = 1;
        ii.arrayLayers = 1;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.tiling = VK_IMAGE_TILING_OPTIMAL;
        ii.usage = usage;
        ok(fn.vkCreateImage(dev, &ii, nullptr, &img), "vkCreateImage");
        VkMemoryRequirements req{};
        fn.vkGetImageMemoryRequirements(dev, img, &req);
        auto ai = info<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = memory_type(req.memoryTypeBits, 0);
        ok(fn.vkAllocateMemory(dev, &ai, nullptr, &mem), "vkAllocateMemory");
        ok(fn.vkBindImageMemory(dev, img, mem, 0), "vkBindImageMemory");
        auto vi = info<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format;
        vi.subresourceRange = {aspect, 0, 1, 0, 1};
        ok(fn.vkCreateImageView(dev, &vi, nullptr, &view), "vkCreateImageView");
    }

    VkShaderModule module(const std::uint32_t* code, std::size_t words) {
        auto mi = info<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
        mi.codeSize = words * 4;
        mi.pCode = code;
        VkShaderModule m = VK_NULL_HANDLE;
        ok(fn.vkCreateShaderModule(dev, &mi, nullptr, &m), "vkCreateShaderModule");
        return m;
    }

    VkDescriptorSetLayout storage_layout(std::uint32_t bindings) {
        std::vector<VkDescriptorSetLayoutBinding> b(bindings);
        for (std::uint32_t i = 0; i < bindings; ++i) b[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
        auto li = info<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
        li.bindingCount = bindings;
        li.pBindings = b.data();
        VkDescriptorSetLayout l = VK_NULL_HANDLE;
        ok(fn.vkCreateDescriptorSetLayout(dev, &li, nullptr, &l), "vkCreateDescriptorSetLayout");
        return l;
    }

    VkPipeline pipeline(VkPipelineLayout layout, VkShaderModule vert, VkShaderModule frag, VkPrimitiveTopology topology,
                        Input input, bool depth_test) {
        VkPipelineShaderStageCreateInfo stages[2] = {info<VkPipelineShaderStageCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO),
                                                     info<VkPipelineShaderStageCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO)};
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = vert;
        stages[0].pName = "main";
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = frag;
        stages[1].pName = "main";
        // mesh: position, normal; text: a pixel position; vertices: anim::SkinnedVertex's position
        // and normal (its tangent unread).
        VkVertexInputBindingDescription binding{0, std::uint32_t(2 * sizeof(glm::vec3)), VK_VERTEX_INPUT_RATE_VERTEX};
        VkVertexInputAttributeDescription attributes[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                           {1, 0, VK_FORMAT_R32G32B32_SFLOAT, sizeof(glm::vec3)}};
        std::uint32_t attribute_count = 2;
        if (input == Input::text) {
            binding.stride = sizeof(glm::vec2);
            attributes[0].format = VK_FORMAT_R32G32_SFLOAT;
            attribute_count = 1;
        } else if (input == Input::vertices) {
            binding.stride = sizeof(anim::SkinnedVertex);
            attributes[0] = {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(anim::SkinnedVertex, position)};
            attributes[1] = {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(anim::SkinnedVertex, normal)};
        }
        auto vin = info<VkPipelineVertexInputStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO);
        if (input != Input::none) {
            vin.vertexBindingDescriptionCount = 1;
            vin.pVertexBindingDescriptions = &binding;
            vin.vertexAttributeDescriptionCount = attribute_count;
            vin.pVertexAttributeDescriptions = attributes;
        }
        auto ia = info<VkPipelineInputAssemblyStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO);
        ia.topology = topology;
        auto vp = info<VkPipelineViewportStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO);
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        auto rs = info<VkPipelineRasterizationStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO);
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = VK_CULL_MODE_NONE;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        auto ms = info<VkPipelineMultisampleStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO);
        ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        auto ds = info<VkPipelineDepthStencilStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO);
        ds.depthTestEnable = depth_test;
        ds.depthWriteEnable = depth_test;
        ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
        VkPipelineColorBlendAttachmentState blend{};
        blend.colorWriteMask = 0xf;
        auto cb = info<VkPipelineColorBlendStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO);
        cb.attachmentCount = 1;
        cb.pAttachments = &blend;
        const VkDynamicState dynamic[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
        auto dy = info<VkPipelineDynamicStateCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO);
        dy.dynamicStateCount = 2;
        dy.pDynamicStates = dynamic;
        auto pi = info<VkGraphicsPipelineCreateInfo>(VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO);
        pi.stageCount = 2;
        pi.pStages = stages;
        pi.pVertexInputState = &vin;
        pi.pInputAssemblyState = &ia;
        pi.pViewportState = &vp;
        pi.pRasterizationState = &rs;
        pi.pMultisampleState = &ms;
        pi.pDepthStencilState = &ds;
        pi.pColorBlendState = &cb;
        pi.pDynamicState = &dy;
        pi.layout = layout;
        pi.renderPass = pass;
        VkPipeline p = VK_NULL_HANDLE;
        ok(fn.vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &pi, nullptr, &p), "vkCreateGraphicsPipelines");
        return p;
    }

    void create_instance(const std::vector<const char*>& extensions);  // device.cpp
    void create_device(bool present, const std::function<bool(VkPhysicalDevice, std::uint32_t)>& can_present);
    void create_pipelines(VkFormat color, VkImageLayout final_layout);  // pipelines.cpp
    void record(VkFramebuffer framebuffer, VkExtent2D extent, const Scene& scene);  // record.cpp
    void copy_to_readback(VkImage image, VkExtent2D extent);  // image_output.cpp
    Image read_back(VkExtent2D extent, bool bgra) const;
    void destroy() noexcept;  // device.cpp

    // record()'s parts (record.cpp), in order: quatvk's jobs, the barrier and the bones' set; the
    // host's buffers of this frame; then the render pass drawing what they hold.
    struct VertexDraw {
        VkBuffer buffer;
        VkDeviceSize offset;
        std::uint32_t first_index;
    };
    struct Drawn {
        bool bones = false, meshes = false;
        std::vector<VertexDraw> vertex_draws;  // one per Scene::vertex_meshes
        std::uint32_t text_vertices = 0;
    };
    bool record_pose(const Scene& scene);
    bool upload_meshes(const Scene& scene);
    std::vector<VertexDraw> upload_vertex_meshes(const Scene& scene);
    std::uint32_t upload_labels(const Scene& scene, VkExtent2D extent);
    void draw_pass(VkFramebuffer framebuffer, VkExtent2D extent, const Scene& scene, const Drawn& drawn);
};

void begin_commands(Core& c);  // waits for the previous frame, resets and begins c.cmd (device.cpp)

}  // namespace quatvk::render
