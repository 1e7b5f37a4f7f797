// Example: a batch of rotations on the GPU with quatvk::Engine — a slerp run to the end, then a
// composition submitted while the CPU is free — checked against the CPU library.
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device.
#include "check.hpp"

#include <quatvk/engine.hpp>
#include <quatvk/rotation.hpp>

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <span>
#include <vector>

// [readme]
// Slerps a[i] → b[i] at t[i] on the GPU, then turns every result by `turn` while the CPU is free.
void on_gpu(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<const float> t,
            const glm::quat& turn, std::span<glm::quat> slerped, std::span<glm::quat> turned) {
    quatvk::Engine gpu;  // picks a device, builds every pipeline (once)
    gpu.run(quatvk::InterpolateJob{.mode = quatvk::GpuMode::slerp, .a = a, .b = b, .t = t, .out = slerped});
    // A constant operand is one value for every element: turned[i] = turn ⊗ slerped[i].
    gpu.submit(quatvk::ComposeJob{.left = turn, .right = slerped, .out = turned});  // returns at once
    // ... other work here; slerped and turned stay untouched until wait() ...
    gpu.wait();  // turned is written
}
// [/readme]

int main() {
    if (example::no_vulkan_device()) return 0;
    try {
        // Inputs from a formula, not a random generator: the same on every platform.
        const std::size_t n = 10000;
        std::vector<glm::quat> a(n), b(n), slerped(n), turned(n);
        std::vector<float> t(n);
        for (std::size_t i = 0; i < n; ++i) {
            const float k = static_cast<float>(i);
            a[i] = quatvk::normalized(quatvk::make_quat(std::sin(1.3f * k), std::cos(0.7f * k),
                                                        std::sin(2.1f * k + 1.0f), std::cos(1.1f * k + 2.0f)));
            b[i] = quatvk::normalized(quatvk::make_quat(std::cos(0.9f * k + 0.5f), std::sin(1.7f * k),
                                                        std::cos(2.3f * k), std::sin(0.3f * k + 1.5f)));
            t[i] = static_cast<float>(i % 101) / 100.0f;
        }
        const glm::quat turn = glm::angleAxis(glm::half_pi<float>(), glm::vec3(0, 0, 1));
        on_gpu(a, b, t, turn, slerped, turned);
        if (!example::validation_clean()) return 1;

        // Each operation against the CPU library on the same inputs, measured in double;
        // engine.hpp: against the CPU library in float, twice the documented tolerance.
        double slerp_worst = 0, compose_worst = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double e1 = quatvk::angle_between(glm::dquat(slerped[i]), glm::dquat(quatvk::slerp(a[i], b[i], t[i])));
            const double e2 = quatvk::angle_between(glm::dquat(turned[i]), glm::dquat(quatvk::hamilton(turn, slerped[i])));
            slerp_worst = std::isnan(e1) ? INFINITY : std::max(slerp_worst, e1);
            compose_worst = std::isnan(e2) ? INFINITY : std::max(compose_worst, e2);
        }
        const double slerp_bound = 2 * quatvk::gpu_tolerance(quatvk::GpuOp::interpolate, quatvk::GpuMode::slerp);
        const double compose_bound = 2 * quatvk::gpu_tolerance(quatvk::GpuOp::compose);
        const bool ok = slerp_worst <= slerp_bound && compose_worst <= compose_bound;
        std::printf("%s: %zu slerps and compositions on the GPU vs the CPU library: worst %.3g rad (bound %.3g) "
                    "and %.3g rad (bound %.3g)\n",
                    ok ? "ok" : "FAIL", n, slerp_worst, slerp_bound, compose_worst, compose_bound);
        return ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
