// A set over one binding (issue 17): 200 clips × 64 joints × 10 s at 30 keys/s, about 193 MiB
// built, over lavapipe's 128 MiB maxStorageBufferRange. Builds it, uploads it as a ResidentSet
// (split by clips into pages), samples 1000 instances over all its clips, checks the model
// matrices against sample_cpu and times sample(). Usage: bench_big_set [clips] [--compress]
// (default 200 clips; --compress: compact keys, CompressOptions' defaults, checked against the
// CPU reference of what the set holds, anim::decode, and measured against the float clips in the
// virtual-vertex metric).
#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/anim_resident.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
using namespace quatvk::anim;
int main(int argc, char** argv) {
    CrowdOptions co;
    co.instances = 1000;
    co.character.joints = 64;
    co.character.duration = 10.0f;
    bool compress = false;
    co.clips = 200;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--compress") == 0) compress = true;
        else co.clips = static_cast<std::size_t>(std::atol(argv[i]));
    }
    if (co.clips == 0 || argc > 3) {
        std::fprintf(stderr, "usage: bench_big_set [clips ≥ 1] [--compress] (default 200)\n");
        return 2;
    }
    const Crowd crowd = generate_crowd(co);
    const auto t0 = std::chrono::steady_clock::now();
    BuildOptions options;
    options.compress.enabled = compress;
    const GpuAnimationSet built = build(crowd.set, options);
    const AnimationSet reference = compress ? decode(built) : crowd.set;
    quatvk::Device device;
    const std::size_t before = device.buffer_bytes();
    const ResidentSet set(device, built);
    const double upload = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("device %s, maxStorageBufferRange %zu\n", device.info().name.c_str(), std::size_t(device.info().max_storage_buffer_range));
    std::printf("built set %.1f MiB (keys %.1f MiB), resident %.1f MiB in %zu pages, build+upload %.2f s\n",
                built.bytes() / 1048576.0, built.key_bytes() / 1048576.0, (device.buffer_bytes() - before) / 1048576.0,
                set.pages(), upload);
    AnimationEngine engine(set);
    PoseBatch gpu;
    engine.sample(crowd.instances, gpu);
    const PoseBatch cpu = sample_cpu(reference, crowd.instances);
    if (compress) {
        const quatvk::VirtualVertexReport e = quatvk::VirtualVertexMetric(crowd.set.skeletons[0].parents, options.compress.shell)
                                                  .compare(sample_cpu(crowd.set, crowd.instances).local, cpu.local);
        std::printf("compact keys vs the float clips (these 1000 instances): virtual-vertex error max %.3g m, p99 %.3g m (bound %.3g)\n",
                    e.max_error, e.p99_error, options.compress.error);
    }
    double worst = 0;
    for (std::size_t j = 0; j < cpu.model.size(); ++j) worst = std::max(worst, quatvk::check::matrix_difference(gpu.model[j], cpu.model[j]));
    std::printf("1000 instances over all %zu clips: model matrices vs sample_cpu, max abs diff %.2e\n", co.clips, worst);
    double best = 1e9;
    for (int k = 0; k < 20; ++k) {
        engine.sample(crowd.instances);
        best = std::min(best, engine.last_timing().call_seconds);
    }
    std::printf("sample() call, fastest of 20: %.3f ms, %zu dispatches\n", best * 1e3, engine.last_timing().dispatches);
}
