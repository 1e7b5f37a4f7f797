// Vulkan loading, device choice and the shared pools. See context.hpp.
#include "gpu/context.hpp"
#include "gpu/compute.hpp"  // PipelineCache

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace quatvk::gpu {

#define QUATVK_VK_DEFINE(name) PFN_##name name = nullptr;
QUATVK_VK_LOADER_FUNCTIONS(QUATVK_VK_DEFINE)
#undef QUATVK_VK_DEFINE

namespace {

std::atomic<std::uint64_t> g_validation_errors{0};
std::atomic<std::uint64_t> g_validation_warnings{0};

const char* const kDriverHint =
    "install a Vulkan driver: Debian package mesa-vulkan-drivers (lavapipe, runs on the CPU) or "
    "your GPU's driver";

}  // namespace

void load_vulkan() {
    static std::once_flag once;
    static std::string failure;
    std::call_once(once, [] {
        // QUATVK_VULKAN_LIBRARY names another loader (tests use a missing one).
        const char* name = std::getenv("QUATVK_VULKAN_LIBRARY");
        void* lib = nullptr;
        if (name && *name) {
            lib = dlopen(name, RTLD_NOW | RTLD_LOCAL);
        } else {
            lib = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
            if (!lib) lib = dlopen("libvulkan.so", RTLD_NOW | RTLD_LOCAL);
        }
        if (!lib) {
            failure = std::string("Vulkan loader ") + (name && *name ? name : "libvulkan.so.1") +
                      " not found: install the Debian package libvulkan1 (and a driver, e.g. mesa-vulkan-drivers)";
            return;
        }
#define QUATVK_VK_LOAD(name)                                                      \
    name = reinterpret_cast<PFN_##name>(dlsym(lib, #name));                       \
    if (!name && failure.empty())                                                 \
        failure = std::string("Vulkan loader libvulkan.so.1 lacks ") + #name +    \
                  ": it is older than Vulkan 1.1; upgrade the Debian package libvulkan1";
        QUATVK_VK_LOADER_FUNCTIONS(QUATVK_VK_LOAD)
#undef QUATVK_VK_LOAD
    });
    if (!failure.empty()) throw Error(failure);
}

void Functions::load_instance(PFN_vkGetInstanceProcAddr gipa, VkInstance instance) {
#define QUATVK_VK_LOAD(name)                                                               \
    name = reinterpret_cast<PFN_##name>(gipa(instance, #name));                            \
    if (!name) throw Error(std::string("Vulkan instance lacks ") + #name + " (quatvk needs Vulkan 1.1)");
    QUATVK_VK_INSTANCE_FUNCTIONS(QUATVK_VK_LOAD)
#undef QUATVK_VK_LOAD
}

void Functions::load_device(VkDevice device) {
#define QUATVK_VK_LOAD(name)                                                               \
    name = reinterpret_cast<PFN_##name>(vkGetDeviceProcAddr(device, #name));               \
    if (!name) throw Error(std::string("Vulkan device lacks ") + #name + " (quatvk needs Vulkan 1.1)");
    QUATVK_VK_DEVICE_FUNCTIONS(QUATVK_VK_LOAD)
#undef QUATVK_VK_LOAD
}

const char* result_name(VkResult r) {
    switch (r) {
#define CASE(x) case x: return #x;
        CASE(VK_SUCCESS) CASE(VK_NOT_READY) CASE(VK_TIMEOUT) CASE(VK_INCOMPLETE)
        CASE(VK_ERROR_OUT_OF_HOST_MEMORY) CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        CASE(VK_ERROR_INITIALIZATION_FAILED) CASE(VK_ERROR_DEVICE_LOST)
        CASE(VK_ERROR_MEMORY_MAP_FAILED) CASE(VK_ERROR_LAYER_NOT_PRESENT)
        CASE(VK_ERROR_EXTENSION_NOT_PRESENT) CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        CASE(VK_ERROR_INCOMPATIBLE_DRIVER) CASE(VK_ERROR_TOO_MANY_OBJECTS)
        CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) CASE(VK_ERROR_FRAGMENTED_POOL)
        CASE(VK_ERROR_OUT_OF_POOL_MEMORY) CASE(VK_ERROR_UNKNOWN)
#undef CASE
        default: return "VkResult(unknown)";
    }
}

void check(VkResult r, const char* what) {
    if (r == VK_SUCCESS || r == VK_INCOMPLETE) return;
    std::string msg = std::string("Vulkan ") + what + " failed: " + result_name(r);
    switch (r) {
        case VK_ERROR_DEVICE_LOST:
            msg += " (the device was lost: driver crash or reset; the engine must be recreated)";
            break;
        case VK_ERROR_OUT_OF_DEVICE_MEMORY:
            msg += " (out of device memory: use smaller chunks, EngineOptions::max_elements_per_chunk)";
            break;
        case VK_ERROR_OUT_OF_HOST_MEMORY: msg += " (out of host memory)"; break;
        case VK_ERROR_INCOMPATIBLE_DRIVER: msg += std::string(" (no usable driver: ") + kDriverHint + ")"; break;
        default: break;
    }
    throw Error(msg);
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* /*user*/) {
    const char* level = "info";
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        ++g_validation_errors;
        level = "error";
    } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        ++g_validation_warnings;
        level = "warning";
    }
    std::fprintf(stderr, "quatvk: vulkan %s: %s\n", level,
                 data && data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

bool has_layer(const char* name) {
    std::uint32_t n = 0;
    if (vkEnumerateInstanceLayerProperties(&n, nullptr) != VK_SUCCESS) return false;
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

std::string version_text(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

const char* type_name(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
        default: return "other";
    }
}

int type_rank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

// Index of a queue family with compute (preferring one without graphics), or -1.
int compute_family(const Functions& fn, VkPhysicalDevice pd) {
    std::uint32_t n = 0;
    fn.vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> fams(n);
    fn.vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fams.data());
    int best = -1;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!(fams[i].queueFlags & VK_QUEUE_COMPUTE_BIT) || fams[i].queueCount == 0) continue;
        if (best < 0 || !(fams[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) best = static_cast<int>(i);
    }
    return best;
}

DeviceInfo describe(const Functions& fn, VkPhysicalDevice pd, std::uint32_t index) {
    VkPhysicalDeviceSubgroupProperties subgroup{};
    subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
    VkPhysicalDeviceDriverProperties driver{};
    driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
    VkPhysicalDeviceProperties2 p2{};
    p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    VkPhysicalDeviceProperties p{};
    fn.vkGetPhysicalDeviceProperties(pd, &p);
    p2.pNext = &subgroup;
    // VkPhysicalDeviceDriverProperties is core in 1.2 only.
    if (p.apiVersion >= VK_API_VERSION_1_2) subgroup.pNext = &driver;
    fn.vkGetPhysicalDeviceProperties2(pd, &p2);

    DeviceInfo info;
    info.index = index;
    info.name = p.deviceName;
    info.type = type_name(p.deviceType);
    info.api_version = version_text(p.apiVersion);
    if (p.apiVersion >= VK_API_VERSION_1_2)
        info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    else
        info.driver = "driver version " + std::to_string(p.driverVersion);
    for (int i = 0; i < 3; ++i) {
        info.max_workgroup_count[i] = p.limits.maxComputeWorkGroupCount[i];
        info.max_workgroup_size[i] = p.limits.maxComputeWorkGroupSize[i];
    }
    info.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
    info.max_storage_buffer_range = p.limits.maxStorageBufferRange;
    info.subgroup_size = subgroup.subgroupSize;
    VkPhysicalDeviceMemoryProperties mem{};
    fn.vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
        if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            info.device_local_bytes = std::max<std::uint64_t>(info.device_local_bytes, mem.memoryHeaps[h].size);
    info.has_compute_queue = compute_family(fn, pd) >= 0;
    return info;
}

VkInstance create_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
    load_vulkan();
    std::uint32_t version = VK_API_VERSION_1_0;
    if (vkEnumerateInstanceVersion) vkEnumerateInstanceVersion(&version);
    if (version < VK_API_VERSION_1_1)
        throw Error("Vulkan loader is version " + version_text(version) +
                    ", quatvk needs 1.1: upgrade the Debian package libvulkan1");
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "quatvk";
    app.pEngineName = "quatvk";
    app.apiVersion = VK_API_VERSION_1_1;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkInstanceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ci.pApplicationInfo = &app;
    if (validation) {
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &layer;
        ci.enabledExtensionCount = 1;
        ci.ppEnabledExtensionNames = &ext;
        ci.pNext = messenger_info;  // messages of vkCreateInstance/vkDestroyInstance too
    }
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error(std::string("no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER): ") +
                    kDriverHint);
    check(r, "vkCreateInstance");
    return instance;
}

std::vector<VkPhysicalDevice> physical_devices(const Functions& fn, VkInstance instance) {
    std::uint32_t n = 0;
    check(fn.vkEnumeratePhysicalDevices(instance, &n, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> pds(n);
    check(fn.vkEnumeratePhysicalDevices(instance, &n, pds.data()), "vkEnumeratePhysicalDevices");
    pds.resize(n);
    return pds;
}

}  // namespace

std::vector<DeviceInfo> enumerate_devices() {
    VkInstance instance = create_instance(false, nullptr);
    std::vector<DeviceInfo> out;
    Functions fn;
    try {
        fn.load_instance(vkGetInstanceProcAddr, instance);
        auto pds = physical_devices(fn, instance);
        for (std::uint32_t i = 0; i < pds.size(); ++i) out.push_back(describe(fn, pds[i], i));
    } catch (...) {
        if (fn.vkDestroyInstance) fn.vkDestroyInstance(instance, nullptr);
        throw;
    }
    fn.vkDestroyInstance(instance, nullptr);
    return out;
}

namespace {
double checked_timeout(double seconds) {
    if (!(seconds > 0) || !std::isfinite(seconds))
        throw InvalidInput("wait_timeout_seconds must be positive and finite, not " + std::to_string(seconds));
    return seconds;
}
}  // namespace

Context::Context(const ContextOptions& options) : wait_timeout_s_(checked_timeout(options.wait_timeout_seconds)) {
    load_vulkan();
    bool validation = options.validation.value_or(env_flag("QUATVK_VALIDATION"));
    if (validation && !has_layer("VK_LAYER_KHRONOS_validation")) {
        std::fprintf(stderr,
                     "quatvk: QUATVK_VALIDATION=1 but the Khronos validation layer is not installed "
                     "(Debian package vulkan-validationlayers); running without it\n");
        validation = false;
    }
    VkDebugUtilsMessengerCreateInfoEXT mi{};
    mi.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = debug_callback;
    instance_ = create_instance(validation, &mi);
    try {
        fn_.load_instance(vkGetInstanceProcAddr, instance_);
        if (validation) {
            auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            destroy_messenger_ = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
            if (create && destroy_messenger_)
                check(create(instance_, &mi, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
        }
        std::string request = options.device;
        if (request.empty())
            if (const char* env = std::getenv("QUATVK_DEVICE")) request = env;
        pick_device(request);

        float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qi.queueFamilyIndex = queue_family_;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        // Optional features, enabled where the device has them (shaders keep a fallback).
        VkPhysicalDeviceFeatures supported{}, enabled{};
        fn_.vkGetPhysicalDeviceFeatures(physical_, &supported);
        enabled.shaderInt64 = supported.shaderInt64;
        shader_int64_ = supported.shaderInt64 == VK_TRUE;
        VkDeviceCreateInfo di{};
        di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        di.pEnabledFeatures = &enabled;
        check(fn_.vkCreateDevice(physical_, &di, nullptr, &device_), "vkCreateDevice");
        fn_.load_device(device_);
        fn_.vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
        unified_memory_ = has_unified_memory(options.force_staging);
        create_shared_objects();
        validation_ = validation;
    } catch (...) {
        destroy();
        throw;
    }
}

Context::Context(const AdoptInfo& a) : adopted_(true), wait_timeout_s_(checked_timeout(a.wait_timeout_seconds)) {
    if (!a.instance || !a.physical_device || !a.device || !a.queue)
        throw InvalidInput("Device::adopt: instance, physical_device, device and queue must all be given");
    PFN_vkGetInstanceProcAddr gipa = a.get_instance_proc_addr;
    if (!gipa) {
        load_vulkan();
        gipa = vkGetInstanceProcAddr;
    }
    instance_ = a.instance;
    physical_ = a.physical_device;
    device_ = a.device;
    queue_ = a.queue;
    queue_family_ = a.queue_family;
    if (a.queue_mutex) queue_mutex_ = a.queue_mutex;
    try {
        fn_.load_instance(gipa, instance_);
        VkPhysicalDeviceProperties p{};
        fn_.vkGetPhysicalDeviceProperties(physical_, &p);
        if (p.apiVersion < VK_API_VERSION_1_1)
            throw InvalidInput(std::string("Device::adopt: ") + p.deviceName + " supports only Vulkan " +
                               version_text(p.apiVersion) + ", quatvk needs 1.1");
        std::uint32_t n = 0;
        fn_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
        std::vector<VkQueueFamilyProperties> fams(n);
        fn_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, fams.data());
        if (queue_family_ >= n)
            throw InvalidInput("Device::adopt: queue family " + std::to_string(queue_family_) + " does not exist (" +
                               std::to_string(n) + " families)");
        if (!(fams[queue_family_].queueFlags & VK_QUEUE_COMPUTE_BIT))
            throw InvalidInput("Device::adopt: queue family " + std::to_string(queue_family_) +
                               " has no compute (VK_QUEUE_COMPUTE_BIT); quatvk runs compute shaders only, "
                               "give it a family with compute");
        // The index in the loader's list, for DeviceInfo (what QUATVK_DEVICE=<n> would pick).
        std::uint32_t index = 0;
        for (auto pd : physical_devices(fn_, instance_)) {
            if (pd == physical_) break;
            ++index;
        }
        info_ = describe(fn_, physical_, index);
        describe_device();
        fn_.load_device(device_);
        shader_int64_ = a.shader_int64;
        unified_memory_ = has_unified_memory(a.force_staging);
        create_shared_objects();
    } catch (...) {
        destroy();
        throw;
    }
}

bool Context::has_unified_memory(bool force_staging) {
    fn_.vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
    bool host_coherent = false;
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        auto f = memory_.memoryTypes[i].propertyFlags;
        if ((f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && (f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT))
            host_coherent = true;
    }
    return host_coherent && !force_staging && properties_.deviceType != VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
}

void Context::create_shared_objects() {
    pipelines_ = std::make_unique<PipelineCache>(*this);
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4096},
                                     {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 4096}};  // texel-read shaders: up to 7 per set
    VkDescriptorPoolCreateInfo dpi{};
    dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dpi.maxSets = 1024;
    dpi.poolSizeCount = 2;
    dpi.pPoolSizes = sizes;
    check(fn_.vkCreateDescriptorPool(device_, &dpi, nullptr, &descriptor_pool_), "vkCreateDescriptorPool");

    texel_reads_ = true;
    for (VkFormat f : {VK_FORMAT_R32G32B32A32_UINT, VK_FORMAT_R32_UINT}) {
        VkFormatProperties fp{};
        fn_.vkGetPhysicalDeviceFormatProperties(physical_, f, &fp);
        texel_reads_ = texel_reads_ && (fp.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT);
    }

    VkPipelineCacheCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
    check(fn_.vkCreatePipelineCache(device_, &ci, nullptr, &pipeline_cache_), "vkCreatePipelineCache");
}

void Context::pick_device(const std::string& request) {
    auto pds = physical_devices(fn_, instance_);
    if (pds.empty())
        throw Error(std::string("no Vulkan device: the loader found no driver; ") + kDriverHint);
    std::vector<DeviceInfo> infos;
    for (std::uint32_t i = 0; i < pds.size(); ++i) infos.push_back(describe(fn_, pds[i], i));
    auto usable = [&](std::uint32_t i) {
        VkPhysicalDeviceProperties p{};
        fn_.vkGetPhysicalDeviceProperties(pds[i], &p);
        return infos[i].has_compute_queue && p.apiVersion >= VK_API_VERSION_1_1;
    };
    int chosen = -1;
    if (!request.empty()) {
        char* end = nullptr;
        long idx = std::strtol(request.c_str(), &end, 10);
        if (end && *end == '\0') {
            if (idx < 0 || idx >= static_cast<long>(pds.size()))
                throw Error("QUATVK_DEVICE=" + request + ": there are only " + std::to_string(pds.size()) +
                            " Vulkan devices (see quatvk devices)");
            chosen = static_cast<int>(idx);
        } else {
            for (std::uint32_t i = 0; i < pds.size() && chosen < 0; ++i)
                if (infos[i].name.find(request) != std::string::npos) chosen = static_cast<int>(i);
            if (chosen < 0) throw Error("QUATVK_DEVICE=" + request + ": no Vulkan device has that in its name (see quatvk devices)");
        }
        if (!infos[chosen].has_compute_queue)
            throw Error("Vulkan device " + infos[chosen].name + " has no compute queue");
        if (!usable(chosen)) throw Error("Vulkan device " + infos[chosen].name + " supports only Vulkan " +
                                         infos[chosen].api_version + ", quatvk needs 1.1");
    } else {
        int best_rank = -1;
        for (std::uint32_t i = 0; i < pds.size(); ++i) {
            if (!usable(i)) continue;
            VkPhysicalDeviceProperties p{};
            fn_.vkGetPhysicalDeviceProperties(pds[i], &p);
            if (type_rank(p.deviceType) > best_rank) {
                best_rank = type_rank(p.deviceType);
                chosen = static_cast<int>(i);
            }
        }
        if (chosen < 0)
            throw Error("no Vulkan 1.1 device with a compute queue among " + std::to_string(pds.size()) +
                        " devices; " + kDriverHint);
    }
    physical_ = pds[chosen];
    info_ = infos[chosen];
    queue_family_ = static_cast<std::uint32_t>(compute_family(fn_, physical_));
    describe_device();
}

void Context::describe_device() {
    fn_.vkGetPhysicalDeviceProperties(physical_, &properties_);
    fn_.vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
    if (properties_.apiVersion >= VK_API_VERSION_1_1) {
        VkPhysicalDeviceMaintenance3Properties m3{};
        m3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
        VkPhysicalDeviceProperties2 p2{};
        p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        p2.pNext = &m3;
        fn_.vkGetPhysicalDeviceProperties2(physical_, &p2);
        max_memory_allocation_size_ = m3.maxMemoryAllocationSize;
    }
    std::uint32_t n = 0;
    fn_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
    std::vector<VkQueueFamilyProperties> fams(n);
    fn_.vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, fams.data());
    if (fams[queue_family_].timestampValidBits > 0)
        timestamp_period_s_ = static_cast<double>(properties_.limits.timestampPeriod) * 1e-9;
}

std::uint64_t Context::max_allocation_bytes(std::uint32_t type) const {
    std::uint64_t heap = memory_.memoryHeaps[memory_.memoryTypes[type].heapIndex].size;
    return max_memory_allocation_size_ ? std::min(heap, max_memory_allocation_size_) : heap;
}

std::uint64_t Context::max_allocation_bytes() const {
    std::uint64_t most = 0;
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) most = std::max(most, max_allocation_bytes(i));
    return most;
}

void Context::check_not_lost(const char* what) const {
    if (lost())
        throw Error(std::string(what) + ": the Vulkan device " + info_.name +
                    " was lost (VK_ERROR_DEVICE_LOST: a GPU reset or a removed device); make a new quatvk::Device");
}

void Context::check_device(VkResult r, const char* what) {
    if (r == VK_ERROR_DEVICE_LOST) mark_lost();
    check(r, what);
}

std::uint32_t Context::memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred) const {
    for (int pass = 0; pass < 2; ++pass) {
        VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
        for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
            if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
    }
    throw Error("Vulkan device " + info_.name + " has no memory type with the properties a buffer needs");
}

VkDescriptorSetLayout Context::set_layout(std::uint32_t bindings, std::uint32_t texel_mask) {
    std::lock_guard lock(layout_mutex_);
    const std::uint64_t key = std::uint64_t(bindings) << 32 | texel_mask;
    for (const auto& [k, layout] : set_layouts_)
        if (k == key) return layout;
    std::vector<VkDescriptorSetLayoutBinding> b;
    for (std::uint32_t i = 0; i < 32; ++i) {
        if (!(bindings >> i & 1u)) continue;
        VkDescriptorSetLayoutBinding d{};
        d.binding = i;
        d.descriptorType =
            (texel_mask >> i) & 1 ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        d.descriptorCount = 1;
        d.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        b.push_back(d);
    }
    VkDescriptorSetLayoutCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    ci.bindingCount = static_cast<std::uint32_t>(b.size());
    ci.pBindings = b.data();
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;
    check(fn_.vkCreateDescriptorSetLayout(device_, &ci, nullptr, &layout), "vkCreateDescriptorSetLayout");
    set_layouts_.emplace_back(key, layout);
    return layout;
}

void Context::destroy() noexcept {
    if (device_ && fn_.vkDestroyDevice) {
        // Every quatvk submission was waited for by its Commands; this also lets the driver's
        // own queue thread finish with them before their objects go (lavapipe's thread touches a
        // fence's lock after signalling it: tests/sanitizers/tsan.supp).
        if (!adopted_ && !lost() && fn_.vkDeviceWaitIdle) fn_.vkDeviceWaitIdle(device_);
        pipelines_.reset();  // the cached pipelines, before their layouts and the device
        for (const auto& [key, layout] : set_layouts_) fn_.vkDestroyDescriptorSetLayout(device_, layout, nullptr);
        set_layouts_.clear();
        if (pipeline_cache_) fn_.vkDestroyPipelineCache(device_, pipeline_cache_, nullptr);
        if (descriptor_pool_) fn_.vkDestroyDescriptorPool(device_, descriptor_pool_, nullptr);
        // Leaks of objects made on this device are reported here, while the messenger still lives.
        if (!adopted_) fn_.vkDestroyDevice(device_, nullptr);
    }
    device_ = VK_NULL_HANDLE;
    if (adopted_) {  // the caller's instance and device: theirs to destroy
        instance_ = VK_NULL_HANDLE;
        return;
    }
    if (messenger_ && destroy_messenger_) destroy_messenger_(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
    if (instance_ && fn_.vkDestroyInstance) fn_.vkDestroyInstance(instance_, nullptr);
    else if (instance_) reinterpret_cast<PFN_vkDestroyInstance>(vkGetInstanceProcAddr(instance_, "vkDestroyInstance"))(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
}

Context::~Context() { destroy(); }

}  // namespace quatvk::gpu

namespace quatvk {

ValidationCounts validation_counts() {
    return {gpu::g_validation_errors.load(), gpu::g_validation_warnings.load()};
}

std::vector<DeviceInfo> list_devices() { return gpu::enumerate_devices(); }

std::string vulkan_loader_version() {
    gpu::load_vulkan();
    std::uint32_t version = VK_API_VERSION_1_0;
    if (gpu::vkEnumerateInstanceVersion) gpu::vkEnumerateInstanceVersion(&version);
    return gpu::version_text(version);
}

Device::Device(const ContextOptions& options) : context_(std::make_shared<gpu::Context>(options)) {}
Device::Device(std::shared_ptr<gpu::Context> context) : context_(std::move(context)) {
    if (!context_) throw InvalidInput("quatvk::Device: no context");
}
Device Device::adopt(const AdoptInfo& info) { return Device(std::make_shared<gpu::Context>(info)); }
const DeviceInfo& Device::info() const { return context_->info(); }
bool Device::validation_enabled() const { return context_->validation_enabled(); }
bool Device::unified_memory() const { return context_->unified_memory(); }
bool Device::shader_int64() const { return context_->shader_int64(); }
bool Device::adopted() const { return context_->adopted(); }
long Device::use_count() const { return context_.use_count(); }
std::size_t Device::buffer_bytes() const { return context_->buffer_bytes(); }
bool Device::lost() const { return context_->lost(); }

}  // namespace quatvk
