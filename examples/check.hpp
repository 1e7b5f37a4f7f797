// What the examples share to check their results: the skip without a Vulkan device and the
// validation check. Not part of what a program using quatvk needs. The pose metric and its
// bound are quatvk's own (quatvk/compare.hpp: check::relative_matrix_error, check::pose_bounds).
#pragma once

#include <quatvk/device.hpp>
#include <quatvk/rotation.hpp>

#include <cstdio>

namespace example {

// Prints "skipped: no Vulkan device (...)" and returns true where quatvk finds no device
// (no loader, no driver), as tests/consumer does: ctest then lists the example as skipped.
inline bool no_vulkan_device() {
    try {
        if (!quatvk::list_devices().empty()) return false;
        std::puts("skipped: no Vulkan device (the loader lists none)");
    } catch (const quatvk::Error& e) {
        std::printf("skipped: no Vulkan device (%s)\n", e.what());
    }
    return true;
}

// After every quatvk engine of the program is gone: the validation layer's messages on quatvk's
// own devices (QUATVK_VALIDATION=1), which must be none.
inline bool validation_clean() {
    const quatvk::ValidationCounts counts = quatvk::validation_counts();
    if (counts.total() == 0) return true;
    std::printf("FAIL: %llu Vulkan validation messages (see stderr)\n", static_cast<unsigned long long>(counts.total()));
    return false;
}

}  // namespace example
