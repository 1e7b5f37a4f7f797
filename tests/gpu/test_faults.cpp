// Faults a host process must survive: a submission that outlasts the wait timeout, a lost
// device, a zero-copy map larger than one allocation may be. Each ends in a quatvk::Error with
// a message that names the problem, never a hang, and the engine either works again (the next
// batch is checked against float64) or says it is lost.
#include "gpu/gpu_test_support.hpp"

#include "gpu/compute.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/generator.hpp>

#include <quatvk_test_shaders.hpp>

#include <chrono>
#include <thread>
#include <cstring>

using namespace quatvk;
using namespace quatvk::test;
using Catch::Matchers::Contains;

namespace {

constexpr double kTimeout = 0.25;  // seconds: the engines' wait_timeout_seconds in these tests

// A host compute pass that keeps the device's queue busy until release() (test_spin.comp):
// what a renderer's long job ahead of quatvk's on a shared queue, or a hung shader, looks like
// to quatvk. On lavapipe a queue runs its submissions in order, so quatvk's work waits behind it.
class Spinner {
public:
    explicit Spinner(gpu::Context& ctx)
        : pipeline_(ctx, QUATVK_SHADER(test_spin)),
          flag_(ctx), cmd_(ctx) {
        flag_.resize(256);
        std::memset(flag_.data(), 0, 8);
        cmd_.begin();
        cmd_.dispatch(pipeline_, gpu::Bindings().set(0, flag_.range()), nullptr, 0, 65535, 2);
        cmd_.download(flag_);
        cmd_.submit();
    }
    ~Spinner() {
        release();
        drain();
    }
    void release() { static_cast<volatile std::uint32_t*>(flag_.data())[0] = 1; }
    // Invocations that saw the release (after release() and finish()).
    std::uint32_t released() const { return static_cast<const volatile std::uint32_t*>(flag_.data())[1]; }
    // Waits for the rest of the dispatch to drain after release() (longer than the engines'
    // short timeout, which this context's wait() also uses).
    void finish() {
        drain();
        REQUIRE_FALSE(cmd_.pending());
    }

private:
    void drain() {
        const auto t0 = std::chrono::steady_clock::now();
        while (!cmd_.poll() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    gpu::ComputePipeline pipeline_;
    gpu::Buffer flag_;
    gpu::Commands cmd_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_slerp(Engine& engine, std::uint32_t seed) {
    const std::size_t n = 1000;
    auto a = random_quats(n, seed), b = random_quats(n, seed + 1);
    auto t = random_floats(n, seed + 2, 0.0f, 1.0f);
    std::vector<glm::quat> out(n);
    engine.interpolate(GpuMode::slerp, a, b, t, out);
    std::vector<glm::dquat> f64(n), alt(n);
    reference_interpolate(GpuMode::slerp, a, b, t, f64, alt);
    const auto r = compare(out, f64, alt);
    INFO(r.summary());
    CHECK(r.max_error <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
    CHECK(engine.last_invalid().count == 0);
}

}  // namespace

TEST_CASE("faults: a batch behind work that outlasts the wait timeout throws, and the next batch succeeds",
          "[gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        EngineOptions o;
        o.context.wait_timeout_seconds = kTimeout;
        auto engine = make_engine(o);
        gpu::Context& ctx = *engine->shared_device().context();
        if (!ctx.unified_memory()) {
            WARN("SKIPPED: the spinning shader needs host-coherent device memory to be released (not " +
                 engine->device().name + ")");
            return;
        }
        const std::size_t n = 1000;
        auto a = random_quats(n, 901), b = random_quats(n, 902);
        auto t = random_floats(n, 903, 0.0f, 1.0f);
        std::vector<glm::quat> out(n);
        {
            Spinner spinner(ctx);
            const auto t0 = std::chrono::steady_clock::now();
            CHECK_THROWS_WITH(engine->interpolate(GpuMode::slerp, a, b, t, out),
                              Contains("did not finish a submission within 0.25 s") && Contains("wait_timeout_seconds"));
            const double waited = seconds_since(t0);
            INFO("the call returned after " << waited << " s");
            CHECK(waited >= kTimeout);
            CHECK(waited < 60.0);  // returned: no hang (the spinner itself runs for minutes)
            CHECK_FALSE(engine->pending());
            CHECK_FALSE(engine->device_lost());
            // Still behind the spinner: the next call times out the same way, not a crash.
            CHECK_THROWS_WITH(engine->interpolate(GpuMode::slerp, a, b, t, out), Contains("did not finish"));
            spinner.release();
            spinner.finish();
            INFO(spinner.released() << " invocations saw the release");
            CHECK(spinner.released() > 0);  // the spinner ended by the host's release, not by its bound
        }
        // The work the timed-out calls left on the queue has finished: the engine works again.
        check_slerp(*engine, 910);
        // The zero-copy path too.
        auto m = engine->map_interpolate(n);
        std::copy(a.begin(), a.end(), m.a.begin());
        std::copy(b.begin(), b.end(), m.b.begin());
        std::copy(t.begin(), t.end(), m.t.begin());
        engine->run(quatvk::MappedInterpolateJob{GpuMode::slerp});
        engine->interpolate(GpuMode::slerp, a, b, t, out);
        CHECK(std::memcmp(m.out.data(), out.data(), n * sizeof(glm::quat)) == 0);
    }
    watch.check();
}

TEST_CASE("faults: a crowd sample behind work that outlasts the wait timeout throws, and the next sample succeeds",
          "[gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        ContextOptions co;
        co.wait_timeout_seconds = kTimeout;
        Device device(co);
        gpu::Context& ctx = *device.context();
        if (!ctx.unified_memory()) {
            WARN("SKIPPED: the spinning shader needs host-coherent device memory to be released");
            return;
        }
        anim::CrowdOptions crowd_options;
        crowd_options.instances = 20;
        const anim::Crowd crowd = anim::generate_crowd(crowd_options);
        anim::AnimationEngine crowd_engine(device);
        crowd_engine.upload(crowd.set);
        {
            Spinner spinner(ctx);
            CHECK_THROWS_WITH(crowd_engine.sample(crowd.instances), Contains("did not finish a submission within 0.25 s"));
            CHECK_FALSE(crowd_engine.device_lost());
        }
        anim::PoseBatch gpu;
        crowd_engine.sample(crowd.instances, gpu);
        const anim::PoseBatch cpu = anim::sample_cpu(crowd.set, crowd.instances);
        REQUIRE(gpu.local.size() == cpu.local.size());
        double worst = 0;
        for (std::size_t j = 0; j < cpu.local.size(); ++j)
            worst = std::max(worst, angle_between(glm::dquat(gpu.local[j].rotation), glm::dquat(cpu.local[j].rotation)));
        INFO("worst local rotation " << worst << " rad");
        CHECK(worst <= 1e-6);  // the animation tests' bound (README, Tolerances)
    }
    watch.check();
}

TEST_CASE("faults: a lost device makes every later call of every engine on it throw at once", "[gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        // lavapipe never loses its device; the context is marked lost as Commands marks it when
        // Vulkan returns VK_ERROR_DEVICE_LOST, and what the engines do with that is checked.
        Device device;
        Engine batch(device);
        anim::AnimationEngine crowd_engine(device);
        anim::CrowdOptions crowd_options;
        crowd_options.instances = 4;
        const anim::Crowd crowd = anim::generate_crowd(crowd_options);
        crowd_engine.upload(crowd.set);
        check_slerp(batch, 920);
        CHECK_FALSE(device.lost());
        device.context()->mark_lost();
        CHECK(device.lost());
        CHECK(batch.device_lost());
        CHECK(crowd_engine.device_lost());
        std::vector<glm::quat> a(8, glm::quat(1, 0, 0, 0)), out(8);
        const auto t0 = std::chrono::steady_clock::now();
        CHECK_THROWS_WITH(batch.run(quatvk::ComposeJob{a, a, out}), Contains("was lost") && Contains("make a new quatvk::Device"));
        CHECK_THROWS_WITH(crowd_engine.sample(crowd.instances), Contains("was lost"));
        CHECK(seconds_since(t0) < 10.0);  // at once: no wait on the device
        // A new Device works.
        Engine fresh;
        check_slerp(fresh, 930);
    }
    watch.check();  // and the lost device's objects were all destroyed
}

TEST_CASE("faults: a zero-copy map larger than one allocation may be is refused up front, the engine still works",
          "[gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        auto engine = make_engine();
        const std::uint64_t most = engine->shared_device().context()->max_allocation_bytes();
        // a and b take 16 bytes per element: one element over the largest allocation.
        const std::size_t n = static_cast<std::size_t>(most / 16 + 1);
        INFO("largest allocation " << most << " bytes; mapping " << n << " elements");
        const auto t0 = std::chrono::steady_clock::now();
        CHECK_THROWS_WITH(engine->map_interpolate(n), Contains("is larger than one allocation") &&
                                                          Contains("use smaller batches"));
        CHECK(seconds_since(t0) < 10.0);  // refused before any allocation was tried
        check_slerp(*engine, 940);
        auto m = engine->map_interpolate(64);
        CHECK(m.a.size() == 64);
        std::fill(m.a.begin(), m.a.end(), glm::quat(1, 0, 0, 0));
        std::fill(m.b.begin(), m.b.end(), glm::quat(0, 0, 0, 1));
        std::fill(m.t.begin(), m.t.end(), 0.5f);
        engine->run(quatvk::MappedInterpolateJob{GpuMode::slerp});
        // Halfway from the identity to a half turn about z: a quarter turn about z.
        const double h = std::sqrt(0.5);
        for (const glm::quat& q : m.out)
            CHECK(angle_between(glm::dquat(q), glm::dquat(h, 0, 0, h)) <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
    }
    watch.check();
}

TEST_CASE("faults: a wait timeout that is not positive and finite is refused", "[gpu][faults]") {
    QUATVK_REQUIRE_DEVICE();
    for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
        ContextOptions co;
        co.wait_timeout_seconds = bad;
        CHECK_THROWS_AS(Device(co), InvalidInput);
        CHECK_THROWS_WITH(Device(co), Contains("wait_timeout_seconds must be positive and finite"));
    }
}
