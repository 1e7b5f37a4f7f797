// What the machine and the engine cost before any case: memory bandwidth (the physical limit of
// this work), cold starts, and what a warm call allocates.
#include "bench/alloc_count.hpp"
#include "bench/cases.hpp"
#include "bench/cpu_peers.hpp"
#include "gpu/context.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/anim_resident.hpp>
#include <quatvk/generator.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace quatvk::bench {

Stats stats(std::vector<double> seconds) {
    Stats s;
    if (seconds.empty()) return s;
    std::sort(seconds.begin(), seconds.end());
    s.median = seconds[seconds.size() / 2];
    s.min = seconds.front();
    s.max = seconds.back();
    s.runs = static_cast<int>(seconds.size());
    return s;
}

int runs_for(std::size_t n, int base) {
    // ≈ 4e6 elements per row in all, between `base` and 201 runs.
    const std::size_t want = std::size_t(4000000) / std::max<std::size_t>(n, 1);
    return static_cast<int>(std::clamp<std::size_t>(want, std::size_t(base), 201));
}

void measure_memory(Machine& machine, bool quick) {
    // A copy of 256 MiB (quick: 128 MiB): far beyond the caches. Bytes read + written counted,
    // as STREAM's copy does and as the cases' bytes per element are.
    const std::size_t bytes = (quick ? std::size_t(128) : std::size_t(256)) << 20;
    std::vector<char> src(bytes, 1), dst(bytes, 0);
    const int threads = cpu_threads();
    parallel_copy(dst.data(), src.data(), bytes, threads);  // touch both (first-touch page faults)
    std::vector<double> all, one;
    for (int r = 0; r < (quick ? 5 : 9); ++r) {
        all.push_back(time_seconds([&] { parallel_copy(dst.data(), src.data(), bytes, threads); }));
        one.push_back(time_seconds([&] { parallel_copy(dst.data(), src.data(), bytes, 1); }));
    }
    machine.copy_all_threads = stats(all);
    machine.copy_one_thread = stats(one);
    machine.copy_bytes = 2.0 * double(bytes);
    machine.threads = threads;
}

void check_warm_calls(Report& report) {
    if (!allocations_counted()) return;  // a sanitizer build: the runtime owns operator new
    // The same call 100 times after warm-up; the process's operator new calls over all of them. The
    // Vulkan driver allocates with malloc, which this does not count: what is checked is quatvk.
    // On a device of its own without the validation layer, which allocates with operator new.
    ContextOptions no_validation;
    no_validation.validation = false;
    const Device device(no_validation);
    Engine engine(device);
    const std::size_t n = 1000;
    std::vector<glm::quat> a(n, glm::quat(1, 0, 0, 0)), b(n, glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f))), out(n);
    std::vector<float> t(n, 0.25f);
    auto count = [&](const std::string& what, auto&& call) {
        for (int i = 0; i < 3; ++i) call();
        const long long before = allocation_count();
        const int calls = 100;
        for (int i = 0; i < calls; ++i) call();
        const long long allocations = allocation_count() - before;  // before copying `what` below
        report.warm_calls.push_back({what, allocations, calls});
    };
    count("Engine::interpolate, N = 1000", [&] { engine.interpolate(GpuMode::slerp, a, b, t, out); });
    count("Engine::compose, N = 1000", [&] { engine.run(quatvk::ComposeJob{a, b, out}); });
    anim::CrowdOptions co;
    co.instances = 100;
    anim::Crowd crowd = anim::generate_crowd(co);
    anim::AnimationEngine anim_engine(device);
    anim_engine.upload(crowd.set);
    count("AnimationEngine::sample, 100 × 64 joints", [&] { anim_engine.sample(crowd.instances); });
    // A reused frame over a resident set: its pose buffers made once, the jobs recorded again.
    const anim::ResidentSet set(device, crowd.set);
    anim::AnimationEngine slot(set);
    anim::LocalPoses local = slot.make_local_poses(crowd.instances);
    anim::ModelPoses model = slot.make_model_poses(crowd.instances);
    anim::Frame frame(slot);
    count("Frame (SampleJob + LocalToModelJob) reused, 100 × 64 joints", [&] {
        frame.begin();
        frame.add(anim::SampleJob{crowd.instances, &local}).throw_if_failed();
        frame.add(anim::LocalToModelJob{&local, {}, &model}).throw_if_failed();
        frame.run();
    });
}

void measure_cold_start(Report& report) {
    // A new engine (instance, device, pipelines) and its first slerp of 1000 elements: what the
    // first frame of an application pays. Mesa reads its cache variables when a device is made.
    const std::size_t n = 1000;
    std::vector<glm::quat> a(n, glm::quat(1, 0, 0, 0)), b(n, glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f))), out(n);
    std::vector<float> t(n, 0.25f);
    auto first_call = [&] {
        return time_seconds([&] {
            Engine e;
            e.interpolate(GpuMode::slerp, a, b, t, out);
        });
    };
    const char* saved_dir = std::getenv("MESA_SHADER_CACHE_DIR");
    const char* saved_disable = std::getenv("MESA_SHADER_CACHE_DISABLE");
    const std::string keep_dir = saved_dir ? saved_dir : "", keep_disable = saved_disable ? saved_disable : "";
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path(ec) / ("quatvk-bench-cache-" + std::to_string(std::random_device{}()));
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    report.cold_starts.push_back({"shader cache disabled", first_call()});
    unsetenv("MESA_SHADER_CACHE_DISABLE");
    setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 1);
    report.cold_starts.push_back({"shader cache empty", first_call()});
    report.cold_starts.push_back({"shader cache warm", first_call()});
    std::filesystem::remove_all(dir, ec);
    if (saved_dir) setenv("MESA_SHADER_CACHE_DIR", keep_dir.c_str(), 1);
    else unsetenv("MESA_SHADER_CACHE_DIR");
    if (saved_disable) setenv("MESA_SHADER_CACHE_DISABLE", keep_disable.c_str(), 1);
}

void measure_frames_in_flight(const Device& device, bool quick, FramesInFlight& out) {
    // The workload of issue 17: 1000 instances of 64 joints over 60 clips of 10 s at 30 keys/s
    // (a 57.9 MiB set); --quick: 6 clips.
    anim::CrowdOptions co;
    co.instances = 1000;
    co.character.joints = 64;
    co.character.duration = 10.0f;
    co.clips = quick ? 6 : 60;
    const anim::Crowd crowd = anim::generate_crowd(co);
    out.instances = co.instances;
    out.clips = co.clips;
    const std::size_t before = device.buffer_bytes();
    const anim::ResidentSet set(device, crowd.set);
    out.set_bytes = device.buffer_bytes() - before;
    // Frames in flight as a renderer keeps them: one engine over the set, a Frame and its pose
    // buffer (the model matrices a renderer reads: the generated skeleton has no inverse binds,
    // so skinning matrices would be the same) per frame slot.
    anim::AnimationEngine engine(set);
    struct Slot {
        anim::Frame frame;
        anim::ModelPoses model;
    };
    auto pose = [&](Slot& s) {
        s.frame.begin();
        s.frame.add(anim::PoseJob{crowd.instances, &s.model}).throw_if_failed();
        s.frame.run();
    };
    Slot first{anim::Frame(engine), engine.make_model_poses(crowd.instances)};
    pose(first);
    out.one_frame_bytes = device.buffer_bytes() - before;
    const std::size_t pipelines = device.context()->pipelines_made();
    Slot second{anim::Frame(engine), engine.make_model_poses(crowd.instances)};
    Slot third{anim::Frame(engine), engine.make_model_poses(crowd.instances)};
    pose(second);
    pose(third);
    out.three_frame_bytes = device.buffer_bytes() - before;
    out.pipelines_added = device.context()->pipelines_made() - pipelines;
}

}  // namespace quatvk::bench
