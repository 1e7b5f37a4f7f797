// What the examples share to check their results: the animation tolerance and its metric, and
// the skip without a Vulkan device. Not part of what a program using quatvk needs.
#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/device.hpp>
#include <quatvk/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>

namespace example {

// quatvk/anim_engine.hpp: GPU model matrices are within 1e-5 of sample_cpu's, element by element,
// relative to the matrix's largest element (at least 1).
constexpr double kMatrixTolerance = 1e-5;

// The largest such difference over two arrays of matrices (NaN counts as the worst).
inline double matrix_error(std::span<const quatvk::Mat3x4> got, std::span<const quatvk::Mat3x4> want) {
    if (got.size() != want.size()) return INFINITY;
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
        double scale = 1, diff = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                scale = std::max(scale, std::abs(double(want[i].rows[r][c])));
                const double d = std::abs(double(got[i].rows[r][c]) - double(want[i].rows[r][c]));
                diff = std::isnan(d) ? INFINITY : std::max(diff, d);
            }
        worst = std::max(worst, diff / scale);
    }
    return worst;
}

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
