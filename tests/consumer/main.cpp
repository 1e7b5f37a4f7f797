// A program outside quatvk (tests/consumer): slerps a batch on the GPU with quatvk::Engine and
// checks it against the CPU library. Exit 0 within the documented tolerance, 1 over it or on an
// error; with no Vulkan device it prints "skipped: no Vulkan device" and exits 0.
// --corrupt turns one GPU result by 1e-3 rad before the comparison, so the check can be seen to fail.
#include <quatvk/engine.hpp>
#include <quatvk/rotation.hpp>
#include <quatvk/version.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    const bool corrupt = argc > 1 && std::strcmp(argv[1], "--corrupt") == 0;
    try {
        if (quatvk::list_devices().empty()) {
            std::puts("skipped: no Vulkan device");
            return 0;
        }
    } catch (const quatvk::Error& e) {
        std::printf("skipped: no Vulkan device (%s)\n", e.what());
        return 0;
    }
    try {
        // Inputs from a formula, not a random generator: the same on every platform.
        const std::size_t n = 4096;
        std::vector<glm::quat> a(n), b(n), gpu_out(n);
        std::vector<float> t(n);
        for (std::size_t i = 0; i < n; ++i) {
            const float k = static_cast<float>(i);
            a[i] = quatvk::normalized(quatvk::make_quat(std::sin(1.3f * k), std::cos(0.7f * k),
                                                        std::sin(2.1f * k + 1.0f), std::cos(1.1f * k + 2.0f)));
            b[i] = quatvk::normalized(quatvk::make_quat(std::cos(0.9f * k + 0.5f), std::sin(1.7f * k),
                                                        std::cos(2.3f * k), std::sin(0.3f * k + 1.5f)));
            t[i] = static_cast<float>(i % 101) / 100.0f;
        }
        std::string device;
        {
            quatvk::Engine gpu;
            device = gpu.device().name;
            gpu.interpolate(quatvk::GpuMode::slerp, a, b, t, gpu_out);
        }
        if (quatvk::validation_counts().total() != 0) {
            std::printf("FAIL: %llu Vulkan validation messages (see above)\n",
                        static_cast<unsigned long long>(quatvk::validation_counts().total()));
            return 1;
        }
        if (corrupt) {  // a rotation of 1e-3 rad about x
            gpu_out[n / 2] = quatvk::hamilton(gpu_out[n / 2], quatvk::make_quat(std::sin(0.5e-3f), 0.0f, 0.0f, std::cos(0.5e-3f)));
        }
        // Measured in double, so the measurement adds no float rounding of its own.
        double worst = 0;
        std::size_t worst_index = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const glm::quat cpu = quatvk::slerp(a[i], b[i], t[i]);
            const double e = quatvk::angle_between(glm::dquat(gpu_out[i]), glm::dquat(cpu));
            if (!(e <= worst)) {  // NaN counts as worst
                worst = e;
                worst_index = i;
            }
        }
        // engine.hpp: against the CPU library in float, twice the documented tolerance.
        const double tolerance = 2 * quatvk::gpu_tolerance(quatvk::GpuOp::interpolate, quatvk::GpuMode::slerp);
        const bool ok = worst <= tolerance;
        std::printf("%s: quatvk %s on %s: %zu slerps, worst %.3g rad vs the CPU library (index %zu), tolerance %.3g\n",
                    ok ? "ok" : "FAIL", quatvk::version_string, device.c_str(), n, worst, worst_index, tolerance);
        return ok ? 0 : 1;
    } catch (const quatvk::Error& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
