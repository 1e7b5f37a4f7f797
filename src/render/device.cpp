// The renderer's instance and device (core.hpp): a host application's Vulkan code on its own
// loader entry points, a queue family with graphics and compute, quatvk adopted onto the device;
// and their teardown.
#include "render/core.hpp"

#include <quatvk/vulkan.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>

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

}  // namespace quatvk::render
