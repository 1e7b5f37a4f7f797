// quatvk::Device: one instance, device and queue shared by a batch Engine and an AnimationEngine,
// and its ownership rule (shared: the device lives while any handle or engine does).
#include "gpu/gpu_test_support.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/generator.hpp>

#include <limits>
#include <optional>
#include <thread>

using namespace quatvk;
using namespace quatvk::test;

namespace {

// A generated crowd: one skeleton of `joints`, fixed seed (instances, clips, times).
anim::Crowd small_crowd(std::size_t instances, std::size_t joints, std::uint32_t seed) {
    anim::CrowdOptions co;
    co.instances = instances;
    co.character.joints = joints;
    co.seed = seed;
    return anim::generate_crowd(co);
}

// The pose matrices' error (quatvk::check::relative_matrix_error, within check::pose_bounds.matrix).
// No Catch2 macro and no exception inside: worker threads call it (Catch2's assertions are not
// thread-safe); a size mismatch is infinitely wrong.
double matrix_error(std::span<const anim::Mat3x4> got, std::span<const anim::Mat3x4> want) {
    if (got.size() != want.size()) return std::numeric_limits<double>::infinity();
    return check::relative_matrix_error(got, want);
}

// Slerps on the GPU and returns the worst angle (rad) from the float64 CPU library.
double slerp_error(Engine& engine, std::uint32_t seed) {
    const std::size_t n = 3000;
    const auto a = random_quats(n, seed), b = random_quats(n, seed + 1);
    const auto t = random_floats(n, seed + 2, 0.0f, 1.0f);
    std::vector<glm::quat> out(n);
    engine.interpolate(GpuMode::slerp, a, b, t, out);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, angle_between(glm::dquat(out[i]),
                                              quatvk::slerp(glm::dquat(a[i]), glm::dquat(b[i]), double(t[i]))));
    return worst;
}

}  // namespace

TEST_CASE("device: one Device serves an Engine and an AnimationEngine at once", "[gpu][device]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    const anim::Crowd crowd = small_crowd(30, 20, 11);
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    {
        std::optional<Device> device(std::in_place);
        CHECK(device->use_count() == 1);
        CHECK_FALSE(device->adopted());
        Engine batch(*device);
        anim::AnimationEngine crowd_engine(*device);
        CHECK(device->use_count() == 3);  // the handle and both engines
        // The same instance, device and queue behind both.
        CHECK(batch.shared_device().context() == device->context());
        CHECK(crowd_engine.shared_device().context() == device->context());
        CHECK(batch.device().name == device->info().name);
        crowd_engine.upload(crowd.set);
        // Interleaved use of both engines.
        CHECK(slerp_error(batch, 100) <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
        CHECK(matrix_error(crowd_engine.sample(crowd.instances).model, want.model) <= check::pose_bounds.matrix);
        CHECK(slerp_error(batch, 200) <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));

        // Shared ownership: dropping the Device object while engines live destroys nothing.
        device.reset();
        CHECK(batch.shared_device().use_count() == 4);  // both engines, the uploaded ResidentSet, the temporary handle
        CHECK(matrix_error(crowd_engine.sample(crowd.instances).model, want.model) <= check::pose_bounds.matrix);
        CHECK(slerp_error(batch, 300) <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
    }  // the last engine takes the device with it: leaks would be reported now
    watch.check();
}

TEST_CASE("device: engines made without a Device still make their own", "[gpu][device]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        Engine a, b;
        CHECK(a.shared_device().context() != b.shared_device().context());
        CHECK(a.shared_device().use_count() == 2);  // the engine and the temporary handle
        CHECK(slerp_error(a, 400) <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
    }
    watch.check();
}

TEST_CASE("device: engines sharing a Device run on two threads at once", "[gpu][device][threads]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;  // the layer's thread checks report concurrent use of a command pool or queue
    const anim::Crowd crowd = small_crowd(40, 16, 13);
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    {
        Device device;
        Engine batch(device);
        anim::AnimationEngine crowd_engine(device);
        crowd_engine.upload(crowd.set);
        double worst_slerp = 0, worst_matrix = 0;
        std::thread other([&] {
            for (int k = 0; k < 20; ++k) worst_slerp = std::max(worst_slerp, slerp_error(batch, 500 + k));
        });
        for (int k = 0; k < 20; ++k)
            worst_matrix = std::max(worst_matrix, matrix_error(crowd_engine.sample(crowd.instances).model, want.model));
        other.join();
        CHECK(worst_slerp <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
        CHECK(worst_matrix <= check::pose_bounds.matrix);
    }
    watch.check();
}

TEST_CASE("device: four engines on one Device, four threads, a thousand batches, every result checked",
          "[gpu][device][threads]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        Device device;
        constexpr int kThreads = 4, kBatches = 250;  // 1000 batches in all
        std::vector<double> worst(kThreads, 0.0);
        std::vector<int> done(kThreads, 0);
        std::vector<std::thread> threads;
        for (int k = 0; k < kThreads; ++k)
            threads.emplace_back([&, k] {
                Engine engine(device);  // each engine is used by one thread, as engine.hpp says
                const std::size_t n = 512;
                for (int b = 0; b < kBatches; ++b) {
                    const std::uint32_t seed = 10000u + 1000u * std::uint32_t(k) + std::uint32_t(b);
                    const auto qa = random_quats(n, seed), qb = random_quats(n, seed + 500);
                    const auto t = random_floats(n, seed + 900, 0.0f, 1.0f);
                    std::vector<glm::quat> out(n);
                    engine.interpolate(GpuMode::slerp, qa, qb, t, out);
                    for (std::size_t i = 0; i < n; i += 7)
                        worst[std::size_t(k)] = std::max(
                            worst[std::size_t(k)],
                            angle_between(glm::dquat(out[i]), quatvk::slerp(glm::dquat(qa[i]), glm::dquat(qb[i]), double(t[i]))));
                    ++done[std::size_t(k)];
                }
            });
        for (std::thread& t : threads) t.join();
        for (int k = 0; k < kThreads; ++k) {
            CHECK(done[std::size_t(k)] == kBatches);
            CHECK(worst[std::size_t(k)] <= gpu_tolerance(GpuOp::interpolate, GpuMode::slerp));
        }
    }
    watch.check();
}

TEST_CASE("device: three engines over one ResidentSet sample it on three threads at once, every result checked",
          "[gpu][device][threads]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    const anim::Crowd crowd = small_crowd(60, 16, 17);
    const anim::PoseBatch want = anim::sample_cpu(crowd.set, crowd.instances);
    {
        Device device;
        const anim::ResidentSet set(device, crowd.set);  // uploaded once, its pipelines shared
        constexpr int kThreads = 3, kFrames = 15;
        std::vector<double> worst(kThreads, 0.0);
        std::vector<std::thread> threads;
        for (int k = 0; k < kThreads; ++k)
            threads.emplace_back([&, k] {
                anim::AnimationEngine frame_slot(set);  // each engine is one thread's, the set everyone's
                for (int f = 0; f < kFrames; ++f)
                    worst[std::size_t(k)] = std::max(worst[std::size_t(k)],
                                                     matrix_error(frame_slot.sample(crowd.instances).model, want.model));
            });
        for (std::thread& t : threads) t.join();
        for (int k = 0; k < kThreads; ++k) CHECK(worst[std::size_t(k)] <= check::pose_bounds.matrix);
    }
    watch.check();
}
