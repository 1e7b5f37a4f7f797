#include "bench/alloc_count.hpp"
#include "bench/bench.hpp"
#include "bench/cases.hpp"

#include "gpu/compute.hpp"

#include <quatvk_bench_shaders.hpp>  // bench/shaders/bench_empty.comp

#include <quatvk/anim_engine.hpp>
#include <quatvk/device.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/version.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>

namespace quatvk::bench {
namespace {

std::string cpu_model() {
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(colon + 2);
        }
    return "unknown CPU";
}

// The fixed cost of one call: interpolate of one element, and a crowd call of one instance (the
// default character: sample + hierarchy, model matrices), submit + wait, many times; beside them
// (interleaved) the driver's floors: an empty command buffer submitted and waited for, and one
// empty workgroup dispatched (on lavapipe a dispatch also wakes the compute worker threads).
void measure_submit(Engine& engine, const Device& device, const Options& options, Report& report) {
    glm::quat a(1, 0, 0, 0), b = glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f)), out;
    float t = 0.5f;
    const int calls = options.quick ? 300 : 1000;
    gpu::Commands empty(*device.context()), empty_dispatch(*device.context());
    gpu::Buffer unused(*device.context());
    unused.resize(16);
    const gpu::ComputePipeline& nothing = device.context()->pipeline(QUATVK_SHADER(bench_empty), {});
    anim::CrowdOptions co;
    co.instances = 1;
    co.character.joints = options.crowd_joints;
    anim::Crowd one = anim::generate_crowd(co);
    anim::AnimationEngineOptions eo;
    eo.write_local = false;  // as the crowd rows: model matrices only
    anim::AnimationEngine crowd(device, eo);
    crowd.upload(one.set);
    std::vector<double> call, dispatch, floor, crowd_call, crowd_dispatch, dispatch_floor;
    for (int k = 0; k < calls + 10; ++k) {
        engine.interpolate(GpuMode::slerp, {&a, 1}, {&b, 1}, std::span<const float>(&t, 1), {&out, 1});
        const double f = time_seconds([&] {
            empty.begin();
            empty.run();
        });
        anim::randomize_times(one, static_cast<std::uint32_t>(k));
        crowd.sample(one.instances);
        const double d = time_seconds([&] {
            empty_dispatch.begin();
            empty_dispatch.dispatch(nothing, gpu::Bindings().set(0, unused.range()), nullptr, 0, 1, 1, 1);
            empty_dispatch.run();
        });
        if (k < 10) continue;
        dispatch_floor.push_back(d);
        call.push_back(engine.last_timing().call_seconds);
        dispatch.push_back(engine.last_timing().dispatch_seconds);
        floor.push_back(f);
        crowd_call.push_back(crowd.last_timing().call_seconds);
        crowd_dispatch.push_back(crowd.last_timing().device_seconds);
    }
    Result r;
    r.family = "submit";
    r.device = "gpu";
    r.n = 1;
    r.threads = 0;
    r.call = stats(call);
    r.dispatch = stats(dispatch);
    r.bytes_per_item = 52;
    r.note = "interpolate of one element: the fixed cost of a call";
    report.results.push_back(r);
    r.device = "gpu empty submit";
    r.call = stats(floor);
    r.dispatch = {};
    r.bytes_per_item = 0;
    r.note = "an empty command buffer submitted and waited for: the driver's floor";
    report.results.push_back(r);
    r.device = "gpu empty dispatch";
    r.call = stats(dispatch_floor);
    r.note = "one empty workgroup dispatched, submitted and waited for: a compute call's floor";
    report.results.push_back(r);
    r.device = "gpu crowd, 1 instance";
    r.call = stats(crowd_call);
    r.dispatch = stats(crowd_dispatch);
    r.bytes_per_item = 48.0 * double(co.character.joints);
    r.note = "AnimationEngine::sample of one " + std::to_string(co.character.joints) +
             "-joint instance: the fixed cost of a crowd call";
    report.results.push_back(r);
}

// The crowd's speed over scalar glm::slerp's (1 thread) in this run, and the goal issue 19 sets:
// 1.25 × what ozz-animation's forward playback reached over glm::slerp on this kind of processor
// (3.0 on a 2-core AMD EPYC, 1.95–2.43 on a 2-core Intel Xeon: measured there side by side).
double crowd_goal_over_glm(const std::string& cpu) {
    return 1.25 * (cpu.find("AMD") != std::string::npos ? 3.0 : 2.19);
}

}  // namespace

Report run(const Options& options) {
    const auto t0 = std::chrono::steady_clock::now();
    Report report;
    report.quick = options.quick;
    report.machine.cpu = cpu_model();
    report.machine.quatvk_version = version_string;
    Device device;  // throws quatvk::Error naming what is missing (loader, driver, device)
    report.machine.device = device.info().name;
    report.machine.driver = device.info().driver;
    Engine engine(device);
    if (options.progress) options.progress("memory bandwidth");
    measure_memory(report.machine, options.quick);
    measure_submit(engine, device, options, report);
    run_batch(engine, options, report);
    run_crowd(device, options, report);
    run_skin(device, options, report);
    if (options.progress) options.progress("frames in flight");
    measure_frames_in_flight(device, options.quick, report.frames_in_flight);
    if (options.progress) options.progress("warm calls, cold starts");
    check_warm_calls(report);
    report.allocations_counted = allocations_counted();
    measure_cold_start(report);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
}

std::vector<Target> targets(const Report& report) {
    std::vector<Target> out;
    // At N = 4e6 as the issue states them, else at the largest batch measured.
    std::size_t n = 0;
    for (const Result& r : report.results)
        if (r.family == "interpolate/slerp" && n != 4000000 && (r.n == 4000000 || r.n > n)) n = r.n;
    const Result* gpu = report.find("interpolate/slerp", "gpu", n);
    const Result* zero = report.find("interpolate/slerp", "gpu zero-copy", n);
    const Result* glm = report.find("interpolate/slerp", "cpu glm::slerp", n);
    const Result* vec = report.find("interpolate/slerp", "cpu vectorized", n);
    const Result* copy = report.find("interpolate/slerp", "gpu copy shader", n);
    const std::string at = " (N = " + std::to_string(n) + ")";
    if (gpu && glm) {
        const double v = glm->call.median / gpu->call.median;
        out.push_back({"slerp whole call / scalar glm::slerp, 1 thread" + at, v, ">= 10", v >= 10});
    }
    if (zero && glm) {
        const double v = glm->call.median / zero->call.median;
        out.push_back({"slerp zero-copy whole call / scalar glm::slerp" + at, v, ">= 10", v >= 10});
    }
    if (gpu && copy && gpu->dispatch.runs && copy->dispatch.runs) {
        const double v = gpu->dispatch.median / copy->dispatch.median;
        out.push_back({"slerp dispatch time / copy shader's" + at, v, "<= 1.5", v <= 1.5});
    }
    if (gpu && vec) {
        const double v = vec->call.median / gpu->call.median;
        out.push_back({"slerp whole call / vectorized CPU loop, all threads" + at, v, ">= 0.25 (aim)", v >= 0.25});
    }
    if (gpu && !std::isnan(gpu->error))
        out.push_back({"slerp error against float64, rad" + at, gpu->error, "<= 5e-7", gpu->error <= 5e-7});
    for (const Result& r : report.results)
        if (r.family == "submit" && r.device == "gpu")
            out.push_back({"fixed cost of one call (N = 1), s", r.call.median, "< 1e-4", r.call.median < 1e-4});
    const Result* floor = report.find("submit", "gpu empty submit", 1);
    if (const Result* one = report.find("submit", "gpu crowd, 1 instance", 1); one && floor) {
        const double v = one->call.median / floor->call.median;
        out.push_back({"crowd call of 1 instance / empty submit + wait", v, "<= 1.3", v <= 1.3});
        if (const Result* d = report.find("submit", "gpu empty dispatch", 1))
            out.push_back({"crowd call of 1 instance / one empty dispatch + submit + wait (the bound)",
                           one->call.median / d->call.median, "(measured)", true});
    }
    for (const Result& r : report.results)
        if (r.family == "crowd/sample+hierarchy" && r.device == "gpu" && glm) {
            const double v = (double(r.n) / r.call.median) / (double(glm->n) / glm->call.median);
            const double goal = crowd_goal_over_glm(report.machine.cpu);
            char g[64];
            std::snprintf(g, sizeof g, ">= %.2f (1.25 x ozz forward, this CPU kind)", goal);
            out.push_back({"crowd joints/s / scalar glm::slerp/s, 1 thread, " + report.machine.cpu, v, g, v >= goal});
        }
    for (const WarmCallCheck& w : report.warm_calls)
        out.push_back({"allocations in " + std::to_string(w.calls) + " warm calls, " + w.what, double(w.allocations),
                       "0", w.allocations == 0});
    const FramesInFlight& f = report.frames_in_flight;
    if (f.one_frame_bytes && f.clips == 60) {  // issue 17's workload (not --quick's 6 clips)
        out.push_back({"device bytes of 3 frames in flight / 1 frame, one resident set of 60 clips", f.ratio(), "<= 1.3",
                       f.ratio() <= 1.3});
    }
    if (f.one_frame_bytes)
        out.push_back({"pipelines made by the 2nd and 3rd frame", double(f.pipelines_added), "0", f.pipelines_added == 0});
    return out;
}

}  // namespace quatvk::bench
