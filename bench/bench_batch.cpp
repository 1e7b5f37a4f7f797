// Developer A/B experiments on the batch engine's slerp (lavapipe here): engine options side by
// side (texel or storage-buffer reads, 32/64-bit accesses, the input check), chunk sizes, buffer
// sets in flight, buffer layouts and elements per invocation, each against scalar glm::slerp on
// one thread. The numbers users read — every mode and operation, the CPU peers, the machine's
// bandwidth, JSON and charts — come from `quatvk bench` (src/bench). Medians of several runs.
//
//   build/bench_batch [N=4000000] [runs=5] [checks]   (checks: only the input check's A/Bs)
//
// Every GPU figure is a steady-state call (buffers allocated and shaders compiled by a warm-up).
// "call" = the whole blocking Engine call, copies in and out included; "dispatch" = device
// timestamps around the dispatches. Ratios are against scalar glm::slerp, one thread. "A/B" rows
// alternate their two variants run by run, so both see the same machine load (machines here are
// shared: compare rows of one run only, and note `uptime`).
#include <quatvk/engine.hpp>

#include "gpu/compute.hpp"
#include "tools/measure.hpp"

#include <quatvk_bench_shaders.hpp>  // bench/shaders/*.comp

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace quatvk;
using quatvk::tools::median;

namespace {

double seconds(const std::function<void()>& fn) {
    auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Row {
    std::string name;
    double call_s = 0, dispatch_s = 0;
};

double g_baseline_s = 0;
std::size_t g_n = 0;

void print_header() {
    std::printf("%-44s %10s %10s %8s %12s %10s\n", "what", "call ms", "M elem/s", "x glm", "dispatch ms", "M elem/s");
}
void print(const Row& r) {
    double rate = g_n / r.call_s / 1e6;
    std::printf("%-44s %10.2f %10.1f %8.2f", r.name.c_str(), r.call_s * 1e3, rate, g_baseline_s / r.call_s);
    if (r.dispatch_s > 0)
        std::printf(" %12.2f %10.1f", r.dispatch_s * 1e3, g_n / r.dispatch_s / 1e6);
    std::printf("\n");
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 4000000;
    const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
    // "checks": only the input check's A/Bs, for every operation that has it.
    const bool only_checks = argc > 3 && std::strcmp(argv[3], "checks") == 0;
    g_n = n;
    std::mt19937 rng(1);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::quat> a(n), b(n), out(n);
    std::vector<float> t(n);
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
        b[i] = glm::normalize(glm::quat(g(rng), g(rng), g(rng), g(rng)));
        t[i] = u(rng);
    }
    std::printf("N = %zu, %d runs each, medians\n", n, runs);

    // --- CPU baselines, one thread.
    std::vector<double> times;
    for (int r = 0; r < runs; ++r)
        times.push_back(seconds([&] {
            for (std::size_t i = 0; i < n; ++i) out[i] = glm::slerp(a[i], b[i], t[i]);
        }));
    g_baseline_s = median(times);
    print_header();
    print({"scalar glm::slerp, 1 thread (baseline)", g_baseline_s, 0});
    // The device's name; the rows per mode, the zero-copy path, the CPU peers and the accuracy
    // are `quatvk bench`'s (src/bench), not repeated here.
    auto engine_row = [&](Engine& e, const std::string& name, const std::function<void()>& call) {
        call();  // warm-up: shader compile, buffer allocation and first touch
        std::vector<double> c, d;
        for (int r = 0; r < runs; ++r) {
            call();
            c.push_back(e.last_timing().call_seconds);
            d.push_back(e.last_timing().dispatch_seconds);
        }
        print({name, median(c), median(d)});
    };
    std::printf("device: %s\n", Engine().device().name.c_str());
    // --- Chunk size (elements per buffer set), 2 in flight.
    for (std::size_t chunk : {std::size_t(1) << 16, std::size_t(1) << 18, std::size_t(1) << 20,
                              std::size_t(1) << 21, std::size_t(1) << 22}) {
        EngineOptions o;
        o.max_elements_per_chunk = chunk;
        Engine e(o);
        engine_row(e, "engine slerp, chunk 2^" + std::to_string(__builtin_ctzll(chunk)),
                   [&] { e.interpolate(GpuMode::slerp, a, b, t, out); });
    }
    // Two engines that differ in one option, called alternately on the same load (A, B, A, B...):
    // a core's speed drifts within seconds, so only interleaved medians can be compared.
    // `op` runs one batch on the engine it is given (default: slerp of a, b, t).
    std::vector<glm::vec3> p3(n), out3(n);
    for (std::size_t i = 0; i < n; ++i) p3[i] = glm::vec3(t[i], 1.0f - t[i], 0.5f);
    std::vector<Mat3x4> outm(n);
    using Op = std::function<void(Engine&)>;
    const Op slerp_op = [&](Engine& e) { e.interpolate(GpuMode::slerp, a, b, t, out); };
    auto ab_rows = [&](const EngineOptions& opt_a, const std::string& name_a, const EngineOptions& opt_b,
                       const std::string& name_b, const Op& op) {
        Engine ea(opt_a), eb(opt_b);
        op(ea);  // warm-up both
        op(eb);
        std::vector<double> ac, ad, bc, bd;
        for (int r = 0; r < runs; ++r) {
            op(ea);
            ac.push_back(ea.last_timing().call_seconds);
            ad.push_back(ea.last_timing().dispatch_seconds);
            op(eb);
            bc.push_back(eb.last_timing().call_seconds);
            bd.push_back(eb.last_timing().dispatch_seconds);
        }
        print({name_a, median(ac), median(ad)});
        print({name_b, median(bc), median(bd)});
        std::printf("%-44s %10.3f %10s %8s %12.3f\n", "  ratio B/A", median(bc) / median(ac), "", "",
                    median(bd) / median(ad));
    };
    EngineOptions unchecked, checked;  // the invalid-input check (counted in the same dispatch): its cost
    checked.check_inputs = true;
    if (only_checks) {
        ab_rows(unchecked, "A/B: slerp, no input check (default)", checked, "A/B: slerp, input check", slerp_op);
        ab_rows(unchecked, "A/B: compose, no input check (default)", checked, "A/B: compose, input check",
                [&](Engine& e) { e.run(quatvk::ComposeJob{a, b, out}); });
        ab_rows(unchecked, "A/B: rotate, no input check (default)", checked, "A/B: rotate, input check",
                [&](Engine& e) { e.run(quatvk::RotateJob{a, p3, out3}); });
        ab_rows(unchecked, "A/B: to-matrix, no input check (default)", checked, "A/B: to-matrix, input check",
                [&](Engine& e) { e.run(quatvk::ToMatrixJob{a, p3, outm}); });
        return 0;
    }
    {
        EngineOptions storage;  // inputs through storage buffers vs uniform texel buffers
        storage.texel_reads = false;
        ab_rows(storage, "A/B: engine slerp, storage-buffer reads", EngineOptions{},
                "A/B: engine slerp, texel-buffer reads (default)", slerp_op);
        EngineOptions narrow;  // 32-bit vs 64-bit buffer accesses in the interpolate shader
        narrow.int64_access = false;
        ab_rows(narrow, "A/B: engine slerp, 32-bit buffer accesses", EngineOptions{},
                "A/B: engine slerp, 64-bit buffer accesses", slerp_op);
        ab_rows(unchecked, "A/B: engine slerp, no input check (default)", checked, "A/B: engine slerp, input check",
                slerp_op);
    }
    for (std::size_t sets : {1, 3}) {  // buffer sets in flight (default 2): copy/GPU overlap
        EngineOptions o;
        o.chunks_in_flight = sets;
        Engine e(o);
        engine_row(e, "engine slerp, chunk 2^19, " + std::to_string(sets) + " set(s) in flight",
                   [&] { e.interpolate(GpuMode::slerp, a, b, t, out); });
    }

    // --- Layouts and elements per invocation, dispatch only (internal layer, buffers prefilled).
    // The interleaved layout (48 bytes per element) must fit one 128 MiB binding: up to 2.79M.
    {
        const std::size_t n_all = n;
        const std::size_t n = std::min<std::size_t>(n_all, (std::size_t(1) << 27) / 48);
        std::printf("layouts at N = %zu (one binding of at most 128 MiB)\n", n);
        gpu::Context ctx;
        std::vector<gpu::Buffer> buf;
        const std::size_t sizes[8] = {16, 16, 4, 16, 16, 16, 16, 48};
        for (std::size_t s : sizes) {
            buf.emplace_back(ctx);
            buf.back().resize(n * s);
        }
        std::memcpy(buf[0].data(), a.data(), n * 16);
        std::memcpy(buf[1].data(), b.data(), n * 16);
        std::memcpy(buf[2].data(), t.data(), n * 4);
        auto* ap = buf[4].as<float>();
        auto* bp = buf[5].as<float>();
        struct Pair {
            float a[4], b[4], t, pad[3];
        };
        auto* il = buf[7].as<Pair>();
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) {
                ap[c * n + i] = a[i][c];
                bp[c * n + i] = b[i][c];
                il[i].a[c] = a[i][c];
                il[i].b[c] = b[i][c];
                il[i].t = t[i];
            }
        std::memset(buf[3].data(), 0, n * 16);
        std::memset(buf[6].data(), 0, n * 16);
        gpu::Commands cmd(ctx);
        const char* names[3] = {"vec4 per quaternion", "float array per component", "interleaved {a,b,t}"};
        for (std::uint32_t layout = 0; layout < 3; ++layout)
            for (std::uint32_t per : {1u, 2u, 4u}) {
                gpu::ComputePipeline& pipe =
                    ctx.pipeline(QUATVK_SHADER(bench_layouts), gpu::Specialization{}.set(0, layout).set(1, per));
                struct {
                    std::uint32_t base, count, flags, unused;
                    float p[4];
                } push{0, static_cast<std::uint32_t>(n), 0, 0, {0, 0, 0, 0}};
                const std::size_t lanes = (n + per - 1) / per;
                std::vector<double> d;
                for (int r = 0; r <= runs; ++r) {
                    cmd.begin();
                    const std::size_t bytes[8] = {n * 16, n * 16, n * 4, n * 16, n * 16, n * 16, n * 16, n * 48};
                    gpu::Bindings bindings;  // bench_layouts.comp's bindings 0..7, each layout's buffers
                    for (std::uint32_t i = 0; i < 8; ++i) bindings.set(i, buf[i].range(0, bytes[i]));
                    cmd.dispatch(pipe, bindings,
                                 &push, sizeof push, gpu::group_count(lanes, 64));
                    cmd.download(buf[layout == 1 ? 6 : 3]);
                    cmd.run();
                    if (r > 0) d.push_back(cmd.device_seconds());  // run 0 compiles the shader
                }
                double s = median(d);
                std::printf("%-44s %10s %10s %8.2f %12.2f %10.1f\n",
                            ("dispatch slerp, " + std::string(names[layout]) + ", " + std::to_string(per) + "/inv").c_str(),
                            "-", "-", (n / s) / (n_all / g_baseline_s), s * 1e3, n / s / 1e6);
            }
    }
    return 0;
}
