// quatvk::Device: one Vulkan device with its compute queue, shared by every engine that runs on it.
//
//   quatvk::Device device;                         // picks a device (ContextOptions, QUATVK_DEVICE)
//   quatvk::Engine batch(device);                  // both engines on one instance, device, queue
//   quatvk::anim::AnimationEngine crowd(device);
//
// A host renderer hands quatvk its own device instead: Device::adopt in <quatvk/vulkan.hpp>.
//
// Ownership: a Device is a handle with shared ownership. Copies refer to the same device, and
// every engine made on it holds a reference too, so destroying the Device object while an engine
// still lives is allowed and destroys nothing: the device (or, for an adopted one, quatvk's own
// objects on it) goes when the last handle or engine goes. An adopted VkDevice is never destroyed
// by quatvk; the caller destroys it after the last handle and engine are gone.
//
// Threading: engines that share a Device may run on different threads (quatvk serializes its
// submissions to the queue, and each engine has its own command pool); one engine is used by one
// thread at a time.
//
// This header needs GLM only as much as the rest of quatvk: no Vulkan types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace quatvk {

namespace gpu {
class Context;
}
namespace detail {
struct ImplAccess;  // lets quatvk's own code reach an engine's pimpl (src/gpu/impl_access.hpp)
}
struct AdoptInfo;  // quatvk/vulkan_device.hpp (included by quatvk/vulkan.hpp)

struct DeviceInfo {
    std::uint32_t index = 0;        // position in the loader's list (what QUATVK_DEVICE=<n> picks)
    std::string name;               // "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string type;               // "discrete", "integrated", "virtual", "cpu", "other"
    std::string api_version;        // "1.3.230"
    std::string driver;             // driver name and version, e.g. "llvmpipe Mesa 22.3.6"
    std::uint32_t max_workgroup_count[3] = {0, 0, 0};
    std::uint32_t max_workgroup_size[3] = {0, 0, 0};
    std::uint32_t max_workgroup_invocations = 0;
    std::uint64_t max_storage_buffer_range = 0;  // bytes one storage-buffer binding may cover
    std::uint32_t subgroup_size = 0;
    std::uint64_t device_local_bytes = 0;        // size of the largest device-local heap
    bool has_compute_queue = false;
};

struct ContextOptions {
    // Device by index ("1") or by a substring of its name ("llvmpipe"); empty: the environment
    // variable QUATVK_DEVICE, else discrete > integrated > virtual > CPU.
    std::string device;
    // Khronos validation layer with messages on stderr; default: QUATVK_VALIDATION=1.
    std::optional<bool> validation;
    // Device-local buffers with staging copies even where memory is host-visible, so the path a
    // discrete GPU takes can be tested on lavapipe.
    bool force_staging = false;
    // How long a call waits for the device to finish a submission before it throws quatvk::Error
    // (a hung device, or work of the host's ahead of quatvk's on a shared queue). The call's
    // engine stays usable: its next call waits for that work again (Device::lost() says whether
    // the driver gave the device up instead). Positive and finite (else InvalidInput).
    double wait_timeout_seconds = 120.0;
};

// Every device the Vulkan loader reports. Throws quatvk::Error when the loader or a driver is
// missing (the message names the Debian package: libvulkan1, mesa-vulkan-drivers).
std::vector<DeviceInfo> list_devices();

// The Vulkan loader's instance version ("1.3.239"). Throws quatvk::Error when there is no loader.
std::string vulkan_loader_version();

// Validation-layer messages (and Vulkan debug messages of warning level or worse) counted over the
// whole process, by every device quatvk created, including those reported while a device is
// destroyed (objects leaked). Tests read them after destroying their engine and expect no change.
// An adopted device reports to the host application's messenger, not here.
struct ValidationCounts {
    std::uint64_t errors = 0;
    std::uint64_t warnings = 0;
    std::uint64_t total() const { return errors + warnings; }
};
ValidationCounts validation_counts();

class Device {
public:
    // Creates an instance and a device (throws quatvk::Error naming what is missing: loader,
    // driver, compute queue, and the Debian package that brings it).
    explicit Device(const ContextOptions& options = {});
    // Builds a quatvk device on the caller's Vulkan objects (declared in quatvk/vulkan.hpp).
    static Device adopt(const AdoptInfo& info);

    const DeviceInfo& info() const;
    bool validation_enabled() const;  // the layer is on (own devices; false when adopted)
    bool unified_memory() const;      // buffers written in place by the host (no staging)
    bool shader_int64() const;        // 64-bit integer shaders enabled (faster paths on lavapipe)
    bool adopted() const;             // built on the caller's VkDevice
    long use_count() const;           // handles, engines and resident sets sharing this device
    // Bytes of quatvk's buffers on this device now (every engine's and resident set's; staging
    // copies on a discrete GPU not counted): what N frames in flight cost, measured.
    std::size_t buffer_bytes() const;
    // The driver reported VK_ERROR_DEVICE_LOST (a GPU reset, a removed device). Every later call of
    // every engine on it throws quatvk::Error at once; make a new Device (and engines) to go on.
    bool lost() const;

    // The GPU layer behind the handle (quatvk's engines use it; opaque to everyone else).
    const std::shared_ptr<gpu::Context>& context() const { return context_; }
    explicit Device(std::shared_ptr<gpu::Context> context);

private:
    std::shared_ptr<gpu::Context> context_;
};

}  // namespace quatvk
