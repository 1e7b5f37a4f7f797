// Soak test (not in CI: minutes): 10,000 submit/wait cycles on one engine, then 1,000 engine
// create/destroy cycles on one Device, then 100 Device create/destroy cycles, in one process;
// the resident set size (RSS) at the start, after warm-up and at the end of each phase, and
// the validation layer's message count (run with QUATVK_VALIDATION=1 to count them).
//
//   build/soak [submits=10000] [engines=1000] [devices=100]
//
// Growth is what an application embedding quatvk would see over hours of frames: the target is
// none after warm-up.
#include <quatvk/anim_engine.hpp>
#include <quatvk/device.hpp>
#include <quatvk/engine.hpp>
#include <quatvk/generator.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <unistd.h>

using namespace quatvk;

namespace {

// Resident set size in KiB (/proc/self/statm: pages).
long rss_kib() {
    std::ifstream f("/proc/self/statm");
    long size = 0, resident = 0;
    f >> size >> resident;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

void report(const char* what, long before, long after, double seconds) {
    std::printf("%-52s RSS %8ld -> %8ld KiB (%+ld KiB), %.1f s\n", what, before, after, after - before, seconds);
    std::fflush(stdout);
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    const long submits = argc > 1 ? std::atol(argv[1]) : 10000;
    const long engines = argc > 2 ? std::atol(argv[2]) : 1000;
    const long devices = argc > 3 ? std::atol(argv[3]) : 100;
    const long start = rss_kib();
    std::printf("RSS at start: %ld KiB\n", start);
    const ValidationCounts v0 = validation_counts();
    {
        Device device;
        const std::size_t n = 1000;
        std::vector<glm::quat> a(n, glm::quat(1, 0, 0, 0)), b(n, glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f))),
            out(n);
        std::vector<float> t(n, 0.25f);
        anim::CrowdOptions co;
        co.instances = 100;
        anim::Crowd crowd = anim::generate_crowd(co);
        {
            Engine e(device);
            anim::AnimationEngine ae(device);
            ae.upload(crowd.set);
            for (int i = 0; i < 100; ++i) {  // warm-up
                e.interpolate(GpuMode::slerp, a, b, t, out);
                ae.sample(crowd.instances);
            }
            const long warm = rss_kib();
            auto t0 = std::chrono::steady_clock::now();
            for (long i = 0; i < submits; ++i) {
                e.interpolate(GpuMode::slerp, a, b, t, out);
                if (i % 4 == 0) {
                    anim::randomize_times(crowd, static_cast<std::uint32_t>(i));
                    ae.sample(crowd.instances);
                }
            }
            report("submit/wait cycles (batch; a crowd every 4th)", warm, rss_kib(), since(t0));
        }
        const long before = rss_kib();
        auto t0 = std::chrono::steady_clock::now();
        for (long i = 0; i < engines; ++i) {
            Engine e(device);
            e.interpolate(GpuMode::slerp, a, b, t, out);
        }
        report("engine create + one batch + destroy cycles", before, rss_kib(), since(t0));
    }
    const long before = rss_kib();
    auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < devices; ++i) {
        ContextOptions o;
        Device d(o);
        Engine e(d);
    }
    report("device create + engine + destroy cycles", before, rss_kib(), since(t0));
    const ValidationCounts v1 = validation_counts();
    std::printf("RSS at end: %ld KiB (%+ld from start); validation messages: %llu errors, %llu warnings\n", rss_kib(),
                rss_kib() - start, static_cast<unsigned long long>(v1.errors - v0.errors),
                static_cast<unsigned long long>(v1.warnings - v0.warnings));
    return 0;
}
