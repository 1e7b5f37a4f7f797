// The offscreen renderer (offscreen.hpp): a host application's Vulkan code, on its own loader
// entry points, with quatvk adopted onto its device.
#include "render/core.hpp"

#include <quatvk/vulkan.hpp>

#include <quatvk_render_shaders.hpp>

#include <dlfcn.h>

#include <stb_image_write.h>

#include <algorithm>
#include <functional>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace quatvk::render {

void Core::create_instance(const std::vector<const char*>& wanted) {
    lib = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!lib) throw Error("render: Vulkan loader libvulkan.so.1 not found: install the Debian package libvulkan1");
    fn.gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib, "vkGetInstanceProcAddr"));
    auto create_instance = reinterpret_cast<PFN_vkCreateInstance>(fn.gipa(VK_NULL_HANDLE, "vkCreateInstance"));
    auto layers = reinterpret_cast<PFN_vkEnumerateInstanceLayerProperties>(fn.gipa(VK_NULL_HANDLE, "vkEnumerateInstanceLayerProperties"));
    const char* v = std::getenv("QUATVK_VALIDATION");
    bool validation = v && *v && std::strcmp(v, "0") != 0;
    if (validation) {
        std::uint32_t n = 0;
        layers(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        layers(&n, props.data());
        validation = std::any_of(props.begin(), props.end(),
                                 [](const VkLayerProperties& l) { return std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0; });
    }
    auto mi = info<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    mi.pfnUserCallback = on_message;
    auto app = info<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
    app.pApplicationName = "quatvk render";
    app.apiVersion = VK_API_VERSION_1_1;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    std::vector<const char*> extensions = wanted;
    if (validation) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    auto ci = info<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
    ci.pApplicationInfo = &app;
    ci.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    ci.ppEnabledExtensionNames = extensions.data();
    if (validation) {
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &layer;
        ci.pNext = &mi;
    }
    VkResult r = create_instance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error("render: no Vulkan driver found: install mesa-vulkan-drivers (lavapipe) or your GPU's driver");
    if (r == VK_ERROR_EXTENSION_NOT_PRESENT)
        throw Error("render: the Vulkan loader lacks the window-system extensions (no Vulkan surface support)");
    ok(r, "vkCreateInstance");
#define QUATVK_RENDER_LOAD(name) fn.name = reinterpret_cast<PFN_##name>(fn.gipa(instance, #name));
    QUATVK_RENDER_FUNCTIONS(QUATVK_RENDER_LOAD)
#undef QUATVK_RENDER_LOAD
    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(fn.gipa(instance, "vkCreateDebugUtilsMessengerEXT"));
        if (create) ok(create(instance, &mi, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
    }
}

void Core::create_device(bool present, const std::function<bool(VkPhysicalDevice, std::uint32_t)>& can_present) {
    // A device with one queue family for graphics and compute (and presenting, for a window):
    // discrete > integrated > virtual > CPU.
    std::uint32_t count = 0;
    fn.vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> pds(count);
    fn.vkEnumeratePhysicalDevices(instance, &count, pds.data());
    int best = -1;
    for (VkPhysicalDevice pd : pds) {
        VkPhysicalDeviceProperties p{};
        fn.vkGetPhysicalDeviceProperties(pd, &p);
        if (p.apiVersion < VK_API_VERSION_1_1) continue;
        std::uint32_t nf = 0;
        fn.vkGetPhysicalDeviceQueueFamilyProperties(pd, &nf, nullptr);
        std::vector<VkQueueFamilyProperties> fams(nf);
        fn.vkGetPhysicalDeviceQueueFamilyProperties(pd, &nf, fams.data());
        const int rank = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 4
                         : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 3
                         : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU    ? 2
                                                                                  : 1;
        for (std::uint32_t f = 0; f < nf; ++f) {
            const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
            if ((fams[f].queueFlags & want) == want && rank > best && (!present || can_present(pd, f))) {
                best = rank;
                physical = pd;
                family = f;
            }
        }
    }
    if (!physical)
        throw Error(present ? "render: no Vulkan 1.1 device with a queue family for graphics, compute and this window"
                            : "render: no Vulkan 1.1 device with a graphics and compute queue family");
    fn.vkGetPhysicalDeviceProperties(physical, &properties);
    fn.vkGetPhysicalDeviceMemoryProperties(physical, &memory);
    VkPhysicalDeviceFeatures supported{}, enabled{};
    fn.vkGetPhysicalDeviceFeatures(physical, &supported);
    enabled.shaderInt64 = supported.shaderInt64;  // quatvk's faster shaders where there is int64
    float priority = 1;
    auto qi = info<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    const char* swapchain = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    auto di = info<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &enabled;
    if (present) {
        di.enabledExtensionCount = 1;
        di.ppEnabledExtensionNames = &swapchain;
    }
    ok(fn.vkCreateDevice(physical, &di, nullptr, &dev), "vkCreateDevice");
#define QUATVK_RENDER_LOAD_DEVICE(name)                                                      \
    if (auto p = reinterpret_cast<PFN_##name>(fn.vkGetDeviceProcAddr(dev, #name))) fn.name = p;
    QUATVK_RENDER_FUNCTIONS(QUATVK_RENDER_LOAD_DEVICE)
#undef QUATVK_RENDER_LOAD_DEVICE
    fn.vkGetDeviceQueue(dev, family, 0, &queue);

    // quatvk on this device, as any runtime would take it.
    AdoptInfo adopt;
    adopt.instance = instance;
    adopt.physical_device = physical;
    adopt.device = dev;
    adopt.queue_family = family;
    adopt.queue = queue;
    adopt.get_instance_proc_addr = fn.gipa;
    adopt.shader_int64 = enabled.shaderInt64 == VK_TRUE;
    quatvk = std::make_unique<Device>(Device::adopt(adopt));

    auto cp = info<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
    cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cp.queueFamilyIndex = family;
    ok(fn.vkCreateCommandPool(dev, &cp, nullptr, &command_pool), "vkCreateCommandPool");
    auto ca = info<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
    ca.commandPool = command_pool;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    auto fi = info<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // the first frame waits for nothing
    slots.resize(kSlots);
    for (Slot& s : slots) {
        ok(fn.vkAllocateCommandBuffers(dev, &ca, &s.cmd), "vkAllocateCommandBuffers");
        ok(fn.vkCreateFence(dev, &fi, nullptr, &s.fence), "vkCreateFence");
    }
    current = 0;  // slot 0's handles become the members; slots[0] is stale while it is current
    std::swap(cmd, slots[0].cmd);
    std::swap(fence, slots[0].fence);
}

void Core::create_pipelines(VkFormat color_format, VkImageLayout final_layout) {
    VkAttachmentDescription att[2]{};
    att[0].format = color_format;
    att[0].samples = VK_SAMPLE_COUNT_1_BIT;
    att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    att[0].finalLayout = final_layout;
    att[1] = att[0];
    att[1].format = VK_FORMAT_D32_SFLOAT;
    att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    const VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &color_ref;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency deps[2]{};
    deps[0] = {VK_SUBPASS_EXTERNAL, 0,
               VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                   VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
               0};
    deps[1] = {0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
               VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0};
    auto rp = info<VkRenderPassCreateInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO);
    rp.attachmentCount = 2;
    rp.pAttachments = att;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 2;
    rp.pDependencies = deps;
    ok(fn.vkCreateRenderPass(dev, &rp, nullptr, &pass), "vkCreateRenderPass");

    // The mesh (instances from a storage buffer) and the bones (quatvk's model matrices).
    mesh_layout = storage_layout(1);
    bones_layout = storage_layout(2);
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(glm::mat4)};
    auto pl = info<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pl.setLayoutCount = 1;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &push;
    pl.pSetLayouts = &mesh_layout;
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &mesh_pipeline_layout), "vkCreatePipelineLayout");
    pl.pSetLayouts = &bones_layout;
    push.size = sizeof(LinePush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &bones_pipeline_layout), "vkCreatePipelineLayout");
    VkShaderModule mesh_vert = module(quatvk_spv_render_mesh, quatvk_spv_render_mesh_words);
    VkShaderModule bones_vert = module(quatvk_spv_render_bones, quatvk_spv_render_bones_words);
    VkShaderModule flat = module(quatvk_spv_render_flat, quatvk_spv_render_flat_words);
    mesh_pipeline = pipeline(mesh_pipeline_layout, mesh_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::mesh, true);
    bones_pipeline = pipeline(bones_pipeline_layout, bones_vert, flat, VK_PRIMITIVE_TOPOLOGY_LINE_LIST, Input::none, false);
    // Labels and vertex-buffer meshes: push constants only.
    pl.setLayoutCount = 0;
    push.size = sizeof(TextPush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &text_pipeline_layout), "vkCreatePipelineLayout");
    push.size = sizeof(VerticesPush);
    ok(fn.vkCreatePipelineLayout(dev, &pl, nullptr, &vertices_pipeline_layout), "vkCreatePipelineLayout");
    VkShaderModule text_vert = module(quatvk_spv_render_text, quatvk_spv_render_text_words);
    VkShaderModule vertices_vert = module(quatvk_spv_render_vertices, quatvk_spv_render_vertices_words);
    text_pipeline = pipeline(text_pipeline_layout, text_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::text, false);
    vertices_pipeline =
        pipeline(vertices_pipeline_layout, vertices_vert, flat, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, Input::vertices, true);
    for (VkShaderModule m : {mesh_vert, bones_vert, flat, text_vert, vertices_vert})
        fn.vkDestroyShaderModule(dev, m, nullptr);
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3 * kSlots};
    auto dp = info<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    dp.maxSets = 2 * kSlots;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    ok(fn.vkCreateDescriptorPool(dev, &dp, nullptr, &pool), "vkCreateDescriptorPool");
    const VkDescriptorSetLayout set_layouts[2] = {mesh_layout, bones_layout};
    auto da = info<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    da.descriptorPool = pool;
    da.descriptorSetCount = 2;
    da.pSetLayouts = set_layouts;
    for (std::size_t k = 0; k < kSlots; ++k) {  // each frame slot its own sets
        use_slot(k);
        VkDescriptorSet sets[2];
        ok(fn.vkAllocateDescriptorSets(dev, &da, sets), "vkAllocateDescriptorSets");
        mesh_set = sets[0];
        bones_set = sets[1];
    }
    use_slot(0);
}

// Records the frame into `cmd` (begun): quatvk poses and skins into its buffers, the barrier the
// embedding interface prescribes, then the render pass reading them (bones: the model matrices in
// the vertex shader; skinned meshes: the skin cache's output as vertex buffers).
void Core::record(VkFramebuffer framebuffer, VkExtent2D extent, const Scene& scene) {
    bool bones = false;
    if (scene.pose_frame && scene.pose.model) {
        vulkan::begin_frame(*scene.pose_frame, cmd);
        anim::JobResult r = scene.pose_frame->add(scene.pose);
        for (std::size_t k = 0; k < scene.skin_jobs.size() && r; ++k) r = scene.pose_frame->add(scene.skin_jobs[k]);
        vulkan::end_frame(*scene.pose_frame);
        if (!r) throw InvalidInput(r.message);
        vulkan::barrier_before_read(*quatvk, cmd,
                                    VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                                        (scene.skin_jobs.empty() ? VkPipelineStageFlags(0) : VkPipelineStageFlags(VK_PIPELINE_STAGE_VERTEX_INPUT_BIT)));
    }
    if (scene.pose_frame && scene.pose.model && !scene.bone_ends.empty()) {
        const vulkan::BufferRange model = vulkan::buffer(*scene.pose.model);
        ensure(ends, scene.bone_ends.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        std::memcpy(ends.mapped, scene.bone_ends.data(), scene.bone_ends.size() * sizeof(std::uint32_t));
        const VkDescriptorBufferInfo infos[2] = {{model.buffer, model.offset, model.range},
                                                 {ends.buffer, 0, VK_WHOLE_SIZE}};
        VkWriteDescriptorSet w[2] = {info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET),
                                     info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET)};
        for (std::uint32_t i = 0; i < 2; ++i) {
            w[i].dstSet = bones_set;
            w[i].dstBinding = i;
            w[i].descriptorCount = 1;
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &infos[i];
        }
        fn.vkUpdateDescriptorSets(dev, 2, w, 0, nullptr);
        bones = true;
    }
    const bool meshes = scene.mesh && !scene.mesh->positions.empty() && !scene.instances.empty();
    if (meshes) {
        const Mesh& m = *scene.mesh;
        ensure(vertices, m.positions.size() * 2 * sizeof(glm::vec3), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        auto* v = static_cast<glm::vec3*>(vertices.mapped);
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            v[2 * i] = m.positions[i];
            v[2 * i + 1] = m.normals[i];
        }
        ensure(instances, scene.instances.size() * sizeof(MeshInstance), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        std::memcpy(instances.mapped, scene.instances.data(), scene.instances.size() * sizeof(MeshInstance));
        const VkDescriptorBufferInfo buffer_info{instances.buffer, 0, VK_WHOLE_SIZE};
        auto w = info<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
        w.dstSet = mesh_set;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.pBufferInfo = &buffer_info;
        fn.vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
    }
    // Meshes from vertex buffers: the skin cache's (written above), or host vertices into this
    // slot's buffer; the indices into this slot's buffer. Then the labels' triangles.
    struct VertexDraw {
        VkBuffer buffer;
        VkDeviceSize offset;
        std::uint32_t first_index;
    };
    std::vector<VertexDraw> vertex_draws;
    {
        std::size_t nv = 0, ni = 0;
        for (const VertexMesh& m : scene.vertex_meshes) nv += m.skinned ? 0 : m.vertices.size(), ni += m.indices.size();
        if (ni > 0) {
            ensure(mesh_vertices, nv * sizeof(anim::SkinnedVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
            ensure(mesh_indices, ni * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
            auto* v = static_cast<anim::SkinnedVertex*>(mesh_vertices.mapped);
            auto* x = static_cast<std::uint32_t*>(mesh_indices.mapped);
            std::size_t base = 0, first = 0;
            for (const VertexMesh& m : scene.vertex_meshes) {
                std::copy(m.indices.begin(), m.indices.end(), x + first);
                if (m.skinned) {
                    const vulkan::BufferRange range = vulkan::buffer(*m.skinned);
                    vertex_draws.push_back({range.buffer, range.offset + m.first_vertex * sizeof(anim::SkinnedVertex),
                                            std::uint32_t(first)});
                } else {
                    std::copy(m.vertices.begin(), m.vertices.end(), v + base);
                    vertex_draws.push_back({mesh_vertices.buffer, base * sizeof(anim::SkinnedVertex), std::uint32_t(first)});
                    base += m.vertices.size();
                }
                first += m.indices.size();
            }
        }
    }
    const std::vector<glm::vec2> text_triangles = label_triangles(scene.labels, scene.view_projection, extent);
    if (!text_triangles.empty()) {
        ensure(text, text_triangles.size() * sizeof(glm::vec2), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
        std::memcpy(text.mapped, text_triangles.data(), text_triangles.size() * sizeof(glm::vec2));
    }
    VkClearValue clear[2]{};
    std::memcpy(clear[0].color.float32, &scene.background, sizeof(float) * 4);
    clear[1].depthStencil = {1.0f, 0};
    auto rb = info<VkRenderPassBeginInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO);
    rb.renderPass = pass;
    rb.framebuffer = framebuffer;
    rb.renderArea = {{0, 0}, extent};
    rb.clearValueCount = 2;
    rb.pClearValues = clear;
    fn.vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
    // Vulkan's y points down; flipping the viewport makes +y up, as in the notes' figures.
    const VkViewport viewport{0, float(extent.height), float(extent.width), -float(extent.height), 0, 1};
    const VkRect2D scissor{{0, 0}, extent};
    fn.vkCmdSetViewport(cmd, 0, 1, &viewport);
    fn.vkCmdSetScissor(cmd, 0, 1, &scissor);
    if (meshes) {
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipeline);
        fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipeline_layout, 0, 1, &mesh_set, 0, nullptr);
        const VkDeviceSize offset = 0;
        fn.vkCmdBindVertexBuffers(cmd, 0, 1, &vertices.buffer, &offset);
        fn.vkCmdPushConstants(cmd, mesh_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(glm::mat4), &scene.view_projection);
        fn.vkCmdDraw(cmd, static_cast<std::uint32_t>(scene.mesh->positions.size()),
                     static_cast<std::uint32_t>(scene.instances.size()), 0, 0);
    }
    if (!vertex_draws.empty()) {
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, vertices_pipeline);
        fn.vkCmdBindIndexBuffer(cmd, mesh_indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        for (std::size_t k = 0; k < vertex_draws.size(); ++k) {
            const VertexMesh& m = scene.vertex_meshes[k];
            fn.vkCmdBindVertexBuffers(cmd, 0, 1, &vertex_draws[k].buffer, &vertex_draws[k].offset);
            const VerticesPush push{scene.view_projection, m.color, m.model};
            fn.vkCmdPushConstants(cmd, vertices_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
            fn.vkCmdDrawIndexed(cmd, std::uint32_t(m.indices.size()), 1, vertex_draws[k].first_index, 0, 0);
        }
    }
    if (bones) {
        // Lines from quatvk's buffer: the ground grid, the bones, the joints' axis triads.
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bones_pipeline);
        fn.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bones_pipeline_layout, 0, 1, &bones_set, 0, nullptr);
        LinePush push{scene.view_projection, scene.bone_color, scene.grid, 0, scene.triad};
        auto lines = [&](std::uint32_t mode, std::uint32_t vertices) {
            push.mode = mode;
            fn.vkCmdPushConstants(cmd, bones_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
            fn.vkCmdDraw(cmd, vertices, 1, 0, 0);
        };
        if (scene.grid.w > 0) lines(2, 2 * 42);
        lines(0, static_cast<std::uint32_t>(scene.bone_ends.size()));
        if (scene.triad > 0) lines(1, 6 * static_cast<std::uint32_t>(scene.animated_joints));
    }
    if (!text_triangles.empty()) {  // last, over everything
        fn.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, text_pipeline);
        const VkDeviceSize offset = 0;
        fn.vkCmdBindVertexBuffers(cmd, 0, 1, &text.buffer, &offset);
        const TextPush push{scene.label_color, glm::vec2(float(extent.width), float(extent.height))};
        fn.vkCmdPushConstants(cmd, text_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
        fn.vkCmdDraw(cmd, std::uint32_t(text_triangles.size()), 1, 0, 0);
    }
    fn.vkCmdEndRenderPass(cmd);
}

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

void Core::destroy() noexcept {
    if (dev) {
        fn.vkDeviceWaitIdle(dev);
        quatvk.reset();  // quatvk's objects first: the device is ours
        for (Allocation* a : {&vertices, &instances, &ends, &readback, &text, &mesh_vertices, &mesh_indices})
            release(*a);
        if (fence) fn.vkDestroyFence(dev, fence, nullptr);
        for (std::size_t k = 0; k < slots.size(); ++k) {  // the other slots (slots[current] is stale)
            if (k == current) continue;
            for (Allocation* a : {&slots[k].vertices, &slots[k].instances, &slots[k].ends, &slots[k].text,
                                  &slots[k].mesh_vertices, &slots[k].mesh_indices})
                release(*a);
            if (slots[k].fence) fn.vkDestroyFence(dev, slots[k].fence, nullptr);
        }
        if (command_pool) fn.vkDestroyCommandPool(dev, command_pool, nullptr);
        if (pool) fn.vkDestroyDescriptorPool(dev, pool, nullptr);
        for (VkPipeline p : {mesh_pipeline, bones_pipeline, text_pipeline, vertices_pipeline})
            if (p) fn.vkDestroyPipeline(dev, p, nullptr);
        for (VkPipelineLayout l : {mesh_pipeline_layout, bones_pipeline_layout, text_pipeline_layout, vertices_pipeline_layout})
            if (l) fn.vkDestroyPipelineLayout(dev, l, nullptr);
        for (VkDescriptorSetLayout l : {mesh_layout, bones_layout})
            if (l) fn.vkDestroyDescriptorSetLayout(dev, l, nullptr);
        if (pass) fn.vkDestroyRenderPass(dev, pass, nullptr);
        fn.vkDestroyDevice(dev, nullptr);
        dev = VK_NULL_HANDLE;
    }
    if (messenger) {
        auto destroy_messenger =
            reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(fn.gipa(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy_messenger) destroy_messenger(instance, messenger, nullptr);
        messenger = VK_NULL_HANDLE;
    }
    if (instance) fn.vkDestroyInstance(instance, nullptr);
    instance = VK_NULL_HANDLE;
    // The loader stays loaded for the rest of the process, as the compute layer's does: unloading
    // it strands the blocks its globals still point to (LeakSanitizer reported 2 × 56 bytes from
    // an unloaded module in every render), and a later Core would only load it again.
    lib = nullptr;
}

void begin_commands(Core& c) {
    ok(c.fn.vkWaitForFences(c.dev, 1, &c.fence, VK_TRUE, 60'000'000'000ull), "vkWaitForFences");
    ok(c.fn.vkResetCommandBuffer(c.cmd, 0), "vkResetCommandBuffer");
    auto bi = info<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    ok(c.fn.vkBeginCommandBuffer(c.cmd, &bi), "vkBeginCommandBuffer");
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

// A block letter F in the xy plane, 1 tall and 0.2 deep, centred near the origin: a bar, a long
// arm at the top and a short one in the middle, so every rotation of it can be told apart.
Mesh letter_f() {
    Mesh m;
    auto box = [&m](glm::vec3 lo, glm::vec3 hi) {
        const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                                {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
        const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
        const glm::vec3 normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
        for (int f = 0; f < 6; ++f)
            for (int k : {0, 1, 2, 0, 2, 3}) {
                m.positions.push_back(c[faces[f][k]]);
                m.normals.push_back(normals[f]);
            }
    };
    box({-0.3f, -0.5f, -0.1f}, {-0.1f, 0.5f, 0.1f});  // the bar
    box({-0.1f, 0.3f, -0.1f}, {0.4f, 0.5f, 0.1f});    // the top arm
    box({-0.1f, -0.05f, -0.1f}, {0.2f, 0.15f, 0.1f}); // the middle arm
    return m;
}

}  // namespace quatvk::render
