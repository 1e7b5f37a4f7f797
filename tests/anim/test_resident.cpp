// ResidentSet (quatvk/anim_resident.hpp): a set uploaded once, sampled by several engines (frame
// slots) at the same time — each engine's results as sample_cpu's and bit for bit as an engine
// with its own upload, the set's bytes counted once, no pipeline made for an engine added, and
// the misuses refused.
#include "anim/set_access.hpp"
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"
#include "gpu/gpu_test_support.hpp"  // ValidationWatch

#include "gpu/context.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/anim_resident.hpp>
#include <quatvk/generator.hpp>

#include <catch2/catch.hpp>

#include <cstring>

using namespace anim_test;
using quatvk::Device;
using quatvk::check::relative_matrix_error;
using quatvk::test::ValidationWatch;
namespace gpu = quatvk::gpu;
using Catch::Matchers::Contains;

namespace {

Crowd small_crowd(std::uint32_t seed) {
    CrowdOptions co;
    co.instances = 120;
    co.character.joints = 24;
    co.clips = 3;
    co.seed = seed;
    return generate_crowd(co);
}

// gpu::Buffer allocates whole multiples of 256 bytes, at least 256.
std::size_t padded(std::size_t bytes) { return std::max<std::size_t>(256, (bytes + 255) / 256 * 256); }

}  // namespace

TEST_CASE("resident set: three engines over one set uploaded once sample their own instances at the same time",
          "[anim][gpu][resident]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        Crowd crowd = small_crowd(31);
        const GpuAnimationSet built = build(crowd.set);
        Device device;
        gpu::Context& ctx = *device.context();
        const std::size_t before = ctx.pipelines_made();
        const ResidentSet set(device, built);
        const std::size_t with_set = ctx.pipelines_made();
        // The set's bytes: each of its arrays once, in 256-byte allocation units.
        const std::size_t payload = padded(detail::arrays(built).skeletons.size() * sizeof(glm::uvec4)) +
                                    padded(detail::arrays(built).joints.size() * sizeof(GpuJoint)) + padded(detail::arrays(built).binds.size() * sizeof(Mat3x4)) +
                                    padded(detail::arrays(built).levels.size() * 4) + padded(detail::arrays(built).clips.size() * sizeof(glm::uvec4)) +
                                    padded(detail::arrays(built).tracks.size() * sizeof(glm::uvec4)) + padded(detail::arrays(built).times.size() * 4) +
                                    padded(detail::arrays(built).values.size() * sizeof(glm::vec4)) +
                                    padded(detail::arrays(built).grid_joints.size() * sizeof(glm::uvec4)) + padded(detail::arrays(built).packed.size() * 4) +
                                    padded(detail::arrays(built).clip_summaries.size() * sizeof(glm::vec4)) +  // clip ranges (GPU-driven input)
                                    padded(detail::arrays(built).morph.size() * sizeof(glm::uvec4)) +
                                    padded(detail::arrays(built).morph_values.size() * 4);
        CHECK(set.device_bytes() == payload);
        CHECK(set.skeleton_count() == 1);
        CHECK(set.clip_count() == 3);
        CHECK(with_set == before);  // a set makes no pipeline: jobs take theirs from the device's one cache

        AnimationEngine first(set);
        const std::size_t one_engine = ctx.pipelines_made();
        CHECK(one_engine > with_set);  // the sampling pipelines sample() takes, made by use()
        AnimationEngine second(set), third(set);
        CHECK(ctx.pipelines_made() == one_engine);  // an engine added creates no pipeline
        CHECK(first.resident_set().device_bytes() == set.device_bytes());

        // Each frame its own instances (other times), all three results alive at once.
        std::vector<std::vector<Instance>> frames;
        AnimationEngine* engines[] = {&first, &second, &third};
        std::vector<const PoseView*> views;
        for (std::uint32_t k = 0; k < 3; ++k) {
            randomize_times(crowd, 100 + k);
            frames.push_back(crowd.instances);
            frames.back().resize(crowd.instances.size() - 10 * k);  // and another count
            views.push_back(&engines[k]->sample(frames.back()));
        }
        // An engine with its set of its own gives the same bits.
        AnimationEngine own(device);
        own.upload(built);
        for (std::size_t k = 0; k < 3; ++k) {
            INFO("frame " << k);
            const PoseBatch want = sample_cpu(crowd.set, frames[k]);
            CHECK(relative_matrix_error(views[k]->model, want.model) <= pose_bounds.matrix);
            CHECK(relative_matrix_error(views[k]->skinning, want.skinning) <= pose_bounds.matrix);
            const std::vector<Mat3x4> kept(views[k]->model.begin(), views[k]->model.end());
            const PoseView& mine = own.sample(frames[k]);
            REQUIRE(mine.model.size() == kept.size());
            CHECK(std::memcmp(mine.model.data(), kept.data(), kept.size() * sizeof(Mat3x4)) == 0);
        }
        // The stages over the shared set too: a SampleJob's local poses as the fused sampler's.
        LocalPoses locals = second.make_local_poses(frames[1]);
        Frame frame(second);
        frame.begin();
        const JobResult r = frame.add(SampleJob{frames[1], &locals});
        REQUIRE(r.ok);
        frame.run();
        const PoseBatch want = sample_cpu(crowd.set, frames[1]);
        double worst = 0;
        for (std::size_t j = 0; j < want.local.size(); ++j)
            worst = std::max(worst, angle_between(locals.transforms()[j].rotation, want.local[j].rotation));
        CHECK(worst <= 1e-6);
    }
    watch.check();
}

TEST_CASE("resident set: shared ownership, use() between sets, and what is refused", "[anim][gpu][resident][errors]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        const Crowd a = small_crowd(41), b = small_crowd(42);
        Device device;
        AnimationEngine engine(device);
        CHECK_THROWS_WITH(engine.resident_set(), Contains("nothing uploaded"));
        std::vector<Instance> in(a.instances.begin(), a.instances.begin() + 20);
        {
            const ResidentSet set(device, a.set);
            engine.use(set);
        }  // the engine keeps the set alive
        const PoseBatch want_a = sample_cpu(a.set, in);
        CHECK(relative_matrix_error(engine.sample(in).model, want_a.model) <= pose_bounds.matrix);

        // Pose buffers are laid out for the set in use: after use() of another, refused.
        LocalPoses locals = engine.make_local_poses(in);
        const ResidentSet other(device, b.set);
        engine.use(other);
        Frame frame(engine);
        frame.begin();
        const JobResult r = frame.add(SampleJob{in, &locals});
        CHECK_FALSE(r.ok);
        CHECK_THAT(r.message, Contains("was made before the engine's last upload() or use()"));
        const PoseBatch want_b = sample_cpu(b.set, in);
        CHECK(relative_matrix_error(engine.sample(in).model, want_b.model) <= pose_bounds.matrix);

        // A set of another Device is refused, and the set in use stays.
        Device second_device;
        const ResidentSet elsewhere(second_device, a.set);
        CHECK_THROWS_WITH(engine.use(elsewhere), Contains("the resident set was uploaded to another Device"));
        CHECK(relative_matrix_error(engine.sample(in).model, want_b.model) <= pose_bounds.matrix);

        // A set over the buffer limit is refused naming the buffer.
        CHECK_THROWS_WITH(ResidentSet(device, a.set, ResidentSetOptions{.max_set_buffer_bytes = 64}),
                          Contains("animation set too large for the GPU") && Contains("max_set_buffer_bytes"));
    }
    watch.check();
}

TEST_CASE("frames in flight on the host: three Frames over one set, submitted back to back, then waited and checked",
          "[anim][gpu][resident][frame]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        Crowd crowd = small_crowd(51);
        Device device;
        const ResidentSet set(device, crowd.set);
        AnimationEngine engine(set);
        std::vector<std::vector<Instance>> instances;
        std::vector<LocalPoses> local;
        std::vector<ModelPoses> model;
        std::vector<std::unique_ptr<Frame>> frames;
        for (std::uint32_t k = 0; k < 3; ++k) {
            randomize_times(crowd, 300 + k);
            instances.push_back(crowd.instances);
        }
        for (std::uint32_t k = 0; k < 3; ++k) {  // each frame its own pose buffers
            local.push_back(engine.make_local_poses(instances[k]));
            model.push_back(engine.make_model_poses(instances[k]));
            frames.push_back(std::make_unique<Frame>(engine));
        }
        for (std::uint32_t k = 0; k < 3; ++k) {
            Frame& f = *frames[k];
            f.begin();
            REQUIRE(f.add(SampleJob{instances[k], &local[k]}));
            REQUIRE(f.add(LocalToModelJob{&local[k], {}, &model[k]}));
            f.submit();  // no wait between the frames
        }
        for (std::uint32_t k = 0; k < 3; ++k) {
            INFO("frame " << k);
            frames[k]->wait();
            CHECK(frames[k]->ready());
            const PoseBatch want = sample_cpu(crowd.set, instances[k]);
            const auto got = model[k].matrices();
            CHECK(relative_matrix_error({got.data(), got.size()}, want.model) <= pose_bounds.matrix);
        }
        // run() is submit() + wait(); a frame not submitted is ready, and wait() returns at once.
        Frame idle(engine);
        CHECK(idle.ready());
        idle.wait();
        CHECK_THROWS_WITH(idle.submit(), Contains("submit or run without begin()"));
    }
    watch.check();
}

TEST_CASE("PoseJob: the fused sample as a job gives sample()'s bits, with and without skinning", "[anim][gpu][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    ValidationWatch watch;
    {
        CrowdOptions co;
        co.instances = 90;
        co.character.joints = 24;
        co.character.inverse_bind = true;  // skinning differs from model
        co.clips = 3;
        co.seed = 61;
        const Crowd crowd = generate_crowd(co);
        Device device;
        const ResidentSet set(device, crowd.set);
        AnimationEngineOptions eo;
        eo.write_local = false;
        AnimationEngine engine(set, eo);
        const PoseView& fused = engine.sample(crowd.instances);
        const std::vector<Mat3x4> want_model(fused.model.begin(), fused.model.end());
        const std::vector<Mat3x4> want_skin(fused.skinning.begin(), fused.skinning.end());
        ModelPoses model = engine.make_model_poses(crowd.instances), skin = engine.make_model_poses(crowd.instances);
        Frame frame(engine);
        frame.begin();
        REQUIRE(frame.add(PoseJob{crowd.instances, &model, &skin}));
        frame.run();
        CHECK(std::memcmp(model.matrices().data(), want_model.data(), want_model.size() * sizeof(Mat3x4)) == 0);
        CHECK(std::memcmp(skin.matrices().data(), want_skin.data(), want_skin.size() * sizeof(Mat3x4)) == 0);
        // Model matrices only (no skinning buffer: the variant without skinning code).
        ModelPoses model_only = engine.make_model_poses(crowd.instances);
        frame.begin();
        REQUIRE(frame.add(PoseJob{crowd.instances, &model_only, nullptr}));
        frame.run();
        CHECK(std::memcmp(model_only.matrices().data(), want_model.data(), want_model.size() * sizeof(Mat3x4)) == 0);
        // What it refuses, naming it.
        frame.begin();
        CHECK_THAT(frame.add(PoseJob{crowd.instances, nullptr, nullptr}).message, Contains("PoseJob: model is missing"));
        CHECK_THAT(frame.add(PoseJob{crowd.instances, &model, &model}).message, Contains("the same buffer"));
        std::vector<Instance> fewer(crowd.instances.begin(), crowd.instances.begin() + 10);
        ModelPoses small = engine.make_model_poses(fewer);
        CHECK_THAT(frame.add(PoseJob{crowd.instances, &model, &small}).message, Contains("different layouts"));
        CHECK_THAT(frame.add(PoseJob{fewer, &model, nullptr}).message, Contains("10 instances for an output of 90"));
        frame.run();
    }
    watch.check();
}
