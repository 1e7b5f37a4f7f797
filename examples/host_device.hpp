// The host renderer of the examples frames_in_flight.cpp and gpu_driven.cpp. It stands in for your
// renderer, which has all of this already: plain Vulkan, nothing of quatvk's but BufferRange.
//  - its own loader: dlopen of libvulkan.so.1 and vkGetInstanceProcAddr (quatvk loads Vulkan the
//    same way and takes this entry point in AdoptInfo, so nothing links against libvulkan);
//  - an instance; with QUATVK_VALIDATION=1 and the Khronos layer installed, the layer and a
//    messenger that counts its warnings and errors (messages()), instance creation and
//    destruction included;
//  - the first device with Vulkan 1.1 and a compute queue family, created with shaderInt64
//    where supported, one queue;
//  - per frame slot a command buffer, a fence and a host-visible read-back buffer: the renderer's
//    "pass that reads quatvk's results" is a copy into it, so that the examples can check them.
// Errors throw std::runtime_error; NoDevice where there is no loader, driver or suitable device.
#pragma once

#include <quatvk/vulkan.hpp>

#include <dlfcn.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace example {

struct NoDevice : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Validation messages (warnings and errors) reported to the host's messenger, over the process.
inline std::atomic<unsigned>& messages() {
    static std::atomic<unsigned> count{0};
    return count;
}

// After the host device and instance are gone (so leaks at destruction are counted): true when
// the messenger saw nothing, else prints the FAIL line.
inline bool host_validation_clean() {
    if (messages() == 0) return true;
    std::printf("FAIL: %u validation messages to the host renderer's messenger (see stderr)\n", messages().load());
    return false;
}

inline VKAPI_ATTR VkBool32 VKAPI_CALL count_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                    const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++messages();
    std::fprintf(stderr, "host renderer's messenger: %s\n", data && data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

inline void vk_check(VkResult result, const char* call) {
    if (result != VK_SUCCESS) throw std::runtime_error(std::string(call) + " failed (VkResult " + std::to_string(result) + ")");
}

// A Vulkan create-info (or other input) struct: zeros but its sType.
template <class T> T vk_struct(VkStructureType type) {
    T info{};
    info.sType = type;
    return info;
}

// A host-visible, coherent buffer, mapped for its whole life.
struct HostBuffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkDeviceSize bytes = 0;
};

#define EXAMPLE_INSTANCE_FUNCTIONS(X)                                                                  \
    X(vkDestroyInstance) X(vkEnumeratePhysicalDevices) X(vkGetPhysicalDeviceProperties)                \
    X(vkGetPhysicalDeviceQueueFamilyProperties) X(vkGetPhysicalDeviceFeatures)                         \
    X(vkGetPhysicalDeviceMemoryProperties) X(vkCreateDevice) X(vkGetDeviceProcAddr)                    \
    X(vkCreateDebugUtilsMessengerEXT) X(vkDestroyDebugUtilsMessengerEXT)
#define EXAMPLE_DEVICE_FUNCTIONS(X)                                                                    \
    X(vkDestroyDevice) X(vkGetDeviceQueue) X(vkDeviceWaitIdle) X(vkCreateCommandPool)                  \
    X(vkDestroyCommandPool) X(vkAllocateCommandBuffers) X(vkResetCommandBuffer) X(vkBeginCommandBuffer) \
    X(vkEndCommandBuffer) X(vkCreateFence) X(vkDestroyFence) X(vkWaitForFences) X(vkResetFences)       \
    X(vkQueueSubmit) X(vkCreateBuffer) X(vkDestroyBuffer) X(vkGetBufferMemoryRequirements)             \
    X(vkAllocateMemory) X(vkFreeMemory) X(vkBindBufferMemory) X(vkMapMemory) X(vkCmdCopyBuffer)        \
    X(vkCmdPipelineBarrier)

class HostDevice {
public:
    // The objects quatvk::Device::adopt takes (frames_in_flight.cpp passes them field by field).
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t family = 0;  // a queue family with VK_QUEUE_COMPUTE_BIT
    VkQueue queue = VK_NULL_HANDLE;
    bool shader_int64 = false;  // enabled at vkCreateDevice

    // The same as an AdoptInfo (gpu_driven.cpp).
    quatvk::AdoptInfo adopt_info() const {
        return {.instance = instance, .physical_device = physical, .device = device, .queue_family = family,
                .queue = queue, .get_instance_proc_addr = get_instance_proc_addr, .shader_int64 = shader_int64};
    }

    // `slots` frame slots, each with a read-back buffer of `readback_bytes`.
    HostDevice(std::size_t slots, VkDeviceSize readback_bytes) {
        try {
            create_instance();
            create_device();
            auto pi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
            pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
            pi.queueFamilyIndex = family;
            vk_check(vkCreateCommandPool(device, &pi, nullptr, &pool_), "vkCreateCommandPool");
            for (std::size_t i = 0; i < slots; ++i) {
                Slot s;
                auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
                ai.commandPool = pool_;
                ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
                ai.commandBufferCount = 1;
                vk_check(vkAllocateCommandBuffers(device, &ai, &s.cmd), "vkAllocateCommandBuffers");
                auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
                fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // a slot not used yet is free
                vk_check(vkCreateFence(device, &fi, nullptr, &s.fence), "vkCreateFence");
                slots_.push_back(s);
                slots_.back().readback = make_buffer(readback_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
            }
        } catch (...) {
            destroy();
            throw;
        }
    }
    ~HostDevice() { destroy(); }
    std::size_t frames_in_flight() const { return slots_.size(); }
    HostDevice(const HostDevice&) = delete;
    HostDevice& operator=(const HostDevice&) = delete;

    // Waits for the fence of the slot's last submission, then begins its command buffer.
    VkCommandBuffer begin(std::size_t slot) {
        Slot& s = slots_.at(slot);
        vk_check(vkWaitForFences(device, 1, &s.fence, VK_TRUE, kTimeout), "vkWaitForFences");
        vk_check(vkResetFences(device, 1, &s.fence), "vkResetFences");
        vk_check(vkResetCommandBuffer(s.cmd, 0), "vkResetCommandBuffer");
        auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        vk_check(vkBeginCommandBuffer(s.cmd, &bi), "vkBeginCommandBuffer");
        return s.cmd;
    }
    // The renderer's pass that reads a buffer of quatvk's (after barrier_before_read with
    // VK_PIPELINE_STAGE_TRANSFER_BIT): here a copy into the slot's read-back buffer.
    void read_back(std::size_t slot, const quatvk::vulkan::BufferRange& source) {
        Slot& s = slots_.at(slot);
        if (source.range > s.readback.bytes) throw std::runtime_error("read_back: the range is larger than the read-back buffer");
        const VkBufferCopy region{source.offset, 0, source.range};
        vkCmdCopyBuffer(s.cmd, source.buffer, s.readback.buffer, 1, &region);
        auto mb = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(s.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
    }
    // Ends the slot's command buffer and submits it with the slot's fence (no wait).
    void submit(std::size_t slot) {
        Slot& s = slots_.at(slot);
        vk_check(vkEndCommandBuffer(s.cmd), "vkEndCommandBuffer");
        auto si = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
        si.commandBufferCount = 1;
        si.pCommandBuffers = &s.cmd;
        vk_check(vkQueueSubmit(queue, 1, &si, s.fence), "vkQueueSubmit");
    }
    // Waits for every slot's last submission.
    void wait_all() {
        for (const Slot& s : slots_) vk_check(vkWaitForFences(device, 1, &s.fence, VK_TRUE, kTimeout), "vkWaitForFences");
    }
    // What the slot's last read_back copied, once wait_all() (or begin of the slot) has returned.
    template <class T> std::span<const T> read(std::size_t slot, std::size_t count) const {
        const Slot& s = slots_.at(slot);
        if (count * sizeof(T) > s.readback.bytes) throw std::runtime_error("read: more than the read-back buffer holds");
        return {static_cast<const T*>(s.readback.mapped), count};
    }

    // A host-visible, coherent buffer of the renderer's own, mapped, filled with zeros.
    HostBuffer make_buffer(VkDeviceSize bytes, VkBufferUsageFlags usage) {
        HostBuffer b;
        b.bytes = bytes;
        auto bi = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
        bi.size = bytes;
        bi.usage = usage;
        vk_check(vkCreateBuffer(device, &bi, nullptr, &b.buffer), "vkCreateBuffer");
        buffers_.push_back(b);  // destroyed with the device
        HostBuffer& made = buffers_.back();
        VkMemoryRequirements req{};
        vkGetBufferMemoryRequirements(device, made.buffer, &req);
        VkPhysicalDeviceMemoryProperties mem{};
        vkGetPhysicalDeviceMemoryProperties(physical, &mem);
        const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        auto mai = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
        mai.allocationSize = req.size;
        mai.memoryTypeIndex = ~0u;
        for (std::uint32_t i = 0; i < mem.memoryTypeCount && mai.memoryTypeIndex == ~0u; ++i)
            if ((req.memoryTypeBits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & want) == want) mai.memoryTypeIndex = i;
        if (mai.memoryTypeIndex == ~0u) throw std::runtime_error("no host-visible, coherent memory type for a buffer");
        vk_check(vkAllocateMemory(device, &mai, nullptr, &made.memory), "vkAllocateMemory");
        vk_check(vkBindBufferMemory(device, made.buffer, made.memory, 0), "vkBindBufferMemory");
        vk_check(vkMapMemory(device, made.memory, 0, VK_WHOLE_SIZE, 0, &made.mapped), "vkMapMemory");
        std::memset(made.mapped, 0, bytes);
        return made;
    }

private:
    static constexpr std::uint64_t kTimeout = 60'000'000'000ull;  // ns
    struct Slot {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        HostBuffer readback;
    };
    void* lib_ = nullptr;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    std::vector<Slot> slots_;
    std::vector<HostBuffer> buffers_;
#define EXAMPLE_MEMBER(name) PFN_##name name = nullptr;
    EXAMPLE_INSTANCE_FUNCTIONS(EXAMPLE_MEMBER)
    EXAMPLE_DEVICE_FUNCTIONS(EXAMPLE_MEMBER)
#undef EXAMPLE_MEMBER

    void create_instance() {
        lib_ = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!lib_) throw NoDevice("no Vulkan loader: libvulkan.so.1 not found");
        get_instance_proc_addr = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib_, "vkGetInstanceProcAddr"));
        if (!get_instance_proc_addr) throw NoDevice("libvulkan.so.1 has no vkGetInstanceProcAddr");
        auto create = reinterpret_cast<PFN_vkCreateInstance>(get_instance_proc_addr(VK_NULL_HANDLE, "vkCreateInstance"));
        auto layers = reinterpret_cast<PFN_vkEnumerateInstanceLayerProperties>(
            get_instance_proc_addr(VK_NULL_HANDLE, "vkEnumerateInstanceLayerProperties"));
        // The same switch as quatvk's own devices: QUATVK_VALIDATION set and not "0".
        const char* env = std::getenv("QUATVK_VALIDATION");
        bool validation = env && *env && std::strcmp(env, "0") != 0;
        if (validation) {
            std::uint32_t n = 0;
            layers(&n, nullptr);
            std::vector<VkLayerProperties> props(n);
            layers(&n, props.data());
            bool found = false;
            for (const VkLayerProperties& l : props) found = found || std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
            if (!found) std::fprintf(stderr, "host renderer: QUATVK_VALIDATION=1 but the Khronos validation layer is not installed\n");
            validation = found;
        }
        auto mi = vk_struct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = count_message;
        auto app = vk_struct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
        app.pApplicationName = "quatvk example host";
        app.apiVersion = VK_API_VERSION_1_1;  // what quatvk needs
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        auto ci = vk_struct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
        ci.pApplicationInfo = &app;
        if (validation) {
            ci.enabledLayerCount = 1;
            ci.ppEnabledLayerNames = &layer;
            ci.enabledExtensionCount = 1;
            ci.ppEnabledExtensionNames = &extension;
            ci.pNext = &mi;  // messages of vkCreateInstance and vkDestroyInstance too
        }
        const VkResult r = create(&ci, nullptr, &instance);
        if (r == VK_ERROR_INCOMPATIBLE_DRIVER) throw NoDevice("vkCreateInstance: no Vulkan driver (VK_ERROR_INCOMPATIBLE_DRIVER)");
        vk_check(r, "vkCreateInstance");
#define EXAMPLE_LOAD(name) name = reinterpret_cast<PFN_##name>(get_instance_proc_addr(instance, #name));
        EXAMPLE_INSTANCE_FUNCTIONS(EXAMPLE_LOAD)
#undef EXAMPLE_LOAD
        if (validation) vk_check(vkCreateDebugUtilsMessengerEXT(instance, &mi, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }

    void create_device() {
        std::uint32_t count = 0;
        vk_check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
        std::vector<VkPhysicalDevice> devices(count);
        vk_check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
        for (VkPhysicalDevice pd : devices) {
            VkPhysicalDeviceProperties props{};
            vkGetPhysicalDeviceProperties(pd, &props);
            std::uint32_t n = 0;
            vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
            std::vector<VkQueueFamilyProperties> families(n);
            vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
            for (std::uint32_t f = 0; f < n && !physical; ++f)
                if (props.apiVersion >= VK_API_VERSION_1_1 && (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
                    physical = pd;
                    family = f;
                }
        }
        if (!physical) throw NoDevice(count ? "no Vulkan 1.1 device with a compute queue" : "the loader lists no device");
        VkPhysicalDeviceFeatures supported{}, enabled{};
        vkGetPhysicalDeviceFeatures(physical, &supported);
        enabled.shaderInt64 = supported.shaderInt64;  // quatvk's faster shaders where there is int64
        shader_int64 = enabled.shaderInt64 == VK_TRUE;
        const float priority = 1;
        auto qi = vk_struct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
        qi.queueFamilyIndex = family;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        auto di = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        di.pEnabledFeatures = &enabled;
        vk_check(vkCreateDevice(physical, &di, nullptr, &device), "vkCreateDevice");
#define EXAMPLE_LOAD(name) name = reinterpret_cast<PFN_##name>(vkGetDeviceProcAddr(device, #name));
        EXAMPLE_DEVICE_FUNCTIONS(EXAMPLE_LOAD)
#undef EXAMPLE_LOAD
        vkGetDeviceQueue(device, family, 0, &queue);
    }

    // Everything in reverse order of creation; the device last but the instance (any object
    // left on it, the host's or quatvk's, is reported to the messenger here).
    void destroy() {
        if (device) {
            vkDeviceWaitIdle(device);
            for (const HostBuffer& b : buffers_) {
                vkDestroyBuffer(device, b.buffer, nullptr);
                vkFreeMemory(device, b.memory, nullptr);
            }
            for (const Slot& s : slots_) vkDestroyFence(device, s.fence, nullptr);
            if (pool_) vkDestroyCommandPool(device, pool_, nullptr);  // frees the command buffers
            vkDestroyDevice(device, nullptr);
            device = VK_NULL_HANDLE;
        }
        if (messenger_) vkDestroyDebugUtilsMessengerEXT(instance, messenger_, nullptr);
        messenger_ = VK_NULL_HANDLE;
        if (instance) vkDestroyInstance(instance, nullptr);
        instance = VK_NULL_HANDLE;
        if (lib_) dlclose(lib_);
        lib_ = nullptr;
    }
};

#undef EXAMPLE_INSTANCE_FUNCTIONS
#undef EXAMPLE_DEVICE_FUNCTIONS

}  // namespace example
