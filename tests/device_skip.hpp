// The one way a test that needs a Vulkan device skips: a visible Catch2 WARN "SKIPPED: …", which
// ctest reports as skipped (SKIP_REGULAR_EXPRESSION in tests/CMakeLists.txt). Used by every part.
#pragma once

#include <quatvk/device.hpp>
#include <quatvk/rotation.hpp>  // quatvk::Error

#include <catch2/catch.hpp>

namespace quatvk::test {

// True when there is no Vulkan device at all (no loader, no driver, or an empty list): the only
// reason a GPU test may skip. Any other failure to create an engine is a test failure.
inline bool no_vulkan_device() {
    try {
        return list_devices().empty();
    } catch (const Error&) {
        return true;
    }
}

}  // namespace quatvk::test

#define QUATVK_REQUIRE_DEVICE()                                                                 \
    do {                                                                                         \
        if (::quatvk::test::no_vulkan_device()) {                                                \
            WARN("SKIPPED: no Vulkan device (install mesa-vulkan-drivers for lavapipe)");       \
            return;                                                                              \
        }                                                                                        \
    } while (0)
