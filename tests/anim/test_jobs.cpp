// The animation stages (quatvk/anim_jobs.hpp) on the GPU: the staged chain reproduces sample()
// bit for bit; blending against hand-computed cases and against blend_cpu; roots; each job's
// validate() refuses bad input with a message, one case at a time; no validation-layer message.
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"
#include "gpu/gpu_test_support.hpp"  // ValidationWatch

#include <quatvk/anim_jobs.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

// pose_bounds: the stated local bounds (quatvk::check, through anim_test_util.hpp); BlendJob is held
// to them too.

const float h = std::sqrt(0.5f);

// Two joints (root 0, child 1 at (0, 1, 0)); the rest rotation of joint 1 is 30° about y.
Skeleton two_joints() {
    Skeleton s;
    s.parents = {-1, 0};
    s.rest_pose.resize(2);
    s.rest_pose[1].translation = glm::vec3(0, 1, 0);
    s.rest_pose[1].rotation = glm::angleAxis(0.5235987755982988f, glm::vec3(0, 1, 0));
    return s;
}

// A clip holding one pose: rotation q, translation t, scale s on both joints.
Clip still_clip(const std::string& name, glm::quat q, glm::vec3 t, glm::vec3 s) {
    std::vector<Track> tracks;
    for (int j = 0; j < 2; ++j) {
        tracks.push_back(make_track(j, TrackPath::rotation, Interpolation::linear, {0.0f}, {q.x, q.y, q.z, q.w}));
        tracks.push_back(make_track(j, TrackPath::translation, Interpolation::linear, {0.0f}, {t.x, t.y, t.z}));
        tracks.push_back(make_track(j, TrackPath::scale, Interpolation::linear, {0.0f}, {s.x, s.y, s.z}));
    }
    return Clip::build(name, std::move(tracks), 2);
}

AnimationSet hand_set() {
    AnimationSet set;
    set.skeletons.push_back(two_joints());
    set.clips.push_back(still_clip("identity", glm::quat(1, 0, 0, 0), glm::vec3(0), glm::vec3(1)));
    set.clips.push_back(still_clip("z90", quat_xyzw(0, 0, h, h), glm::vec3(2, 0, 0), glm::vec3(3)));
    set.clips.push_back(still_clip("x90", quat_xyzw(h, 0, 0, h), glm::vec3(0, 0, 1), glm::vec3(2)));
    return set;
}

// Samples `clips` (one instance each, skeleton 0, time 0) into one LocalPoses.
LocalPoses sample_layers(AnimationEngine& e, Frame& frame, const std::vector<std::uint32_t>& clips) {
    std::vector<Instance> in;
    for (std::uint32_t c : clips) in.push_back({0, c, 0.0f, WrapMode::clamp});
    LocalPoses poses = e.make_local_poses(in);
    REQUIRE(frame.add(SampleJob{in, &poses}));
    return poses;
}

void check_transform(const Transform& got, glm::quat rotation, glm::vec3 translation, glm::vec3 scale) {
    INFO("rotation " << got.rotation.x << " " << got.rotation.y << " " << got.rotation.z << " " << got.rotation.w);
    CHECK(angle_between(got.rotation, rotation) <= pose_bounds.angle);
    CHECK(glm::distance(got.translation, translation) <= pose_bounds.translation);
    CHECK(glm::distance(got.scale, scale) <= pose_bounds.translation);
}

// A job that validate() refuses with a message containing `text`.
template <class Job> void expect_refused(const Job& job, const std::string& text) {
    const JobResult r = job.validate();
    INFO("message: " << r.message);
    CHECK_FALSE(r);
    CHECK_THAT(r.message, Contains(text));
}

}  // namespace

TEST_CASE("jobs: sample → local-to-model → skin in one frame reproduces sample() bit for bit", "[anim][gpu][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    CrowdOptions co;
    co.instances = 120;
    co.character.inverse_bind = true;
    co.seed = 41;  // fixed seed: clips, times, wrap modes
    Crowd crowd = generate_crowd(co);
    // Float and quantized keys (the sample stage runs the sampling shaders of sample()).
    // Compact keys too: the stages decode them with the same shader code as sample().
    const BuildOptions quantized{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    BuildOptions compact;
    compact.compress.enabled = true;
    for (const bool grid : {true, false})
    for (const BuildOptions& keys : {BuildOptions{}, quantized, compact}) {
        AnimationEngineOptions o;
        o.grid_fast_path = grid;
        AnimationEngine e(o);
        e.upload(build(crowd.set, keys));
        PoseBatch fused;
        e.sample(crowd.instances, fused);
        LocalPoses local = e.make_local_poses(crowd.instances);
        ModelPoses model = e.make_model_poses(crowd.instances), skin = e.make_model_poses(crowd.instances);
        Frame frame(e);
        for (int round = 0; round < 2; ++round) {  // the frame and its buffers are reused
            frame.begin();
            REQUIRE(frame.add(SampleJob{crowd.instances, &local}));
            REQUIRE(frame.add(LocalToModelJob{&local, {}, &model}));
            REQUIRE(frame.add(SkinJob{&model, &skin}));
            frame.run();
            INFO((grid ? "grid" : "general") << " path, round " << round << (keys == quantized ? ", quantized keys" : "")
                                             << (keys == compact ? ", compact keys" : ""));
            PoseBatch staged;
            staged.first_joint.assign(local.first_joint().begin(), local.first_joint().end());
            staged.local.assign(local.transforms().begin(), local.transforms().end());
            staged.model.assign(model.matrices().begin(), model.matrices().end());
            staged.skinning.assign(skin.matrices().begin(), skin.matrices().end());
            check_bitwise_equal(staged, fused);
        }
    }
    watch.check();
}

TEST_CASE("jobs: blending two layers 0.5/0.5, a mask, the rest-pose fallback, additive layers (hand-computed)",
          "[anim][gpu][jobs][blend]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    const AnimationSet set = hand_set();
    AnimationEngine e;
    e.upload(set);
    const std::vector<Instance> one = {{0, 0, 0.0f, WrapMode::clamp}};
    Frame frame(e);
    frame.begin();
    // Layers: 0 identity / (0,0,0) / 1, 1 z90 / (2,0,0) / 3, 2 x90 / (0,0,1) / 2.
    LocalPoses layers = sample_layers(e, frame, {0, 1, 2});
    LocalPoses half = e.make_local_poses(one), masked = e.make_local_poses(one), rest = e.make_local_poses(one),
               added = e.make_local_poses(one), added_half = e.make_local_poses(one);
    const std::vector<float> w05 = {0.5f}, w1 = {1.0f}, w0 = {0.0f};
    const std::vector<float> joint1_only = {0.0f, 1.0f};  // the mask: joint 0 stays on layer 0
    REQUIRE(frame.add(BlendJob{{{&layers, 0, w05, {}}, {&layers, 1, w05, {}}}, {}, &half}));
    REQUIRE(frame.add(BlendJob{{{&layers, 0, w1, {}}, {&layers, 1, w1, joint1_only}}, {}, &masked}));
    REQUIRE(frame.add(BlendJob{{{&layers, 0, w0, {}}, {&layers, 1, w0, {}}}, {}, &rest}));
    REQUIRE(frame.add(BlendJob{{{&layers, 2, w1, {}}}, {{&layers, 1, w1, {}}}, &added}));
    REQUIRE(frame.add(BlendJob{{{&layers, 2, w1, {}}}, {{&layers, 1, w05, {}}}, &added_half}));
    frame.run();

    const glm::quat z45 = quat_xyzw(0, 0, std::sin(0.39269908f), std::cos(0.39269908f));
    // 0.5/0.5: nlerp of identity and 90° about z at ½ is 45° about z; means of translation, scale.
    for (int j = 0; j < 2; ++j) check_transform(half.transforms()[j], z45, glm::vec3(1, 0, 0), glm::vec3(2));
    // Mask: joint 0 on layer 0 alone; joint 1 half and half.
    check_transform(masked.transforms()[0], glm::quat(1, 0, 0, 0), glm::vec3(0), glm::vec3(1));
    check_transform(masked.transforms()[1], z45, glm::vec3(1, 0, 0), glm::vec3(2));
    // Weights summing to 0: the rest pose (joint 1: 30° about y at (0, 1, 0)).
    check_transform(rest.transforms()[0], glm::quat(1, 0, 0, 0), glm::vec3(0), glm::vec3(1));
    check_transform(rest.transforms()[1], set.skeletons[0].rest_pose[1].rotation, glm::vec3(0, 1, 0), glm::vec3(1));
    // Additive 90° about z on 90° about x: qz ⊗ qx = (½, ½, ½, ½), 120° about (1,1,1)/√3;
    // translation (0,0,1) + (2,0,0), scale 2 · 3.
    check_transform(added.transforms()[0], quat_xyzw(0.5f, 0.5f, 0.5f, 0.5f), glm::vec3(2, 0, 1), glm::vec3(6));
    // At weight ½: 45° about z after x90; translation + ½·(2,0,0); scale 2 · lerp(1, 3, ½) = 4.
    check_transform(added_half.transforms()[1], quatvk::hamilton(z45, quat_xyzw(h, 0, 0, h)), glm::vec3(1, 0, 1),
                    glm::vec3(4));
    watch.check();
}

TEST_CASE("jobs: a blended crowd on the GPU matches blend_cpu (3 layers, masks, additive, seed 77)",
          "[anim][gpu][jobs][blend]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    CrowdOptions co;
    co.instances = 50;
    co.clips = 4;
    co.seed = 77;
    const Crowd crowd = generate_crowd(co);
    AnimationEngine e;
    e.upload(crowd.set);
    const std::size_t n = crowd.instances.size(), L = 3;
    // Layer l of instance i: clip (i + l) mod 4 at the crowd's time; layer-major.
    std::vector<Instance> layer_instances;
    for (std::size_t l = 0; l < L + 1; ++l)
        for (std::size_t i = 0; i < n; ++i) {
            Instance x = crowd.instances[i];
            x.clip = static_cast<std::uint32_t>((i + l) % co.clips);
            layer_instances.push_back(x);
        }
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<std::vector<float>> weights(L + 1, std::vector<float>(n)), masks(2);
    for (auto& w : weights)
        for (float& x : w) x = u(rng);
    weights[0][3] = weights[1][3] = weights[2][3] = 0.0f;  // instance 3: the rest-pose fallback
    LocalPoses sampled = e.make_local_poses(layer_instances);
    LocalPoses out = e.make_local_poses(crowd.instances);
    const std::size_t joints = out.joints();
    for (auto& m : masks) {
        m.resize(joints);
        for (float& x : m) x = u(rng) < 0.3f ? 0.0f : u(rng);
    }
    BlendJob job;
    job.layers = {{&sampled, 0, weights[0], masks[0]}, {&sampled, n, weights[1], {}}, {&sampled, 2 * n, weights[2], {}}};
    job.additive = {{&sampled, 3 * n, weights[3], masks[1]}};
    job.output = &out;
    Frame frame(e);
    frame.begin();
    REQUIRE(frame.add(SampleJob{layer_instances, &sampled}));
    REQUIRE(frame.add(job));
    frame.run();

    std::vector<Transform> want(joints);
    std::vector<BlendLayerCpu> layers, additive;
    const auto fj = sampled.first_joint();
    for (std::size_t l = 0; l < L; ++l)
        layers.push_back({sampled.transforms(), fj.subspan(l * n, n), weights[l], job.layers[l].joint_weights});
    additive.push_back({sampled.transforms(), fj.subspan(L * n, n), weights[L], masks[1]});
    blend_cpu(crowd.set, out.skeletons(), out.first_joint(), layers, additive, job.threshold, want);
    double angle = 0, translation = 0;
    for (std::size_t j = 0; j < joints; ++j) {
        angle = std::max(angle, angle_between(out.transforms()[j].rotation, want[j].rotation));
        translation = std::max({translation, double(glm::distance(out.transforms()[j].translation, want[j].translation)),
                                double(glm::distance(out.transforms()[j].scale, want[j].scale))});
    }
    std::printf("measured blend GPU vs blend_cpu (3 layers + 1 additive, masks, %zu joints): rotation %.3g rad, "
                "translation/scale %.3g\n", joints, angle, translation);
    CHECK(angle <= pose_bounds.angle);
    CHECK(translation <= pose_bounds.translation);
    watch.check();
}

TEST_CASE("jobs: local-to-model with root matrices", "[anim][gpu][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    const AnimationSet set = hand_set();
    AnimationEngine e;
    e.upload(set);
    const std::vector<Instance> two = {{0, 1, 0.0f, WrapMode::clamp}, {0, 2, 0.0f, WrapMode::clamp}};
    LocalPoses local = e.make_local_poses(two);
    ModelPoses model = e.make_model_poses(two);
    std::vector<Mat3x4> roots(2);
    roots[0].rows[0].w = 10.0f;  // translate by (10, 0, 0)
    roots[1] = to_mat3x4(Transform{glm::angleAxis(1.0f, glm::vec3(0, 0, 1)), glm::vec3(0, 5, 0)});
    Frame frame(e);
    frame.begin();
    REQUIRE(frame.add(SampleJob{two, &local}));
    REQUIRE(frame.add(LocalToModelJob{&local, roots, &model}));
    frame.run();
    for (std::size_t i = 0; i < 2; ++i) {
        const std::size_t f0 = local.first_joint()[i];
        const Mat3x4 m0 = multiply(roots[i], to_mat3x4(local.transforms()[f0]));
        const Mat3x4 m1 = multiply(m0, to_mat3x4(local.transforms()[f0 + 1]));
        CHECK(matrix_difference(model.matrices()[f0], m0) <= 2e-6);  // 1e-5 relative to elements ≤ ~16
        CHECK(matrix_difference(model.matrices()[f0 + 1], m1) <= 2e-5);
    }
    watch.check();
}

TEST_CASE("jobs: local-to-model and skin of local transforms the caller wrote", "[anim][gpu][jobs]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    AnimationSet set;
    set.skeletons.push_back(two_joints());
    set.skeletons[0].inverse_bind = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0))};
    set.clips.push_back(still_clip("identity", glm::quat(1, 0, 0, 0), glm::vec3(0), glm::vec3(1)));
    AnimationEngine e;
    e.upload(set);
    const std::vector<Instance> one = {{0, 0, 0.0f, WrapMode::clamp}};
    LocalPoses local = e.make_local_poses(one);
    ModelPoses model = e.make_model_poses(one), skin = e.make_model_poses(one);
    // An IK-like edit: the root turned 90° about z, the child 2 along x, scaled 2.
    local.transforms()[0] = Transform{quat_xyzw(0, 0, h, h), glm::vec3(0), glm::vec3(1)};
    local.transforms()[1] = Transform{glm::quat(1, 0, 0, 0), glm::vec3(2, 0, 0), glm::vec3(2)};
    Frame frame(e);
    frame.begin();
    REQUIRE(frame.add(LocalToModelJob{&local, {}, &model}));
    REQUIRE(frame.add(SkinJob{&model, &skin}));
    frame.run();
    // Child: at R_z(90°)·(2, 0, 0) = (0, 2, 0), rotated 90° about z, scaled 2.
    Mat3x4 want;
    want.rows[0] = {0, -2, 0, 0};
    want.rows[1] = {2, 0, 0, 2};
    want.rows[2] = {0, 0, 2, 0};
    CHECK(matrix_difference(model.matrices()[1], want) <= 1e-6);
    // Skinning: model · inverse bind (translate by (0, −1, 0)): T column += model·(0, −1, 0).
    want.rows[0].w += 2;
    CHECK(matrix_difference(skin.matrices()[1], want) <= 1e-6);
    CHECK(matrix_difference(skin.matrices()[0], model.matrices()[0]) == 0.0);  // identity bind
    watch.check();
}

TEST_CASE("jobs: validate() refuses each bad argument with a message, and add() records nothing",
          "[anim][gpu][jobs][validation]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    const AnimationSet set = hand_set();
    AnimationEngine e;
    e.upload(set);
    const std::vector<Instance> one = {{0, 0, 0.0f, WrapMode::clamp}};
    const std::vector<Instance> two = {{0, 0, 0.0f, WrapMode::clamp}, {0, 1, 0.0f, WrapMode::clamp}};
    LocalPoses a = e.make_local_poses(two), b = e.make_local_poses(one);
    ModelPoses m = e.make_model_poses(one), m2 = e.make_model_poses(one), mtwo = e.make_model_poses(two);
    const std::vector<float> w1 = {1.0f}, nan = {std::nanf("")}, neg = {-1.0f}, two_w = {1.0f, 1.0f};
    const std::vector<float> short_mask = {1.0f};

    expect_refused(SampleJob{one, nullptr}, "SampleJob: output is missing");
    expect_refused(SampleJob{one, &a}, "1 instances for an output of 2");
    std::vector<Instance> bad = two;
    bad[1].clip = 9;
    expect_refused(SampleJob{bad, &a}, "instance 1: clip 9 out of range (3 clips)");
    bad = two;
    bad[0].time = std::nanf("");
    expect_refused(SampleJob{bad, &a}, "instance 0: time is NaN");
    expect_refused(BlendJob{{}, {}, &b}, "no layers");
    expect_refused(BlendJob{{{&a, 0, nan, {}}}, {}, &b}, "layer 0: weight 0 is nan");
    expect_refused(BlendJob{{{&a, 0, neg, {}}}, {}, &b}, "finite and ≥ 0");
    expect_refused(BlendJob{{{&a, 0, two_w, {}}}, {}, &b}, "2 weights for 1 instances");
    expect_refused(BlendJob{{{&a, 2, w1, {}}}, {}, &b}, "instances [2, 3) of a pose of 2");
    expect_refused(BlendJob{{{&a, 0, w1, short_mask}}, {}, &b}, "1 joint weights for 2 output joints");
    expect_refused(BlendJob{{{&b, 0, w1, {}}}, {}, &b}, "is the output");
    expect_refused(BlendJob{{{&a, 0, w1, {}}, {&b, 0, w1, {}}}, {}, &b}, "layer 1");
    expect_refused(BlendJob{{{&a, 0, w1, {}}}, {}, &b, 0.0f}, "threshold");
    std::vector<BlendLayer> nine(9, BlendLayer{&a, 0, w1, {}});
    expect_refused(BlendJob{nine, {}, &b}, "at most 8");
    expect_refused(LocalToModelJob{&a, {}, &m}, "different layouts");
    const std::vector<Mat3x4> two_roots(2);
    expect_refused(LocalToModelJob{&b, two_roots, &m}, "2 root matrices for 1 instances");
    expect_refused(SkinJob{&m, &m}, "the same ModelPoses");
    expect_refused(SkinJob{&mtwo, &m}, "different layouts");
    CHECK(static_cast<bool>(SkinJob{&m, &m2}.validate()));
    CHECK_THROWS_WITH(e.make_local_poses(std::vector<Instance>{{5, 0, 0.0f, WrapMode::clamp}}),
                      Contains("skeleton 5 out of range"));

    Frame frame(e);
    frame.begin();
    const JobResult r = frame.add(BlendJob{{{&a, 0, nan, {}}}, {}, &b});
    CHECK_FALSE(r);
    CHECK_THAT(r.message, Contains("weight 0 is nan"));
    frame.run();  // nothing recorded: a valid, empty submission
    // A new upload invalidates the pose buffers made before it.
    e.upload(set);
    expect_refused(SkinJob{&m, &m2}, "made before the engine's last upload()");
    watch.check();
}

TEST_CASE("jobs: Frame::add refuses a job before begin(), buffers of another engine and a moved-from frame, "
          "frames move into a vector",
          "[anim][gpu][jobs][validation]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    const AnimationSet set = hand_set();
    AnimationEngine e, other;
    e.upload(set);
    other.upload(set);
    const std::vector<Instance> one = {{0, 1, 0.0f, WrapMode::clamp}};
    LocalPoses local = e.make_local_poses(one), foreign = other.make_local_poses(one);
    ModelPoses model = e.make_model_poses(one), foreign_model = other.make_model_poses(one);

    Frame frame(e);
    const JobResult early = frame.add(SampleJob{one, &local});  // no begin(): refused, not thrown
    CHECK_FALSE(early);
    CHECK_THAT(early.message, Contains("SampleJob: Frame::add() before Frame::begin()"));
    frame.begin();
    const JobResult elsewhere = frame.add(LocalToModelJob{&foreign, {}, &foreign_model});
    CHECK_FALSE(elsewhere);
    CHECK_THAT(elsewhere.message, Contains("LocalToModelJob: its buffers belong to another engine than the frame's"));
    // validate() alone already sees buffers of two engines in one job.
    expect_refused(LocalToModelJob{&local, {}, &foreign_model}, "input and output belong to different engines");
    CHECK_THROWS_WITH(frame.add(LocalToModelJob{&local, {}, &foreign_model}).throw_if_failed(),
                      Contains("different engines"));
    frame.run();

    // Frames in flight in a std::vector: each keeps its recorder when the vector grows.
    std::vector<Frame> frames;
    for (int i = 0; i < 3; ++i) frames.emplace_back(e);
    std::vector<ModelPoses> out;
    for (int i = 0; i < 3; ++i) out.push_back(e.make_model_poses(one));
    for (int i = 0; i < 3; ++i) {
        frames[i].begin();
        REQUIRE(frames[i].add(PoseJob{one, &out[i]}));
        frames[i].submit();
    }
    for (Frame& f : frames) f.wait();
    const PoseBatch want = sample_cpu(set, one);
    for (const ModelPoses& m : out) CHECK(quatvk::check::relative_matrix_error(m.matrices(), want.model) <= pose_bounds.matrix);

    Frame moved = std::move(frames[0]);
    const JobResult gone = frames[0].add(PoseJob{one, &out[0]});  // NOLINT(bugprone-use-after-move): the point
    CHECK_FALSE(gone);
    CHECK_THAT(gone.message, Contains("moved-from Frame"));
    CHECK_THROWS_WITH(frames[0].begin(), Contains("moved from"));
    moved.begin();
    REQUIRE(moved.add(PoseJob{one, &out[0]}));
    moved.run();
    watch.check();
}
