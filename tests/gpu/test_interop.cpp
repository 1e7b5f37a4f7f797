// The embedding interface (quatvk/vulkan.hpp) as a host renderer uses it: the test makes its own
// Vulkan instance and device with plain Vulkan calls (through its own dlopen of the loader, so
// quatvk runs on the caller's vkGetInstanceProcAddr), adopts them, samples a crowd and slerps a
// batch, and reads quatvk's result buffers with its own compute shader (tests/shaders/
// test_copy_words.comp) — no host read-back of quatvk's outputs. Validation: the test's own
// messenger counts every message, up to and including the destruction of its device, which
// happens after quatvk is gone (quatvk must not destroy it, and must leave nothing behind).
#include "anim/set_access.hpp"
#include "gpu/gpu_test_support.hpp"

#include <quatvk/generator.hpp>
#include <quatvk/vulkan.hpp>

#include <quatvk_test_shaders.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <optional>
#include <random>
#include <string>

using namespace quatvk;
using namespace quatvk::test;

namespace {

std::atomic<int> g_messages{0};

VKAPI_ATTR VkBool32 VKAPI_CALL count_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++g_messages;
    std::fprintf(stderr, "host renderer's messenger: %s\n", data && data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

// Synchronization validation on the host's instance, except under AddressSanitizer: Debian 12's
// Khronos layer (1.3.239) leaks its synchronization-validation state at device destruction
// (LeakSanitizer: about 20 KiB from libVkLayer_khronos_validation.so for any device, even one
// that runs nothing of quatvk's; seen with VK_LAYER_ENABLES on a plain test too). The main suite
// keeps it on; the ASan stage checks quatvk's memory, the main suite its synchronization.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSyncValidation = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSyncValidation = false;
#else
constexpr bool kSyncValidation = true;
#endif
#else
constexpr bool kSyncValidation = true;
#endif

// The host application: its own loader, instance, device, queue, pools and a copy pipeline.
struct HostRenderer {
    void* lib = nullptr;
    PFN_vkGetInstanceProcAddr gipa = nullptr;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    VkQueue queue = VK_NULL_HANDLE;
    bool int64 = false;
    bool timeline = false;  // timeline semaphores enabled (Vulkan 1.2 feature)
    bool validation = false;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline copy = VK_NULL_HANDLE;
    VkDescriptorPool dpool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkBuffer dst = VK_NULL_HANDLE;
    VkDeviceMemory dst_memory = VK_NULL_HANDLE;
    void* dst_mapped = nullptr;
    VkDeviceSize dst_bytes = 0;

    template <class F> F instance_fn(const char* name) const {
        return reinterpret_cast<F>(gipa(instance, name));
    }
    template <class F> F device_fn(const char* name) const {
        auto gdpa = instance_fn<PFN_vkGetDeviceProcAddr>("vkGetDeviceProcAddr");
        return reinterpret_cast<F>(gdpa(device, name));
    }
#define HOST_DEVICE_FN(name) device_fn<PFN_##name>(#name)

    explicit HostRenderer(VkDeviceSize output_bytes) {
        lib = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
        REQUIRE(lib);
        gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib, "vkGetInstanceProcAddr"));
        REQUIRE(gipa);
        auto create_instance = reinterpret_cast<PFN_vkCreateInstance>(gipa(VK_NULL_HANDLE, "vkCreateInstance"));
        auto layers = reinterpret_cast<PFN_vkEnumerateInstanceLayerProperties>(
            gipa(VK_NULL_HANDLE, "vkEnumerateInstanceLayerProperties"));
        std::uint32_t n = 0;
        layers(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        layers(&n, props.data());
        for (const auto& l : props) validation = validation || std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
        if (!validation) WARN("validation layer not installed: the host renderer does not validate");

        VkDebugUtilsMessengerCreateInfoEXT mi{};
        mi.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = count_message;
        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "quatvk interop test";
        app.apiVersion = VK_API_VERSION_1_2;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* exts[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
        // Synchronization validation on: quatvk's recorded work and the host's, across frames
        // in flight, must show no hazard.
        const VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
        VkValidationFeaturesEXT features{};
        features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
        features.enabledValidationFeatureCount = 1;
        features.pEnabledValidationFeatures = &sync;
        features.pNext = &mi;
        VkInstanceCreateInfo ci{};
        ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        ci.pApplicationInfo = &app;
        if (validation) {
            ci.enabledLayerCount = 1;
            ci.ppEnabledLayerNames = &layer;
            ci.enabledExtensionCount = kSyncValidation ? 2 : 1;
            ci.ppEnabledExtensionNames = exts;
            ci.pNext = kSyncValidation ? static_cast<const void*>(&features) : static_cast<const void*>(&mi);
        }
        REQUIRE(create_instance(&ci, nullptr, &instance) == VK_SUCCESS);
        if (validation)
            REQUIRE(instance_fn<PFN_vkCreateDebugUtilsMessengerEXT>("vkCreateDebugUtilsMessengerEXT")(
                        instance, &mi, nullptr, &messenger) == VK_SUCCESS);

        auto enumerate = instance_fn<PFN_vkEnumeratePhysicalDevices>("vkEnumeratePhysicalDevices");
        std::uint32_t count = 0;
        enumerate(instance, &count, nullptr);
        std::vector<VkPhysicalDevice> pds(count);
        enumerate(instance, &count, pds.data());
        auto families = instance_fn<PFN_vkGetPhysicalDeviceQueueFamilyProperties>("vkGetPhysicalDeviceQueueFamilyProperties");
        for (VkPhysicalDevice pd : pds) {
            std::uint32_t nf = 0;
            families(pd, &nf, nullptr);
            std::vector<VkQueueFamilyProperties> fams(nf);
            families(pd, &nf, fams.data());
            for (std::uint32_t f = 0; f < nf && !physical; ++f)
                if (fams[f].queueFlags & VK_QUEUE_COMPUTE_BIT) {
                    physical = pd;
                    family = f;
                }
        }
        REQUIRE(physical);
        VkPhysicalDeviceFeatures supported{}, enabled{};
        instance_fn<PFN_vkGetPhysicalDeviceFeatures>("vkGetPhysicalDeviceFeatures")(physical, &supported);
        enabled.shaderInt64 = supported.shaderInt64;
        int64 = supported.shaderInt64 == VK_TRUE;
        VkPhysicalDeviceProperties device_props{};
        instance_fn<PFN_vkGetPhysicalDeviceProperties>("vkGetPhysicalDeviceProperties")(physical, &device_props);
        VkPhysicalDeviceTimelineSemaphoreFeatures tl{};
        tl.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES;
        if (device_props.apiVersion >= VK_API_VERSION_1_2) {
            VkPhysicalDeviceFeatures2 f2{};
            f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
            f2.pNext = &tl;
            instance_fn<PFN_vkGetPhysicalDeviceFeatures2>("vkGetPhysicalDeviceFeatures2")(physical, &f2);
        }
        timeline = tl.timelineSemaphore == VK_TRUE;
        float priority = 1;
        VkDeviceQueueCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qi.queueFamilyIndex = family;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        VkDeviceCreateInfo di{};
        di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        di.pEnabledFeatures = &enabled;
        VkPhysicalDeviceTimelineSemaphoreFeatures want_tl{};
        want_tl.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES;
        want_tl.timelineSemaphore = VK_TRUE;
        if (timeline) di.pNext = &want_tl;
        REQUIRE(instance_fn<PFN_vkCreateDevice>("vkCreateDevice")(physical, &di, nullptr, &device) == VK_SUCCESS);
        HOST_DEVICE_FN(vkGetDeviceQueue)(device, family, 0, &queue);

        VkCommandPoolCreateInfo pi{};
        pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pi.queueFamilyIndex = family;
        REQUIRE(HOST_DEVICE_FN(vkCreateCommandPool)(device, &pi, nullptr, &pool) == VK_SUCCESS);
        VkCommandBufferAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        REQUIRE(HOST_DEVICE_FN(vkAllocateCommandBuffers)(device, &ai, &cmd) == VK_SUCCESS);
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        REQUIRE(HOST_DEVICE_FN(vkCreateFence)(device, &fi, nullptr, &fence) == VK_SUCCESS);

        // The copy pipeline: binding 0 = a quatvk buffer, binding 1 = ours.
        VkDescriptorSetLayoutBinding b[2]{};
        for (std::uint32_t i = 0; i < 2; ++i) {
            b[i].binding = i;
            b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            b[i].descriptorCount = 1;
            b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        }
        VkDescriptorSetLayoutCreateInfo li{};
        li.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        li.bindingCount = 2;
        li.pBindings = b;
        REQUIRE(HOST_DEVICE_FN(vkCreateDescriptorSetLayout)(device, &li, nullptr, &set_layout) == VK_SUCCESS);
        VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4};
        VkPipelineLayoutCreateInfo pli{};
        pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        pli.setLayoutCount = 1;
        pli.pSetLayouts = &set_layout;
        pli.pushConstantRangeCount = 1;
        pli.pPushConstantRanges = &push;
        REQUIRE(HOST_DEVICE_FN(vkCreatePipelineLayout)(device, &pli, nullptr, &layout) == VK_SUCCESS);
        copy = make_pipeline(quatvk_spv_test_copy_words, quatvk_spv_test_copy_words_words);
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2 * (2 + kMaxSlots)};
        VkDescriptorPoolCreateInfo dpi{};
        dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        dpi.maxSets = 2 + kMaxSlots;  // the copy's, one per slot, one for the instance-list pass
        dpi.poolSizeCount = 1;
        dpi.pPoolSizes = &size;
        REQUIRE(HOST_DEVICE_FN(vkCreateDescriptorPool)(device, &dpi, nullptr, &dpool) == VK_SUCCESS);
        set = allocate_set();

        // Our own destination buffer, host-visible so the test can check it.
        dst_bytes = output_bytes;
        make_host_buffer(dst_bytes, dst, dst_memory, dst_mapped);
    }

    // A descriptor set of the host's two-buffer layout, and its two storage-buffer bindings.
    VkDescriptorSet allocate_set() {
        VkDescriptorSetAllocateInfo dai{};
        dai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        dai.descriptorPool = dpool;
        dai.descriptorSetCount = 1;
        dai.pSetLayouts = &set_layout;
        VkDescriptorSet out = VK_NULL_HANDLE;
        REQUIRE(HOST_DEVICE_FN(vkAllocateDescriptorSets)(device, &dai, &out) == VK_SUCCESS);
        return out;
    }
    void write_set(VkDescriptorSet target, const VkDescriptorBufferInfo (&infos)[2]) {
        VkWriteDescriptorSet w[2]{};
        for (int i = 0; i < 2; ++i) {
            w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w[i].dstSet = target;
            w[i].dstBinding = static_cast<std::uint32_t>(i);
            w[i].descriptorCount = 1;
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &infos[i];
        }
        HOST_DEVICE_FN(vkUpdateDescriptorSets)(device, 2, w, 0, nullptr);
    }

    // A compute pipeline of the host's own, on its two-buffer, 4-byte-push layout.
    VkPipeline make_pipeline(const std::uint32_t* code, std::size_t words) {
        VkShaderModuleCreateInfo smi{};
        smi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        smi.codeSize = words * 4;
        smi.pCode = code;
        VkShaderModule module = VK_NULL_HANDLE;
        REQUIRE(HOST_DEVICE_FN(vkCreateShaderModule)(device, &smi, nullptr, &module) == VK_SUCCESS);
        VkComputePipelineCreateInfo cpi{};
        cpi.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
        cpi.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        cpi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        cpi.stage.module = module;
        cpi.stage.pName = "main";
        cpi.layout = layout;
        VkPipeline p = VK_NULL_HANDLE;
        REQUIRE(HOST_DEVICE_FN(vkCreateComputePipelines)(device, VK_NULL_HANDLE, 1, &cpi, nullptr, &p) == VK_SUCCESS);
        HOST_DEVICE_FN(vkDestroyShaderModule)(device, module, nullptr);
        return p;
    }

    // A host-visible, coherent storage buffer, filled with 0xff (NaN everywhere until written).
    void make_host_buffer(VkDeviceSize bytes, VkBuffer& buffer, VkDeviceMemory& memory, void*& mapped) {
        VkBufferCreateInfo bi{};
        bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        bi.size = bytes;
        bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        REQUIRE(HOST_DEVICE_FN(vkCreateBuffer)(device, &bi, nullptr, &buffer) == VK_SUCCESS);
        VkMemoryRequirements req{};
        HOST_DEVICE_FN(vkGetBufferMemoryRequirements)(device, buffer, &req);
        VkPhysicalDeviceMemoryProperties mem{};
        instance_fn<PFN_vkGetPhysicalDeviceMemoryProperties>("vkGetPhysicalDeviceMemoryProperties")(physical, &mem);
        const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        VkMemoryAllocateInfo mai{};
        mai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = ~0u;
        for (std::uint32_t i = 0; i < mem.memoryTypeCount && mai.memoryTypeIndex == ~0u; ++i)
            if ((req.memoryTypeBits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & want) == want) mai.memoryTypeIndex = i;
        REQUIRE(mai.memoryTypeIndex != ~0u);
        REQUIRE(HOST_DEVICE_FN(vkAllocateMemory)(device, &mai, nullptr, &memory) == VK_SUCCESS);
        REQUIRE(HOST_DEVICE_FN(vkBindBufferMemory)(device, buffer, memory, 0) == VK_SUCCESS);
        REQUIRE(HOST_DEVICE_FN(vkMapMemory)(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped) == VK_SUCCESS);
        std::memset(mapped, 0xff, bytes);
    }

    AdoptInfo adopt_info() const {
        AdoptInfo a;
        a.instance = instance;
        a.physical_device = physical;
        a.device = device;
        a.queue_family = family;
        a.queue = queue;
        a.get_instance_proc_addr = gipa;
        a.shader_int64 = int64;
        return a;
    }

    void begin() { begin(cmd); }
    void begin(VkCommandBuffer c) {
        REQUIRE(HOST_DEVICE_FN(vkResetCommandBuffer)(c, 0) == VK_SUCCESS);
        VkCommandBufferBeginInfo bi{};
        bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        REQUIRE(HOST_DEVICE_FN(vkBeginCommandBuffer)(c, &bi) == VK_SUCCESS);
    }

    // Our own pass: copy `range` of a quatvk buffer into dst, then make it host-readable.
    void record_copy(const vulkan::BufferRange& src) { record_copy(cmd, set, dst, dst_bytes, src); }
    void record_copy(VkCommandBuffer into, VkDescriptorSet set, VkBuffer dst, VkDeviceSize dst_bytes,
                     const vulkan::BufferRange& src) {
        REQUIRE(src.buffer != VK_NULL_HANDLE);
        REQUIRE(src.range <= dst_bytes);
        VkDescriptorBufferInfo infos[2] = {{src.buffer, src.offset, src.range}, {dst, 0, src.range}};
        write_set(set, infos);
        HOST_DEVICE_FN(vkCmdBindPipeline)(into, VK_PIPELINE_BIND_POINT_COMPUTE, copy);
        HOST_DEVICE_FN(vkCmdBindDescriptorSets)(into, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
        const std::uint32_t words = static_cast<std::uint32_t>(src.range / 4);
        HOST_DEVICE_FN(vkCmdPushConstants)(into, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &words);
        HOST_DEVICE_FN(vkCmdDispatch)(into, (words + 63) / 64, 1, 1);
        VkMemoryBarrier mb{};
        mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        HOST_DEVICE_FN(vkCmdPipelineBarrier)(into, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                                             &mb, 0, nullptr, 0, nullptr);
    }

    void submit_and_wait(VkSemaphore wait = VK_NULL_HANDLE, std::uint64_t wait_value = 0) {
        REQUIRE(HOST_DEVICE_FN(vkEndCommandBuffer)(cmd) == VK_SUCCESS);
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        const VkPipelineStageFlags stage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
        VkTimelineSemaphoreSubmitInfo ti{};
        ti.sType = VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO;
        if (wait) {
            si.waitSemaphoreCount = 1;
            si.pWaitSemaphores = &wait;
            si.pWaitDstStageMask = &stage;
            if (wait_value) {
                ti.waitSemaphoreValueCount = 1;
                ti.pWaitSemaphoreValues = &wait_value;
                si.pNext = &ti;
            }
        }
        REQUIRE(HOST_DEVICE_FN(vkResetFences)(device, 1, &fence) == VK_SUCCESS);
        REQUIRE(HOST_DEVICE_FN(vkQueueSubmit)(queue, 1, &si, fence) == VK_SUCCESS);
        REQUIRE(HOST_DEVICE_FN(vkWaitForFences)(device, 1, &fence, VK_TRUE, 60'000'000'000ull) == VK_SUCCESS);
    }

    // A frame slot of the host's own: a command buffer, a fence, a descriptor set of the copy
    // pipeline and a host-visible destination, as a renderer keeps per frame in flight.
    static constexpr std::uint32_t kMaxSlots = 3;
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkDescriptorSet set = VK_NULL_HANDLE;
        VkBuffer dst = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        void* mapped = nullptr;
        VkDeviceSize bytes = 0;
    };
    std::vector<Slot> slots;
    Slot& add_slot(VkDeviceSize bytes) {
        REQUIRE(slots.size() < kMaxSlots);
        Slot s;
        VkCommandBufferAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        REQUIRE(HOST_DEVICE_FN(vkAllocateCommandBuffers)(device, &ai, &s.cmd) == VK_SUCCESS);
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        REQUIRE(HOST_DEVICE_FN(vkCreateFence)(device, &fi, nullptr, &s.fence) == VK_SUCCESS);
        s.set = allocate_set();
        s.bytes = bytes;
        make_host_buffer(bytes, s.dst, s.memory, s.mapped);
        slots.push_back(s);
        return slots.back();
    }
    void submit(const Slot& s) {  // no wait: frames go back to back
        REQUIRE(HOST_DEVICE_FN(vkEndCommandBuffer)(s.cmd) == VK_SUCCESS);
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &s.cmd;
        REQUIRE(HOST_DEVICE_FN(vkQueueSubmit)(queue, 1, &si, s.fence) == VK_SUCCESS);
    }
    void wait(const Slot& s) {
        REQUIRE(HOST_DEVICE_FN(vkWaitForFences)(device, 1, &s.fence, VK_TRUE, 60'000'000'000ull) == VK_SUCCESS);
    }

    // The host's own pass writing a GPU-driven instance list (test_instance_list.comp) into `list`
    // and `count`, recorded into `into`; the pipeline and its set are made on first use.
    VkPipeline list_pipeline = VK_NULL_HANDLE;
    VkDescriptorSet list_set = VK_NULL_HANDLE;
    void record_instance_list(VkCommandBuffer into, VkBuffer list, VkBuffer count, std::uint32_t frame) {
        if (!list_pipeline) {
            list_pipeline = make_pipeline(quatvk_spv_test_instance_list, quatvk_spv_test_instance_list_words);
            list_set = allocate_set();
            VkDescriptorBufferInfo infos[2] = {{list, 0, VK_WHOLE_SIZE}, {count, 0, VK_WHOLE_SIZE}};
            write_set(list_set, infos);
        }
        HOST_DEVICE_FN(vkCmdBindPipeline)(into, VK_PIPELINE_BIND_POINT_COMPUTE, list_pipeline);
        HOST_DEVICE_FN(vkCmdBindDescriptorSets)(into, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &list_set, 0, nullptr);
        HOST_DEVICE_FN(vkCmdPushConstants)(into, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &frame);
        HOST_DEVICE_FN(vkCmdDispatch)(into, 1, 1, 1);
    }

    VkSemaphore make_semaphore(bool timeline_type = false) {
        VkSemaphoreTypeCreateInfo ti{};
        ti.sType = VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO;
        ti.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
        VkSemaphoreCreateInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
        if (timeline_type) si.pNext = &ti;
        VkSemaphore s = VK_NULL_HANDLE;
        REQUIRE(HOST_DEVICE_FN(vkCreateSemaphore)(device, &si, nullptr, &s) == VK_SUCCESS);
        return s;
    }
    void destroy_semaphore(VkSemaphore s) { HOST_DEVICE_FN(vkDestroySemaphore)(device, s, nullptr); }
    void destroy_buffer(VkBuffer b, VkDeviceMemory m) {
        HOST_DEVICE_FN(vkDeviceWaitIdle)(device);
        HOST_DEVICE_FN(vkDestroyBuffer)(device, b, nullptr);
        HOST_DEVICE_FN(vkFreeMemory)(device, m, nullptr);
    }

    ~HostRenderer() {
        if (device) {
            HOST_DEVICE_FN(vkDeviceWaitIdle)(device);
            for (const Slot& sl : slots) {
                HOST_DEVICE_FN(vkDestroyBuffer)(device, sl.dst, nullptr);
                HOST_DEVICE_FN(vkFreeMemory)(device, sl.memory, nullptr);
                HOST_DEVICE_FN(vkDestroyFence)(device, sl.fence, nullptr);
            }
            HOST_DEVICE_FN(vkDestroyBuffer)(device, dst, nullptr);
            HOST_DEVICE_FN(vkFreeMemory)(device, dst_memory, nullptr);
            HOST_DEVICE_FN(vkDestroyDescriptorPool)(device, dpool, nullptr);
            HOST_DEVICE_FN(vkDestroyPipeline)(device, copy, nullptr);
            if (list_pipeline) HOST_DEVICE_FN(vkDestroyPipeline)(device, list_pipeline, nullptr);
            HOST_DEVICE_FN(vkDestroyPipelineLayout)(device, layout, nullptr);
            HOST_DEVICE_FN(vkDestroyDescriptorSetLayout)(device, set_layout, nullptr);
            HOST_DEVICE_FN(vkDestroyFence)(device, fence, nullptr);
            HOST_DEVICE_FN(vkDestroyCommandPool)(device, pool, nullptr);
            // Anything quatvk left on the device would be reported here, to our messenger.
            instance_fn<PFN_vkDestroyDevice>("vkDestroyDevice")(device, nullptr);
        }
        if (messenger)
            instance_fn<PFN_vkDestroyDebugUtilsMessengerEXT>("vkDestroyDebugUtilsMessengerEXT")(instance, messenger, nullptr);
        if (instance) instance_fn<PFN_vkDestroyInstance>("vkDestroyInstance")(instance, nullptr);
        if (lib) dlclose(lib);
    }
#undef HOST_DEVICE_FN
};

anim::Crowd small_crowd() {
    anim::CrowdOptions o;
    o.instances = 40;
    o.character.joints = 24;
    o.character.inverse_bind = true;  // skinning differs from model
    o.clips = 3;
    o.seed = 20261215;
    return anim::generate_crowd(o);
}

}  // namespace

TEST_CASE("interop: an adopted device samples a crowd, and the host's own shader reads the skinning matrices",
          "[gpu][interop]") {
    QUATVK_REQUIRE_DEVICE();
    const anim::Crowd crowd = small_crowd();
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    const std::size_t joints = want.model.size();
    g_messages = 0;
    {
        HostRenderer host(joints * sizeof(anim::Mat3x4));
        {
            Device device = Device::adopt(host.adopt_info());
            CHECK(device.adopted());
            CHECK_FALSE(device.validation_enabled());  // the host's layer and messenger, not quatvk's
            CHECK(vulkan::device(device) == host.device);
            CHECK(vulkan::queue(device) == host.queue);
            anim::AnimationEngine engine(device);
            engine.upload(crowd.set);
            anim::Frame frame(engine);
            anim::ModelPoses model = engine.make_model_poses(crowd.instances);
            anim::ModelPoses skin = engine.make_model_poses(crowd.instances);
            const anim::PoseJob pose{crowd.instances, &model, &skin};

            // 1. quatvk records into the host's command buffer; the host's pass reads the result.
            host.begin();
            vulkan::begin_frame(frame, host.cmd);
            REQUIRE(frame.add(pose));
            vulkan::end_frame(frame);
            REQUIRE(skin.first_joint().size() == crowd.instances.size());
            for (std::size_t i = 0; i < crowd.instances.size(); ++i) CHECK(skin.first_joint()[i] == want.first_joint[i]);
            CHECK(vulkan::buffer(skin).buffer != vulkan::buffer(model).buffer);
            CHECK(vulkan::buffer(skin).range == joints * sizeof(anim::Mat3x4));
            vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            host.record_copy(vulkan::buffer(skin));
            host.submit_and_wait();
            const auto* got = static_cast<const anim::Mat3x4*>(host.dst_mapped);
            const double err = check::relative_matrix_error({got, joints}, want.skinning);
            INFO("skinning matrices read by the host's shader vs sample_cpu: " << err);
            CHECK(err <= check::pose_bounds.matrix);

            // 2. quatvk submits and signals the host's semaphore; the host's submission waits on it.
            std::memset(host.dst_mapped, 0xff, host.dst_bytes);
            VkSemaphore done = host.make_semaphore();
            frame.begin();
            REQUIRE(frame.add(pose));
            vulkan::submit_frame(frame, {.signal = done});
            host.begin();
            host.record_copy(vulkan::buffer(model));
            host.submit_and_wait(done);
            const double err2 = check::relative_matrix_error({got, joints}, want.model);
            INFO("model matrices after submit_frame + semaphore vs sample_cpu: " << err2);
            CHECK(err2 <= check::pose_bounds.matrix);
            frame.wait();  // quatvk's submission (its fence) done: the host views are current too
            CHECK(check::relative_matrix_error(model.matrices(), want.model) <= check::pose_bounds.matrix);
            // 3. The same with a timeline semaphore and a value, where the device has them.
            VkSemaphore tl = VK_NULL_HANDLE;
            if (host.timeline) {
                std::memset(host.dst_mapped, 0xff, host.dst_bytes);
                tl = host.make_semaphore(true);
                frame.begin();
                REQUIRE(frame.add(pose));
                vulkan::submit_frame(frame, {.signal = tl, .signal_value = 5});
                host.begin();
                host.record_copy(vulkan::buffer(skin));
                host.submit_and_wait(tl, 5);
                const double err3 = check::relative_matrix_error({got, joints}, want.skinning);
                INFO("skinning matrices after submit_frame + timeline semaphore (value 5): " << err3);
                CHECK(err3 <= check::pose_bounds.matrix);
                frame.wait();
            } else {
                WARN("SKIPPED timeline part: the device has no timeline semaphores");
            }
            // The one-call convenience on the same engine gives the same matrices.
            const anim::PoseView& view = engine.sample(crowd.instances);
            CHECK(check::relative_matrix_error(view.model, want.model) <= check::pose_bounds.matrix);
            // Only now has quatvk's submission that signals them completed (its fence, waited by
            // frame.wait()): a semaphore may be destroyed only after every batch using it. Before,
            // lavapipe's queue thread could still be signalling the timeline semaphore when it
            // went (a SEGV in its pthread_mutex_lock, seen once under ASan).
            if (tl) host.destroy_semaphore(tl);
            host.destroy_semaphore(done);
        }  // quatvk gone: engine, then the last Device handle. The host's device lives on.
        CHECK(host.device != VK_NULL_HANDLE);
    }  // the host destroys its device and instance
    INFO("validation messages to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

// A random skinned mesh over the crowd's skeleton (fixed seed): 4 influences, normals, tangents.
anim::Mesh random_skinned_mesh(std::size_t vertices, std::uint32_t joints, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), weight(0.05f, 1.0f);
    std::uniform_int_distribution<std::uint32_t> joint(0, joints - 1);
    anim::Mesh m;
    m.name = "random";
    m.skinned = true;
    m.file_normals = true;
    for (std::size_t v = 0; v < vertices; ++v) {
        m.positions.emplace_back(unit(rng), unit(rng), unit(rng));
        m.normals.push_back(glm::normalize(glm::vec3(unit(rng), unit(rng), 1.5f)));
        m.tangents.emplace_back(glm::normalize(glm::vec3(1.5f, unit(rng), 0.0f)), 1.0f);
        glm::vec4 w(weight(rng), weight(rng), weight(rng), weight(rng));
        m.weights.push_back(w / (w.x + w.y + w.z + w.w));
        m.joints.emplace_back(joint(rng), joint(rng), joint(rng), joint(rng));
    }
    return m;
}

// The skin cache on the renderer's device: posed and skinned in the host's command buffer, into
// quatvk's vertex buffer and into the host's own buffer (caller_output); the host's shader reads
// them. Positions within 2e-6 of the largest coordinate, as the skin-cache tests bound GPU vs CPU.
TEST_CASE("interop: the skin cache recorded into the host's command buffer, its vertices read by the host's shader",
          "[gpu][interop][skin]") {
    QUATVK_REQUIRE_DEVICE();
    const anim::Crowd crowd = small_crowd();
    const std::vector<anim::Instance> instances(crowd.instances.begin(), crowd.instances.begin() + 8);
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, instances);
    const anim::Mesh mesh = random_skinned_mesh(200, 24, 7);
    const std::size_t n = instances.size(), V = mesh.vertex_count();
    for (const anim::Instance& x : instances) REQUIRE(crowd.set.skeletons[x.skeleton].joint_count() >= 24);
    std::vector<anim::SkinnedVertex> cpu(n * V);
    for (std::size_t i = 0; i < n; ++i)
        anim::skin_cpu(mesh, std::span<const anim::Mat3x4>(want.skinning).subspan(want.first_joint[i]), {},
                       anim::SkinningMethod::dqs, std::span(cpu).subspan(i * V, V));
    double scale = 0;
    for (const auto& v : cpu) scale = std::max({scale, std::abs(double(v.position.x)), std::abs(double(v.position.y)), std::abs(double(v.position.z))});
    auto worst = [&](const anim::SkinnedVertex* got) {
        double e = 0;
        for (std::size_t k = 0; k < cpu.size(); ++k)
            for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(double(got[k].position[c]) - double(cpu[k].position[c])) / scale);
        return e;
    };
    g_messages = 0;
    {
        HostRenderer host(n * V * sizeof(anim::SkinnedVertex));
        {
            Device device = Device::adopt(host.adopt_info());
            anim::AnimationEngine engine(device);
            engine.upload(crowd.set);
            anim::Frame frame(engine);
            anim::ModelPoses model = engine.make_model_poses(instances), skin = engine.make_model_poses(instances);
            const anim::ResidentMesh resident = engine.upload_mesh(mesh);
            anim::SkinnedVertices vertices = engine.make_skinned_vertices(n * V);
            host.begin();
            vulkan::begin_frame(frame, host.cmd);
            REQUIRE(frame.add(anim::PoseJob{instances, &model, &skin}));
            REQUIRE(frame.add(anim::SkinMeshJob{&resident, &skin, 0, n, {}, anim::SkinningMethod::dqs, &vertices}));
            vulkan::end_frame(frame);
            vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            host.record_copy(vulkan::buffer(vertices));
            host.submit_and_wait();
            const double e1 = worst(static_cast<const anim::SkinnedVertex*>(host.dst_mapped));
            INFO("skinned vertices (quatvk's buffer) read by the host's shader vs skin_cpu: " << e1);
            CHECK(e1 <= 2e-6);
            // Into the host's own buffer: the job writes it directly.
            std::memset(host.dst_mapped, 0xff, host.dst_bytes);
            const vulkan::BufferRange mine{host.dst, 0, host.dst_bytes};
            host.begin();
            vulkan::begin_frame(frame, host.cmd);
            REQUIRE(frame.add(anim::PoseJob{instances, &model, &skin}));
            anim::SkinMeshJob job{&resident, &skin, 0, n, {}, anim::SkinningMethod::dqs};
            job.caller_output = &mine;
            REQUIRE(frame.add(job));
            vulkan::end_frame(frame);
            vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT);
            host.submit_and_wait();
            const double e2 = worst(static_cast<const anim::SkinnedVertex*>(host.dst_mapped));
            INFO("skinned vertices written into the host's buffer vs skin_cpu: " << e2);
            CHECK(e2 <= 2e-6);
        }
    }
    INFO("validation messages to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: three frames in flight over one resident set, recorded into the host's command buffers, submitted back to back",
          "[gpu][interop][resident]") {
    QUATVK_REQUIRE_DEVICE();
    anim::Crowd crowd = small_crowd();
    g_messages = 0;
    {
        std::vector<std::vector<anim::Instance>> frames;
        std::vector<anim::PoseBatch> want;
        for (std::uint32_t k = 0; k < 3; ++k) {  // each frame its own instances and count
            anim::randomize_times(crowd, 700 + k);
            frames.push_back(crowd.instances);
            frames.back().resize(crowd.instances.size() - 5 * k);
            want.push_back(anim::sample_cpu(crowd.set, frames.back()));
        }
        const std::size_t bytes = want[0].skinning.size() * sizeof(anim::Mat3x4);
        HostRenderer host(bytes);
        {
            Device device = Device::adopt(host.adopt_info());
            const anim::ResidentSet set(device, crowd.set);  // uploaded once
            anim::AnimationEngine engine(set);
            // Three frames over the one engine, each with its own instances and pose buffers.
            std::vector<std::unique_ptr<anim::Frame>> slots;
            std::vector<anim::ModelPoses> model, skin;
            for (std::size_t k = 0; k < 3; ++k) {
                slots.push_back(std::make_unique<anim::Frame>(engine));
                model.push_back(engine.make_model_poses(frames[k]));
                skin.push_back(engine.make_model_poses(frames[k]));
                host.add_slot(bytes);
            }
            for (std::size_t k = 0; k < 3; ++k) {
                const HostRenderer::Slot& s = host.slots[k];
                host.begin(s.cmd);
                vulkan::begin_frame(*slots[k], s.cmd);
                REQUIRE(slots[k]->add(anim::PoseJob{frames[k], &model[k], &skin[k]}));
                vulkan::end_frame(*slots[k]);
                REQUIRE(vulkan::buffer(skin[k]).range == want[k].skinning.size() * sizeof(anim::Mat3x4));
                vulkan::barrier_before_read(device, s.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
                host.record_copy(s.cmd, s.set, s.dst, s.bytes, vulkan::buffer(skin[k]));
                host.submit(s);  // no host wait between the frames
            }
            for (std::size_t k = 0; k < 3; ++k) {
                host.wait(host.slots[k]);
                const auto* got = static_cast<const anim::Mat3x4*>(host.slots[k].mapped);
                const double err = check::relative_matrix_error({got, want[k].skinning.size()}, want[k].skinning);
                INFO("frame " << k << ": skinning matrices read by the host's shader vs sample_cpu: " << err);
                CHECK(err <= check::pose_bounds.matrix);
            }
        }
    }
    INFO("validation messages (synchronization validation on) to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: GPU-driven input, the host's own shader writes the instance list and count, quatvk reads them there",
          "[gpu][interop][indirect]") {
    QUATVK_REQUIRE_DEVICE();
    const anim::Crowd crowd = small_crowd();  // one skeleton of 24 joints, 3 clips
    constexpr std::size_t kCapacity = 20;     // as test_instance_list.comp
    const std::size_t stride = crowd.set.skeletons[0].joint_count();
    g_messages = 0;
    {
        HostRenderer host(kCapacity * stride * sizeof(anim::Mat3x4));
        {
            Device device = Device::adopt(host.adopt_info());
            VkBuffer list = VK_NULL_HANDLE, count = VK_NULL_HANDLE;
            VkDeviceMemory list_memory = VK_NULL_HANDLE, count_memory = VK_NULL_HANDLE;
            void* list_mapped = nullptr;
            void* count_mapped = nullptr;
            host.make_host_buffer(kCapacity * 16, list, list_memory, list_mapped);
            host.make_host_buffer(4, count, count_memory, count_mapped);
            const vulkan::GpuInstances ok{.instances = {list, 0, kCapacity * 16}, .count = {count, 0, 4}, .capacity = kCapacity};
            // The set whole, then split by clips into pages (a set over one binding: a page per clip
            // here): each page's dispatch poses its clips' records, the first one the invalid ones.
            // Float keys, then compact keys (decoded by the same general path; the reference is
            // then what the set holds, anim::decode).
            for (const bool compact : {false, true})
            for (const std::size_t part : {0, 1}) {
                anim::BuildOptions keys;
                keys.compress.enabled = compact;
                const anim::GpuAnimationSet built = anim::build(crowd.set, keys);
                const anim::AnimationSet reference = compact ? anim::decode(built) : crowd.set;
                const std::size_t clip_bytes = built.key_bytes() / 3;
                const std::size_t limit = part ? clip_bytes + clip_bytes / 2 : 0;
                INFO((limit ? "paged set" : "whole set") << (compact ? ", compact keys" : ""));
                const anim::ResidentSet set(device, built, anim::ResidentSetOptions{.max_set_buffer_bytes = limit});
                CHECK(set.pages() == (limit ? 3u : 1u));
                anim::AnimationEngine engine(set);
                anim::Frame frame_slot(engine);
                anim::ModelPoses model = engine.make_model_slots(kCapacity);
                anim::LocalPoses local = engine.make_local_slots(kCapacity);
                REQUIRE(model.first_joint().size() == kCapacity);
                CHECK(model.first_joint()[5] == 5 * stride);
                REQUIRE(vulkan::buffer(model).range == kCapacity * stride * sizeof(anim::Mat3x4));
                std::vector<anim::Mat3x4> previous;
                for (std::uint32_t frame = 0; frame < 3; ++frame) {
                    INFO("frame " << frame);
                    std::memset(host.dst_mapped, 0xff, host.dst_bytes);
                    host.begin();
                    host.record_instance_list(host.cmd, list, count, frame);  // the renderer's culling pass
                    vulkan::begin_frame(frame_slot, host.cmd);
                    REQUIRE(frame_slot.add(anim::PoseJob{.model = &model, .gpu_instances = &ok}));
                    vulkan::end_frame(frame_slot);
                    vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
                    host.record_copy(vulkan::buffer(model));
                    host.submit_and_wait();
                    // The same records on the host (test_instance_list.comp's formula), for the reference.
                    const std::size_t n = kCapacity - 3 * frame;
                    std::vector<anim::Instance> valid;
                    std::vector<std::size_t> slot;
                    for (std::uint32_t i = 0; i < n; ++i) {
                        if (i == 3 && frame % 2 == 1) continue;  // clip 7: out of range
                        valid.push_back({0, (i + frame) % 3, float(i) * 0.25f + float(frame) * 0.5f - 0.75f,
                                         i % 2 ? anim::WrapMode::loop : anim::WrapMode::clamp});
                        slot.push_back(i);
                    }
                    const anim::PoseBatch want = anim::sample_cpu(reference, valid);
                    const auto* got = static_cast<const anim::Mat3x4*>(host.dst_mapped);
                    double worst = 0;
                    for (std::size_t k = 0; k < valid.size(); ++k)
                        worst = std::max(worst, check::relative_matrix_error({got + slot[k] * stride, stride},
                                                                          {want.model.data() + want.first_joint[k], stride}));
                    INFO("model matrices of the GPU-driven list vs sample_cpu of the same records: " << worst);
                    CHECK(worst <= check::pose_bounds.matrix);
                    if (frame % 2 == 1) {  // the invalid record: identity transforms in its slot
                        const anim::Mat3x4 identity{};
                        const std::vector<anim::Mat3x4> ids(stride, identity);
                        CHECK(check::relative_matrix_error({got + 3 * stride, stride}, ids) == 0);
                    }
                    // Past the count: not written (what the frame before left there).
                    if (frame > 0)
                        CHECK(std::memcmp(got + n * stride, previous.data() + n * stride,
                                          (kCapacity - n) * stride * sizeof(anim::Mat3x4)) == 0);
                    previous.assign(got, got + kCapacity * stride);
                    // The sample job reads the same list into local transforms (a frame quatvk
                    // submits: its host view is then current on any device).
                    frame_slot.begin();
                    REQUIRE(frame_slot.add(anim::SampleJob{.output = &local, .gpu_instances = &ok}));
                    frame_slot.run();
                    double local_worst = 0;
                    for (std::size_t k = 0; k < valid.size(); ++k)
                        for (std::size_t j = 0; j < stride; ++j) {
                            const anim::Transform& g = local.transforms()[slot[k] * stride + j];
                            const anim::Transform& w = want.local[want.first_joint[k] + j];
                            local_worst = std::max(local_worst, double(quatvk::angle_between(g.rotation, w.rotation)));
                        }
                    INFO("local rotations of the GPU-driven sample job vs sample_cpu: " << local_worst << " rad");
                    CHECK(local_worst <= 1e-6);  // anim_engine.hpp: local rotations 1e-6 rad
                    if (frame % 2 == 1)  // the invalid record: identity transforms in its slot
                        for (std::size_t j = 0; j < stride; ++j) {
                            const anim::Transform& g = local.transforms()[3 * stride + j];
                            CHECK((g.rotation == glm::quat(1, 0, 0, 0) && g.translation == glm::vec3(0) &&
                                   g.scale == glm::vec3(1)));
                        }
                }
            }
            const anim::ResidentSet set(device, crowd.set);
            anim::AnimationEngine engine(set);
            anim::ModelPoses model = engine.make_model_slots(kCapacity);
            // What cannot be read is refused, naming it, before anything is recorded.
            using Catch::Matchers::Contains;
            auto refusal = [](const anim::PoseJob& job) { return job.validate().message; };
            anim::AnimationEngine empty(device);
            CHECK_THROWS_WITH(empty.make_model_slots(kCapacity), Contains("nothing uploaded"));
            CHECK_THROWS_WITH(engine.make_model_slots(0), Contains("capacity 0"));
            CHECK_THROWS_WITH(engine.make_model_slots(std::size_t(1) << 30), Contains("more than one storage binding"));
            vulkan::GpuInstances bad = ok;
            bad.count.buffer = VK_NULL_HANDLE;
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("PoseJob: the instance or count buffer is VK_NULL_HANDLE"));
            bad = ok;
            bad.instances.range = 16 * kCapacity - 1;
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("less than 20 records of 16 bytes"));
            bad = ok;
            bad.count.range = 2;
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("fewer than 4 bytes"));
            bad = ok;
            bad.count.offset = 1;
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("minStorageBufferOffsetAlignment"));
            bad = ok;
            bad.capacity = kCapacity + 1;
            bad.instances.range = 16 * (kCapacity + 1);
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("the output's slot layout 20 slots"));
            bad = ok;
            bad.capacity = 0;
            CHECK_THAT(refusal({.model = &model, .gpu_instances = &bad}), Contains("capacity 0"));
            // A slot layout is the GPU-driven job's alone, and it needs one.
            anim::ModelPoses laid_out = engine.make_model_poses(crowd.instances);
            CHECK_THAT(refusal({.model = &laid_out, .gpu_instances = &ok}), Contains("model is not a slot layout"));
            CHECK_THAT(refusal({crowd.instances, &model}), Contains("model is a slot layout"));
            anim::ModelPoses other_slots = engine.make_model_slots(kCapacity);
            CHECK_THAT((anim::SkinJob{&model, &other_slots}.validate().message), Contains("input is a slot layout"));
            CHECK_THAT(refusal({crowd.instances, &model, nullptr, &ok}), Contains("both instances and gpu_instances"));
            host.destroy_buffer(list, list_memory);
            host.destroy_buffer(count, count_memory);
        }
    }
    INFO("validation messages (synchronization validation on) to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: a frame submitted by quatvk signals the host's semaphore (vulkan::submit_frame)", "[gpu][interop][frame]") {
    QUATVK_REQUIRE_DEVICE();
    const anim::Crowd crowd = small_crowd();
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    g_messages = 0;
    {
        HostRenderer host(want.model.size() * sizeof(anim::Mat3x4));
        {
            Device device = Device::adopt(host.adopt_info());
            const anim::ResidentSet set(device, crowd.set);
            anim::AnimationEngine engine(set);
            anim::LocalPoses local = engine.make_local_poses(crowd.instances);
            anim::ModelPoses model = engine.make_model_poses(crowd.instances);
            anim::Frame frame(engine);
            VkSemaphore done = host.make_semaphore();
            frame.begin();
            REQUIRE(frame.add(anim::SampleJob{crowd.instances, &local}));
            REQUIRE(frame.add(anim::LocalToModelJob{&local, {}, &model}));
            vulkan::submit_frame(frame, {.signal = done});  // returns at once
            host.begin();
            host.record_copy(vulkan::buffer(model));
            host.submit_and_wait(done);  // the host's submission waits on quatvk's
            const auto* got = static_cast<const anim::Mat3x4*>(host.dst_mapped);
            const double err = check::relative_matrix_error({got, want.model.size()}, want.model);
            INFO("model matrices after submit_frame + semaphore vs sample_cpu: " << err);
            CHECK(err <= check::pose_bounds.matrix);
            frame.wait();  // quatvk's submission complete: the semaphore may go now
            CHECK(frame.ready());
            CHECK(check::relative_matrix_error(model.matrices(), want.model) <= check::pose_bounds.matrix);  // host view current
            host.destroy_semaphore(done);
        }
    }
    INFO("validation messages to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: the animation stages recorded into the host's command buffer (begin_frame / end_frame)",
          "[gpu][interop]") {
    QUATVK_REQUIRE_DEVICE();
    const anim::Crowd crowd = small_crowd();
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    const std::size_t joints = want.model.size();
    g_messages = 0;
    {
        HostRenderer host(joints * sizeof(anim::Mat3x4));
        {
            Device device = Device::adopt(host.adopt_info());
            anim::AnimationEngine engine(device);
            engine.upload(crowd.set);
            anim::LocalPoses local = engine.make_local_poses(crowd.instances);
            anim::ModelPoses model = engine.make_model_poses(crowd.instances), skin = engine.make_model_poses(crowd.instances);
            anim::Frame frame(engine);
            host.begin();
            vulkan::begin_frame(frame, host.cmd);
            REQUIRE(frame.add(anim::SampleJob{crowd.instances, &local}));
            REQUIRE(frame.add(anim::LocalToModelJob{&local, {}, &model}));
            REQUIRE(frame.add(anim::SkinJob{&model, &skin}));
            vulkan::end_frame(frame);
            vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            host.record_copy(vulkan::buffer(skin));
            host.submit_and_wait();
            const auto* got = static_cast<const anim::Mat3x4*>(host.dst_mapped);
            const double err = check::relative_matrix_error({got, joints}, want.skinning);
            INFO("skinning matrices of the recorded stages, read by the host's shader, vs sample_cpu: " << err);
            CHECK(err <= check::pose_bounds.matrix);
        }
    }
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: the batch engine's mapped buffers are bound by the host and slerped in its command buffer",
          "[gpu][interop]") {
    QUATVK_REQUIRE_DEVICE();
    const std::size_t n = 5000;
    const auto a = random_quats(n, 71), b = random_quats(n, 72);
    const auto t = random_floats(n, 73, 0.0f, 1.0f);
    g_messages = 0;
    {
        HostRenderer host(n * sizeof(glm::quat));
        for (bool staging : {false, true}) {  // staging: the discrete-GPU path, uploads recorded too
            AdoptInfo info = host.adopt_info();
            info.force_staging = staging;
            Device device = Device::adopt(info);
            CHECK(device.unified_memory() == (!staging && device.info().type != "discrete"));
            Engine engine(device);
            auto m = engine.map_interpolate(n);
            std::copy(a.begin(), a.end(), m.a.begin());
            std::copy(b.begin(), b.end(), m.b.begin());
            std::copy(t.begin(), t.end(), m.t.begin());
            const vulkan::InterpolateBuffers bufs = vulkan::mapped_buffers(engine);
            CHECK(bufs.out.range == n * 16);
            CHECK(bufs.t.range == n * 4);
            host.begin();
            vulkan::record_interpolate_mapped(engine, host.cmd, GpuMode::slerp);
            vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            host.record_copy(bufs.out);
            host.submit_and_wait();
            const auto* got = static_cast<const glm::quat*>(host.dst_mapped);
            double worst = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const glm::dquat want = quatvk::slerp(glm::dquat(a[i]), glm::dquat(b[i]), double(t[i]));
                worst = std::max(worst, angle_between(glm::dquat(got[i]), want));
            }
            INFO("staging " << staging << ": slerp read by the host's shader vs float64: " << worst << " rad");
            CHECK(worst <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
        }
    }
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: batch jobs on the host's own buffers (vulkan::record_batch), in chunks, read by its shader",
          "[gpu][interop][batch]") {
    QUATVK_REQUIRE_DEVICE();
    const std::size_t n = 3000;  // three chunks of 1024 with the engine's small chunk limit
    auto a = random_quats(n, 81);
    const auto b = random_quats(n, 82);
    const auto t = random_floats(n, 83, 0.0f, 1.0f);
    a[7] = glm::quat(0, 0, 0, 0);  // invalid: the documented outputs (identity, [I | 0]), not counted
    const auto points = random_points(n, 84, 10.0f);
    std::vector<glm::vec4> translation(n);  // the device layout: vec4, w ignored
    for (std::size_t i = 0; i < n; ++i) translation[i] = glm::vec4(points[i], 0.0f);
    g_messages = 0;
    {
        HostRenderer host(n * sizeof(Mat3x4));
        {
            Device device = Device::adopt(host.adopt_info());
            EngineOptions o;
            o.max_elements_per_chunk = 1024;
            Engine engine(device, o);
            // The host's buffers: inputs written in place, outputs its own too.
            struct HostBuffer {
                VkBuffer buffer = VK_NULL_HANDLE;
                VkDeviceMemory memory = VK_NULL_HANDLE;
                void* mapped = nullptr;
                std::size_t bytes = 0;
                vulkan::BufferRange range() const { return {buffer, 0, bytes}; }
            };
            auto make = [&](std::size_t bytes, const void* data) {
                HostBuffer h;
                h.bytes = bytes;
                host.make_host_buffer(bytes, h.buffer, h.memory, h.mapped);
                if (data) std::memcpy(h.mapped, data, bytes);
                return h;
            };
            const HostBuffer ha = make(n * 16, a.data()), hb = make(n * 16, b.data()), ht = make(n * 4, t.data());
            const HostBuffer hp = make(n * 16, translation.data()), out = make(n * sizeof(Mat3x4), nullptr);
            const HostBuffer status = make(n * 4, nullptr);
            const auto* got_q = static_cast<const glm::quat*>(host.dst_mapped);
            const auto* got_m = static_cast<const Mat3x4*>(host.dst_mapped);
            auto run = [&](const vulkan::DeviceBatchJob& job, std::size_t out_bytes) {
                host.begin();
                vulkan::record_batch(engine, host.cmd, job);
                vulkan::barrier_before_read(device, host.cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
                host.record_copy({out.buffer, 0, out_bytes});
                host.submit_and_wait();
            };
            // slerp
            run({.op = GpuOp::interpolate, .mode = GpuMode::slerp, .a = ha.range(), .b = hb.range(), .t = ht.range(),
                 .out = out.range(), .n = n},
                n * 16);
            double worst = 0;
            for (std::size_t i = 0; i < n; ++i) {
                if (i == 7) {
                    CHECK(got_q[i] == glm::quat(1, 0, 0, 0));
                    continue;
                }
                const glm::dquat want = quatvk::slerp(glm::dquat(a[i]), glm::dquat(b[i]), double(t[i]));
                worst = std::max(worst, angle_between(glm::dquat(got_q[i]), want));
            }
            INFO("record_batch slerp vs float64: " << worst << " rad");
            CHECK(worst <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
            // to-matrix with the host's translations
            run({.op = GpuOp::to_matrix, .a = ha.range(), .b = hp.range(), .out = out.range(), .n = n}, n * sizeof(Mat3x4));
            std::vector<glm::quat> valid(a);
            valid[7] = glm::quat(1, 0, 0, 0);  // the invalid element's documented output: [I | 0]
            std::vector<glm::vec3> valid_points(points);
            valid_points[7] = glm::vec3(0);
            std::vector<Mat3x4d> want_m(n);
            reference_to_matrix(valid, valid_points, want_m);
            const CompareReport rm = compare(std::span<const Mat3x4>(got_m, n), want_m);
            INFO("record_batch to-matrix vs float64: " << rm.summary());
            CHECK(rm.max_error <= gpu_tolerance(GpuOp::to_matrix));
            // normalize writes the status of each element into the host's buffer
            run({.op = GpuOp::normalize, .a = ha.range(), .out = out.range(), .status = status.range(), .n = n}, n * 16);
            const auto* st = static_cast<const std::uint32_t*>(status.mapped);
            CHECK(st[7] == std::uint32_t(InputStatus::zero));
            CHECK(std::count(st, st + n, std::uint32_t(InputStatus::ok)) == static_cast<long>(n - 1));
            // What cannot be read is refused, naming it, before anything is recorded.
            using Catch::Matchers::Contains;
            host.begin();
            vulkan::DeviceBatchJob bad{.op = GpuOp::compose, .a = ha.range(), .b = hb.range(), .out = out.range(), .n = n};
            bad.b.buffer = VK_NULL_HANDLE;
            CHECK_THROWS_WITH(vulkan::record_batch(engine, host.cmd, bad), Contains("record_batch (compose): b is VK_NULL_HANDLE"));
            bad.b = hb.range();
            bad.b.range = n * 16 - 1;
            CHECK_THROWS_WITH(vulkan::record_batch(engine, host.cmd, bad), Contains("b has 47999 bytes, less than 3000 elements of 16"));
            bad.b = hb.range();
            bad.out.offset = 4;
            CHECK_THROWS_WITH(vulkan::record_batch(engine, host.cmd, bad), Contains("out's offset is not a multiple of minStorageBufferOffsetAlignment"));
            EngineOptions tiny;
            tiny.max_elements_per_chunk = 1;  // chunks of 1024 (the least), so 3000 elements are 3
            Engine small(device, tiny);
            vulkan::DeviceBatchJob many{.op = GpuOp::compose, .a = ha.range(), .b = hb.range(), .out = out.range(), .n = n};
            many.n = 65 * 1024;  // 65 chunks: over the 64 one call records
            many.a.range = many.b.range = many.out.range = many.n * 16;
            CHECK_THROWS_WITH(vulkan::record_batch(small, host.cmd, many), Contains("over the 64 one call records"));
            CHECK_NOTHROW(vulkan::record_batch(engine, host.cmd, {.op = GpuOp::compose, .n = 0}));  // nothing to record
            host.submit_and_wait();
            for (const HostBuffer* h : {&ha, &hb, &ht, &hp, &out, &status}) host.destroy_buffer(h->buffer, h->memory);
        }
    }
    INFO("validation messages (synchronization validation on) to the host renderer's messenger (stderr has them)");
    CHECK(g_messages.load() == 0);
}

TEST_CASE("interop: Device::adopt refuses what it cannot use, naming it", "[gpu][interop]") {
    QUATVK_REQUIRE_DEVICE();
    CHECK_THROWS_WITH(Device::adopt(AdoptInfo{}), Catch::Contains("instance, physical_device, device and queue"));
    g_messages = 0;
    {
        HostRenderer host(256);
        AdoptInfo info = host.adopt_info();
        info.queue_family = 99;
        CHECK_THROWS_WITH(Device::adopt(info), Catch::Contains("queue family 99 does not exist"));
    }
    CHECK(g_messages.load() == 0);
}
