// Benchmark of the default crowd (1000 instances × 64 joints, 30 keys/s, random times each call):
// the GPU sampler with each hierarchy scheme, with and without the local-transform output, and
// the CPU reference. Medians of the whole call (host clock: validation, upload of the instances,
// one submit, wait), and ratios.
//
//   bench_crowd [instances] [joints] [repetitions] [limbs|random]
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/generator.hpp>

#include "tools/measure.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace quatvk::anim;
using quatvk::tools::cpu_seconds;
using quatvk::tools::median;

namespace {

struct Result {
    double call = 0, device = 0, cpu = 0, fastest = 0;
};

Result run_gpu(AnimationEngine& e, Crowd& crowd, int reps) {
    std::vector<double> call, device;
    double cpu = 0;
    for (int r = 0; r < reps + 5; ++r) {
        randomize_times(crowd, static_cast<std::uint32_t>(r));
        const double c0 = cpu_seconds();
        e.sample(crowd.instances);
        if (r < 5) continue;  // warm-up: first dispatches compile the shaders
        cpu += cpu_seconds() - c0;
        call.push_back(e.last_timing().call_seconds);
        device.push_back(e.last_timing().device_seconds);
    }
    return {median(call), median(device), cpu / reps, *std::min_element(call.begin(), call.end())};
}

}  // namespace

int main(int argc, char** argv) {
    CrowdOptions co;
    if (argc > 1) co.instances = std::strtoul(argv[1], nullptr, 10);
    if (argc > 2) co.character.joints = std::strtoul(argv[2], nullptr, 10);
    const int reps = argc > 3 ? std::atoi(argv[3]) : 200;
    if (argc > 4 && std::string(argv[4]) == "random") co.character.shape = TreeShape::random;
    Crowd crowd = generate_crowd(co);
    const double joints = static_cast<double>(co.instances * co.character.joints);
    std::printf("crowd: %zu instances x %zu joints (depth %d), %g keys/s, %zu clips, %d calls per row (medians)\n",
                co.instances, co.character.joints, crowd.set.skeletons[0].depth(), co.character.keys_per_second,
                co.clips, reps);

    std::vector<double> cpu_times;
    for (int r = 0; r < std::max(5, reps / 10); ++r) {
        randomize_times(crowd, static_cast<std::uint32_t>(r));
        const auto t0 = std::chrono::steady_clock::now();
        const PoseBatch p = sample_cpu(crowd.set, crowd.instances);
        cpu_times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    const double cpu = median(cpu_times);
    std::printf("%-34s %9.3f ms  %8.1f M joints/s\n", "CPU reference (1 thread, GLM)", cpu * 1e3, joints / cpu / 1e6);

    double serial_general = 0;  // for the scheme ratios: the serial scheme on the general path
    const char* only = std::getenv("BENCH_ONLY");  // e.g. "serial": one scheme, model only
    for (int variant = 0; variant < 4; ++variant) {
        // 0, 1: model matrices only, with / without the grid-clip fast path; 2, 3: + local transforms.
        const bool local = variant >= 2, grid = variant % 2 == 0;
        if (only && (local || !grid)) continue;
        AnimationEngineOptions o;
        o.write_local = local;
        o.grid_fast_path = grid;
        AnimationEngine e(o);
        e.upload(crowd.set);
        for (HierarchyScheme s :
             {HierarchyScheme::serial, HierarchyScheme::levels, HierarchyScheme::dispatch_per_level}) {
            if (only && std::string(only) != hierarchy_scheme_name(s)) continue;
            if (grid && s != HierarchyScheme::serial) continue;  // the fast path is serial only
            e.set_scheme(s);
            const Result r = run_gpu(e, crowd, reps);
            const std::string name = "GPU " + std::string(hierarchy_scheme_name(s)) + (grid ? " grid" : " general") +
                                     (local ? " +local" : " model");
            if (!grid && !local && s == HierarchyScheme::serial) serial_general = r.call;
            std::printf("%-34s %9.3f ms  %8.1f M joints/s  (fastest %.3f ms; device %.3f ms; CPU time %.3f ms; "
                        "%.1fx CPU ref",
                        name.c_str(), r.call * 1e3, joints / r.call / 1e6, r.fastest * 1e3, r.device * 1e3,
                        r.cpu * 1e3, cpu / r.call);
            if (!grid && !local && serial_general > 0) std::printf("; %.1fx serial's time", r.call / serial_general);
            std::printf(")\n");
        }
    }

    // The stages (anim_jobs.hpp), one Frame per row, rows interleaved call by call so that every
    // row sees the same machine load: what each stage costs, and the blended path of crowd --blend.
    {
        AnimationEngine e;
        e.upload(crowd.set);
        const std::size_t n = crowd.instances.size();
        std::vector<Instance> two(2 * n);
        LocalPoses local = e.make_local_poses(crowd.instances), layers, blended = e.make_local_poses(crowd.instances);
        ModelPoses model = e.make_model_poses(crowd.instances);
        std::vector<float> half(n, 0.5f);
        auto retime = [&] {
            for (std::size_t i = 0; i < n; ++i) {
                two[i] = two[n + i] = crowd.instances[i];
                two[n + i].clip = (two[n + i].clip + 1) % static_cast<std::uint32_t>(crowd.set.clips.size());
            }
        };
        retime();
        layers = e.make_local_poses(two);
        Frame frame(e);
        const char* names[] = {"stages: sample", "stages: sample, local-to-model", "stages: sample x2, blend",
                               "stages: sample x2, blend, l2m", "fused sample() (same run)"};
        std::vector<double> call[5], device[5];
        for (int r = 0; r < reps + 5; ++r) {
            randomize_times(crowd, static_cast<std::uint32_t>(r));
            retime();
            for (int row = 0; row < 5; ++row) {
                const auto t0 = std::chrono::steady_clock::now();
                double dev = 0;
                if (row == 4) {
                    e.sample(crowd.instances);
                    dev = e.last_timing().device_seconds;
                } else {
                    frame.begin();
                    if (row < 2) frame.add(SampleJob{crowd.instances, &local}).throw_if_failed();
                    if (row == 1) frame.add(LocalToModelJob{&local, {}, &model}).throw_if_failed();
                    if (row >= 2) {
                        frame.add(SampleJob{two, &layers}).throw_if_failed();
                        frame.add(BlendJob{{{&layers, 0, half, {}}, {&layers, n, half, {}}}, {}, &blended}).throw_if_failed();
                    }
                    if (row == 3) frame.add(LocalToModelJob{&blended, {}, &model}).throw_if_failed();
                    frame.run();
                    dev = frame.device_seconds();
                }
                if (r < 5) continue;
                call[row].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                device[row].push_back(dev);
            }
        }
        for (int row = 0; row < 5; ++row)
            std::printf("%-34s %9.3f ms  %8.1f M joints/s  (device %.3f ms)\n", names[row], median(call[row]) * 1e3,
                        joints / median(call[row]) / 1e6, median(device[row]) * 1e3);
    }
    return 0;
}
