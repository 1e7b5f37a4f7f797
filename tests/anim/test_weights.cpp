// Morph weights: built into the set (records, .qvk round trip, refusals), sampled on the GPU by
// sample(), the sample job and the pose job against the CPU reference sample_cpu (which the
// import tests check against the float64 reference_weights.csv), STEP/LINEAR/CUBICSPLINE, slots
// without a track, skeletons without slots; each job's refusals.
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"
#include "gpu/gpu_test_support.hpp"  // ValidationWatch

#include <quatvk/anim_jobs.hpp>
#include <quatvk/vulkan.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

// GPU vs sample_cpu, per weight: the same float formulas in another order (the shader's lerp and
// Hermite against std::upper_bound and the CPU's), within a few roundings of weights of O(1).
constexpr double kWeightTol = 1e-6;

WeightTrack weight_track(int joint, std::uint32_t k, Interpolation interp, std::vector<float> times, std::mt19937& rng) {
    std::uniform_real_distribution<float> w(-0.5f, 1.5f);
    WeightTrack t;
    t.joint = joint;
    t.targets = k;
    t.interpolation = interp;
    t.times = std::move(times);
    const std::size_t per_key = (interp == Interpolation::cubic_spline ? 3 : 1) * k;
    for (std::size_t i = 0; i < t.times.size() * per_key; ++i) t.values.push_back(w(rng));
    return t;
}

// Skeleton 0: 4 joints, slots on joints 1 (K = 2) and 3 (K = 3); skeleton 1: no slots; skeleton 2:
// one slot on joint 1 (K = 2). Clips: 0 drives joint 1 LINEAR and joint 3 CUBICSPLINE; 1 drives
// joint 3 STEP (joint 1 keeps its defaults); 2 has no weight tracks.
AnimationSet morph_set(std::mt19937& rng) {
    AnimationSet set;
    Skeleton a = chain_skeleton(4);
    a.morph_slots = {{1, {0.25f, 0.5f}}, {3, {1.0f, -1.0f, 0.125f}}};
    Skeleton c = chain_skeleton(2);
    c.morph_slots = {{1, {0.75f, 0.0f}}};
    set.skeletons = {a, chain_skeleton(3), c};
    const std::vector<float> irregular = {0.0f, 0.1f, 0.35f, 0.4f, 1.0f, 1.7f, 2.0f};
    std::vector<Track> rot = {make_track(0, TrackPath::rotation, Interpolation::linear, {0.0f, 2.0f},
                                         {0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f})};
    set.clips.push_back(Clip::build("both", rot, 4,
                                    {weight_track(1, 2, Interpolation::linear, irregular, rng),
                                     weight_track(3, 3, Interpolation::cubic_spline, {0.0f, 0.5f, 1.5f, 2.0f}, rng)}));
    set.clips.push_back(Clip::build("step", rot, 4, {weight_track(3, 3, Interpolation::step, {0.2f, 0.9f, 1.6f}, rng)}));
    set.clips.push_back(Clip::build("none", rot, 4));
    return set;
}

std::vector<Instance> instances_of(const AnimationSet& set, std::size_t n, std::mt19937& rng) {
    std::uniform_int_distribution<std::uint32_t> skeleton(0, std::uint32_t(set.skeletons.size()) - 1);
    std::uniform_int_distribution<std::uint32_t> clip(0, std::uint32_t(set.clips.size()) - 1);
    std::uniform_real_distribution<float> time(-0.5f, 2.5f);
    std::vector<Instance> in;
    for (std::size_t i = 0; i < n; ++i)
        in.push_back({skeleton(rng), clip(rng), time(rng), i % 3 == 0 ? WrapMode::loop : WrapMode::clamp});
    in.push_back({0, 0, 1.0f, WrapMode::clamp});   // exactly on a key
    in.push_back({0, 1, 0.2f, WrapMode::clamp});   // STEP at its first key
    return in;
}

double max_weight_error(std::span<const float> gpu, std::span<const float> cpu) {
    REQUIRE(gpu.size() == cpu.size());
    double worst = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i) worst = std::max(worst, std::abs(double(gpu[i]) - double(cpu[i])));
    return worst;
}

}  // namespace

TEST_CASE("weights: the built set holds the morph records, round-trips through .qvk, and refuses a K mismatch",
          "[anim][build][weights]") {
    std::mt19937 rng(5);
    const AnimationSet set = morph_set(rng);
    const GpuAnimationSet built = build(set);
    CHECK(built.skeletons()[0].weights == 5);
    CHECK(built.skeletons()[1].weights == 0);
    CHECK(built.skeletons()[2].weights == 2);
    const auto& A = quatvk::anim::detail::arrays(built);
    REQUIRE(A.morph.size() == 3 + 3 + 3 + 3);  // skeleton and clip records, 3 slots, 3 weight tracks
    CHECK(A.morph[0] == glm::uvec4(6, 2, 5, 0));
    CHECK(A.morph[6] == glm::uvec4(1, 2, A.morph[6].z, 0));  // slot: joint 1, K = 2, first weight 0
    CHECK(A.morph[7].w == 2);                                 // the next slot after it
    const auto file = std::filesystem::temp_directory_path() / "quatvk_weights_test.qvk";
    save(built, file);
    CHECK(load(file) == built);
    std::filesystem::remove(file);

    AnimationSet bad = set;
    bad.skeletons[2].morph_slots[0].defaults = {0.0f, 0.0f, 0.0f};  // joint 1 has K = 2 in clip 0
    try {
        build(bad);
        FAIL("a K mismatch was built");
    } catch (const quatvk::InvalidInput& e) {
        CHECK_THAT(e.what(), Contains("clip 'both': weight track 0 (joint 1) has 2 weights a key, skeleton 2's morph slot of the joint 3"));
    }
    CHECK_THROWS_WITH(sample_cpu(bad, std::vector<Instance>{{2, 0, 0.5f}}), Contains("weight track of joint 1 has 2 weights a key"));
    // A slot on a joint the skeleton lacks is refused by Skeleton::validate (build validates).
    bad = set;
    bad.skeletons[1].morph_slots = {{7, {1.0f}}};
    CHECK_THROWS_WITH(build(bad), Contains("morph slot 0 (joint 7): joint out of range"));
}

TEST_CASE("weights: sample() on the GPU matches sample_cpu (LINEAR, STEP, CUBICSPLINE, defaults, seed 5)", "[anim][gpu][weights]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    std::mt19937 rng(5);
    const AnimationSet set = morph_set(rng);
    const std::vector<Instance> in = instances_of(set, 300, rng);
    AnimationEngine e;
    e.upload(set);
    PoseBatch gpu;
    e.sample(in, gpu);
    const PoseBatch cpu = sample_cpu(set, in);
    CHECK(gpu.first_weight == cpu.first_weight);
    const double worst = max_weight_error(gpu.weights, cpu.weights);
    WARN("GPU weights vs sample_cpu: max |dw| " << worst << " over " << cpu.weights.size() << " weights");
    CHECK(worst <= kWeightTol);
    // The view as sample() leaves it.
    const PoseView& view = e.sample(in);
    CHECK(view.weights.size() == cpu.weights.size());
    CHECK(std::equal(view.first_weight.begin(), view.first_weight.end(), cpu.first_weight.begin()));
    watch.check();
}

TEST_CASE("weights: the sample and pose jobs write a MorphWeights output, the same bits as sample()", "[anim][gpu][weights][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    std::mt19937 rng(9);
    const AnimationSet set = morph_set(rng);
    const std::vector<Instance> in = instances_of(set, 40, rng);
    AnimationEngine e;
    e.upload(set);
    PoseBatch fused;
    e.sample(in, fused);
    MorphWeights w = e.make_morph_weights(in), w2 = e.make_morph_weights(in);
    // Until written: the defaults (instance 0's skeleton's slots, in order).
    const std::vector<float> defaults0 = in[0].skeleton == 0   ? std::vector<float>{0.25f, 0.5f, 1.0f, -1.0f, 0.125f}
                                         : in[0].skeleton == 2 ? std::vector<float>{0.75f, 0.0f}
                                                               : std::vector<float>{};
    CHECK(std::equal(defaults0.begin(), defaults0.end(), w.values().begin() + w.first_weight()[0]));
    LocalPoses local = e.make_local_poses(in);
    ModelPoses model = e.make_model_poses(in);
    Frame frame(e);
    frame.begin();
    REQUIRE(frame.add(SampleJob{in, &local, nullptr, &w}));
    REQUIRE(frame.add(PoseJob{in, &model, nullptr, nullptr, &w2}));
    frame.run();
    CHECK(std::equal(w.values().begin(), w.values().end(), fused.weights.begin(), fused.weights.end()));
    CHECK(std::equal(w2.values().begin(), w2.values().end(), fused.weights.begin(), fused.weights.end()));
    // offset_of: the first weight of a joint's slot.
    for (std::size_t i = 0; i < in.size(); ++i)
        if (in[i].skeleton == 0) {
            CHECK(w.offset_of(i, 3) == w.first_weight()[i] + 2);
            CHECK_THROWS_WITH(w.offset_of(i, 2), Contains("joint 2 has no morph slot in skeleton 0"));
            break;
        }
    CHECK(quatvk::vulkan::buffer(w).range == w.size() * sizeof(float));
    watch.check();
}

TEST_CASE("weights: the jobs refuse a weights output of another layout, and with GPU-driven input", "[anim][gpu][weights][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    std::mt19937 rng(3);
    const AnimationSet set = morph_set(rng);
    const std::vector<Instance> in = instances_of(set, 8, rng);
    AnimationEngine e;
    e.upload(set);
    LocalPoses local = e.make_local_poses(in);
    ModelPoses model = e.make_model_poses(in);
    std::vector<Instance> other = in;
    other.pop_back();
    MorphWeights shorter = e.make_morph_weights(other), empty;
    CHECK_THAT(SampleJob({in, &local, nullptr, &shorter}).validate().message, Contains("weights have another layout"));
    CHECK_THAT(PoseJob({in, &model, nullptr, nullptr, &empty}).validate().message, Contains("PoseJob: weights is missing"));
    ModelPoses slots = e.make_model_slots(4);
    quatvk::vulkan::GpuInstances gi{{VK_NULL_HANDLE, 0, 64}, {VK_NULL_HANDLE, 0, 4}, 4};  // refused before the buffers
    MorphWeights four = e.make_morph_weights(std::vector<Instance>(4, Instance{0, 0, 0.0f}));
    CHECK_THAT(PoseJob({{}, &slots, nullptr, &gi, &four}).validate().message, Contains("weights with gpu_instances"));
    CHECK_THROWS_WITH(e.make_morph_weights(std::vector<Instance>{{9, 0, 0.0f}}), Contains("skeleton 9 out of range"));
}
