// The skin cache on the GPU (anim_jobs.hpp SkinMeshJob) against its CPU reference (skin_cpu), and
// the job's and upload_mesh's refusals.
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"
#include "gpu/gpu_test_support.hpp"  // ValidationWatch

#include <quatvk/anim_jobs.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/vulkan.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <tuple>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

// GPU vs skin_cpu on the same float inputs (lavapipe), by quatvk::check::compare_skinned:
// positions relative to the mesh's extent (largest |coordinate| of the CPU results), normals and
// tangents as the angle between directions, 2·atan2(|a − b|, |a + b|) (the chord form of the
// project's angle metric), within check::skin_bounds. Measured maxima over the cases below:
// positions 3.0e-7 of the extent, directions 5.4e-7 rad (LBS and DQS, 4 and 8 influences, 3 morph
// targets; morph only: 0, the same operations in the same order).
using quatvk::check::skin_bounds;

Skeleton flat_skeleton(std::size_t joints) {
    Skeleton s;
    for (std::size_t j = 0; j < joints; ++j) {
        s.parents.push_back(-1);
        s.rest_pose.push_back({});
    }
    return s;
}

AnimationSet set_of(std::vector<std::size_t> joint_counts) {
    AnimationSet set;
    for (std::size_t j : joint_counts) set.skeletons.push_back(flat_skeleton(j));
    set.clips.push_back(Clip::build(
        "still", {make_track(0, TrackPath::rotation, Interpolation::linear, {0.0f}, {0, 0, 0, 1})}, 1));
    return set;
}

// A random mesh, seeded: positions in [−2, 2]³, unit normals and tangents, `influences` joints
// per vertex of `joints`, some weights 0, and `targets` morph targets.
Mesh random_mesh(std::uint32_t seed, std::size_t vertices, std::size_t joints, std::size_t influences, std::size_t targets) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1), w01(0, 1);
    std::uniform_int_distribution<std::uint32_t> joint(0, std::uint32_t(joints - 1));
    auto unit = [&] {
        glm::vec3 v;
        do v = {u(rng), u(rng), u(rng)};
        while (glm::length(v) < 0.1f);
        return glm::normalize(v);
    };
    Mesh m;
    m.name = "random";
    m.skinned = influences > 0;
    m.file_normals = true;
    for (std::size_t v = 0; v < vertices; ++v) {
        m.positions.push_back(2.0f * glm::vec3(u(rng), u(rng), u(rng)));
        m.normals.push_back(unit());
        m.tangents.push_back(glm::vec4(unit(), u(rng) < 0 ? -1.0f : 1.0f));
        if (!m.skinned) continue;
        glm::uvec4 j[2];
        glm::vec4 w[2];
        for (int s = 0; s < 2; ++s)
            for (int i = 0; i < 4; ++i) {
                j[s][i] = joint(rng);
                w[s][i] = w01(rng) < 0.25f ? 0.0f : w01(rng);
            }
        w[0].x = std::max(w[0].x, 0.05f);  // never all 0
        m.joints.push_back(j[0]);
        m.weights.push_back(w[0]);
        if (influences == 8) {
            m.joints1.push_back(j[1]);
            m.weights1.push_back(w[1]);
        }
    }
    for (std::size_t k = 0; k < targets; ++k) {
        MorphTarget t;
        for (std::size_t v = 0; v < vertices; ++v) {
            t.positions.push_back(0.5f * glm::vec3(u(rng), u(rng), u(rng)));
            if (k != 1) t.normals.push_back(0.5f * glm::vec3(u(rng), u(rng), u(rng)));  // target 1: positions only
            if (k != 1) t.tangents.push_back(0.5f * glm::vec3(u(rng), u(rng), u(rng)));
        }
        m.targets.push_back(t);
        m.default_weights.push_back(w01(rng));
    }
    return m;
}

// Rigid skinning matrices (random rotation and translation), every `scaled`-th one scaled 1.5 on x.
void random_skinning(std::mt19937& rng, std::span<Mat3x4> out, std::size_t scaled) {
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t j = 0; j < out.size(); ++j) {
        const glm::dquat q = glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng)));
        const glm::dmat3 r = quatvk::matrix_from_quat(q);
        for (int row = 0; row < 3; ++row) {
            for (int c = 0; c < 3; ++c) out[j].rows[row][c] = float(r[c][row] * (scaled && j % scaled == 0 && row == 0 ? 1.5 : 1.0));
            out[j].rows[row][3] = float(u(rng));
        }
    }
}

struct Errors {
    double position = 0, direction = 0;
};

// One frame: a SkinMeshJob per method over `instances` instances; each compared with skin_cpu.
void check_against_cpu(const Mesh& mesh, std::size_t joints, std::size_t instances, bool caller_weights, Errors& worst) {
    AnimationEngine e;
    e.upload(set_of({joints}));
    const ResidentMesh resident = e.upload_mesh(mesh);
    std::vector<Instance> layout(instances + 1, Instance{0, 0, 0.0f, WrapMode::clamp});
    ModelPoses skinning = e.make_model_poses(layout);
    std::mt19937 rng(99);
    random_skinning(rng, skinning.matrices(), 5);
    std::vector<float> weights;
    if (caller_weights) {
        std::uniform_real_distribution<float> w(-0.5f, 1.5f);
        for (std::size_t i = 0; i < instances * mesh.targets.size(); ++i) weights.push_back(w(rng));
    }
    const std::size_t n = mesh.vertex_count();
    SkinnedVertices lbs = e.make_skinned_vertices(n * instances), dqs = e.make_skinned_vertices(n * instances);
    Frame frame(e);
    frame.begin();
    // Instances 1..instances of the layout (the first skipped: first_instance is honoured).
    const ModelPoses* poses = mesh.skinned ? &skinning : nullptr;
    REQUIRE(frame.add(SkinMeshJob{&resident, poses, 1, instances, weights, SkinningMethod::lbs, &lbs}));
    REQUIRE(frame.add(SkinMeshJob{&resident, poses, 1, instances, weights, SkinningMethod::dqs, &dqs}));
    frame.run();
    std::size_t fallbacks = 0;
    for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
        const SkinnedVertices& gpu = method == SkinningMethod::lbs ? lbs : dqs;
        for (std::size_t i = 0; i < instances; ++i) {
            std::vector<SkinnedVertex> cpu(n);
            const std::span<const Mat3x4> m = skinning.matrices().subspan(skinning.first_joint()[i + 1], joints);
            const std::span<const float> w =
                weights.empty() ? std::span<const float>() : std::span<const float>(weights).subspan(i * mesh.targets.size(), mesh.targets.size());
            const SkinStats stats = skin_cpu(mesh, m, w, method, cpu);
            if (method == SkinningMethod::dqs) fallbacks += stats.rigid_fallbacks;
            const quatvk::check::SkinError err = quatvk::check::compare_skinned(gpu.vertices().subspan(i * n, n), cpu);
            worst.position = std::max(worst.position, err.position);
            worst.direction = std::max(worst.direction, err.direction);
            CHECK(err.w_mismatches == 0);  // position w 1, normal w 0, tangent w the handedness
        }
    }
    CHECK(lbs.rigid_fallbacks() == 0);
    CHECK(dqs.rigid_fallbacks() == fallbacks);
    if (mesh.skinned) CHECK(fallbacks > 0);  // every fifth joint is scaled
}

}  // namespace

TEST_CASE("skin cache: GPU LBS and DQS match skin_cpu on random meshes (seeded)", "[anim][gpu][skin]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    Errors worst;
    SECTION("4 influences, 3 morph targets, default weights") {
        check_against_cpu(random_mesh(1, 3000, 16, 4, 3), 16, 3, false, worst);
    }
    SECTION("8 influences (JOINTS_1), 3 morph targets, the caller's weights per instance") {
        check_against_cpu(random_mesh(2, 3000, 24, 8, 3), 24, 4, true, worst);
    }
    SECTION("8 influences, no morph targets") { check_against_cpu(random_mesh(3, 1000, 8, 8, 0), 8, 2, false, worst); }
    SECTION("unskinned, morph only (2 copies)") { check_against_cpu(random_mesh(4, 1000, 1, 0, 3), 1, 2, true, worst); }
    INFO("worst position error " << worst.position << " of the extent, direction " << worst.direction << " rad");
    CHECK(worst.position <= skin_bounds.position);
    CHECK(worst.direction <= skin_bounds.direction);
    watch.check();
}

TEST_CASE("skin cache: the candy wrapper on the GPU, LBS collapses and DQS keeps the radius", "[anim][gpu][skin]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    AnimationEngine e;
    e.upload(set_of({2}));
    Mesh m;
    m.name = "twist";
    m.skinned = true;
    m.positions = {{0.5f, 2, 0}};
    m.normals = {{0, 1, 0}};
    m.joints = {{0, 1, 0, 0}};
    m.weights = {{0.5f, 0.5f, 0, 0}};
    const ResidentMesh mesh = e.upload_mesh(m);
    const Instance one{0, 0, 0.0f, WrapMode::clamp};
    ModelPoses skin = e.make_model_poses({&one, 1});
    const double c = std::cos(170 * std::numbers::pi / 180), s = std::sin(170 * std::numbers::pi / 180);
    skin.matrices()[0] = Mat3x4{};
    skin.matrices()[1] = Mat3x4{};
    skin.matrices()[1].rows[1] = {0, float(c), float(-s), 0};
    skin.matrices()[1].rows[2] = {0, float(s), float(c), 0};
    SkinnedVertices lbs = e.make_skinned_vertices(1), dqs = e.make_skinned_vertices(1);
    Frame frame(e);
    frame.begin();
    REQUIRE(frame.add(SkinMeshJob{&mesh, &skin, 0, 1, {}, SkinningMethod::lbs, &lbs}));
    REQUIRE(frame.add(SkinMeshJob{&mesh, &skin, 0, 1, {}, SkinningMethod::dqs, &dqs}));
    frame.run();
    auto radius = [](const SkinnedVertex& v) { return std::hypot(double(v.position.y), double(v.position.z)); };
    CHECK(radius(lbs.vertices()[0]) == Approx(2 * std::abs(std::cos(85 * std::numbers::pi / 180))).margin(1e-6));
    CHECK(radius(dqs.vertices()[0]) == Approx(2).margin(1e-6));
    CHECK(dqs.rigid_fallbacks() == 0);
    // vulkan::buffer: the whole output, for vkCmdBindVertexBuffers.
    const quatvk::vulkan::BufferRange r = quatvk::vulkan::buffer(dqs);
    CHECK(r.buffer != VK_NULL_HANDLE);
    CHECK(r.range == sizeof(SkinnedVertex));
    watch.check();
}

TEST_CASE("skin cache: the caller's VkBuffer as output", "[anim][gpu][skin]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    AnimationEngine e;
    e.upload(set_of({4}));
    const Mesh m = random_mesh(5, 100, 4, 4, 2);
    const ResidentMesh mesh = e.upload_mesh(m);
    const Instance one{0, 0, 0.0f, WrapMode::clamp};
    ModelPoses skin = e.make_model_poses({&one, 1});
    std::mt19937 rng(7);
    random_skinning(rng, skin.matrices(), 0);
    // Another engine's vertices stand for the caller's buffer (a VkBuffer with storage usage).
    AnimationEngine other(e.shared_device());
    SkinnedVertices theirs = other.make_skinned_vertices(200), ours = e.make_skinned_vertices(100);
    const quatvk::vulkan::BufferRange whole = quatvk::vulkan::buffer(theirs);
    const quatvk::vulkan::BufferRange range{whole.buffer, 0, 100 * sizeof(SkinnedVertex)};
    Frame frame(e);
    frame.begin();
    SkinMeshJob job{&mesh, &skin, 0, 1, {}, SkinningMethod::dqs, nullptr, &range};
    REQUIRE(frame.add(job));
    job.output = &ours;
    job.caller_output = nullptr;
    REQUIRE(frame.add(job));
    frame.run();
    if (e.shared_device().unified_memory()) {  // the caller's buffer is mapped here
        for (std::size_t v = 0; v < 100; ++v) CHECK(theirs.vertices()[v].position == ours.vertices()[v].position);
    }
    watch.check();
}

TEST_CASE("skin cache: validate() refuses each bad argument with a message", "[anim][gpu][skin][validation]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    AnimationEngine e;
    e.upload(set_of({8, 2}));  // skeleton 1 has 2 joints only
    const ResidentMesh mesh = e.upload_mesh(random_mesh(6, 10, 8, 4, 2));
    const ResidentMesh morph = e.upload_mesh(random_mesh(7, 10, 1, 0, 2));
    const std::vector<Instance> layout = {{0, 0, 0.0f, WrapMode::clamp}, {1, 0, 0.0f, WrapMode::clamp}};
    ModelPoses skin = e.make_model_poses(layout);
    SkinnedVertices out = e.make_skinned_vertices(10), small = e.make_skinned_vertices(9);
    const std::vector<float> three = {1, 1, 1}, nan = {0, std::nanf("")};
    auto refused = [](const SkinMeshJob& job, const std::string& text) {
        const JobResult r = job.validate();
        INFO("message: " << r.message);
        CHECK_FALSE(r);
        CHECK_THAT(r.message, Contains(text));
    };
    using M = SkinningMethod;
    refused(SkinMeshJob{nullptr, &skin, 0, 1, {}, M::lbs, &out}, "SkinMeshJob: mesh is missing");
    refused(SkinMeshJob{&mesh, nullptr, 0, 1, {}, M::lbs, &out}, "is skinned: give its skinning matrices");
    refused(SkinMeshJob{&mesh, &skin, 1, 2, {}, M::lbs, &out}, "instances [1, 3) are outside the skinning layout's 2");
    refused(SkinMeshJob{&mesh, &skin, 1, 1, {}, M::lbs, &out}, "but instance 1's skeleton has 2 joints");
    refused(SkinMeshJob{&mesh, &skin, 0, 1, three, M::lbs, &out}, "3 morph weights for 2 targets × 1 instances");
    refused(SkinMeshJob{&mesh, &skin, 0, 1, nan, M::lbs, &out}, "morph weight 1 is not finite");
    refused(SkinMeshJob{&mesh, &skin, 0, 1, {}, M::lbs, &small}, "output has 9 vertices for 1 × 10");
    refused(SkinMeshJob{&mesh, &skin, 0, 1, {}, M::lbs, nullptr}, "output is missing");
    refused(SkinMeshJob{&mesh, &skin, 0, 0, {}, M::lbs, &out}, "instances is 0");
    refused(SkinMeshJob{&morph, &skin, 0, 1, {}, M::dqs, &out}, "is not skinned (morph only): skinning must be null");
    const quatvk::vulkan::BufferRange null_range{};
    refused(SkinMeshJob{&mesh, &skin, 0, 1, {}, M::lbs, nullptr, &null_range}, "caller_output's buffer is VK_NULL_HANDLE");
    CHECK(SkinMeshJob{&morph, nullptr, 0, 1, {}, M::dqs, &out}.validate());  // DQS of a morph-only mesh: fine

    // A mesh of another engine.
    AnimationEngine other(e.shared_device());
    other.upload(set_of({8}));
    const ResidentMesh theirs = other.upload_mesh(random_mesh(6, 10, 8, 4, 2));
    Frame frame(e);
    frame.begin();
    const JobResult r = frame.add(SkinMeshJob{&theirs, &skin, 0, 1, {}, M::lbs, &out});
    CHECK_FALSE(r);
    CHECK_THAT(r.message, Contains("belong to different engines"));
    frame.run();
    watch.check();
}

TEST_CASE("skin cache: upload_mesh refuses malformed meshes, naming the attribute and vertex", "[anim][gpu][skin][validation]") {
    QUATVK_REQUIRE_DEVICE();
    AnimationEngine e;
    Mesh m = random_mesh(8, 20, 4, 4, 1);
    CHECK_THROWS_WITH(e.upload_mesh(m), Contains("is skinned: upload() or use() a set first"));
    e.upload(set_of({4}));
    SECTION("a joint out of range") {
        m.joints[7].z = 4;
        CHECK_THROWS_WITH(e.upload_mesh(m), "mesh 'random': JOINTS_0 of vertex 7 names joint 4 (the skeleton has 4)");
    }
    SECTION("weights that sum to 0") {
        m.weights[3] = glm::vec4(0);
        CHECK_THROWS_WITH(e.upload_mesh(m), "mesh 'random': WEIGHTS_0 of vertex 3 sums to 0");
    }
    SECTION("a NaN delta") {
        m.targets[0].positions[11].x = std::nanf("");
        CHECK_THROWS_WITH(e.upload_mesh(m), "mesh 'random': morph target 0 POSITION delta of vertex 11 is not finite");
    }
    SECTION("a target count that differs from the weights") {
        m.default_weights.push_back(0.5f);
        CHECK_THROWS_WITH(e.upload_mesh(m), "mesh 'random': 1 morph targets but 2 default weights");
    }
}

TEST_CASE("skin cache: texel-buffer and storage-buffer reads give the same bits (LBS, DQS, morphs, 4 and 8 influences)",
          "[anim][gpu][skin]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    for (const auto& [seed, influences, targets] : {std::tuple{5u, 4u, 3u}, std::tuple{6u, 8u, 0u}, std::tuple{7u, 0u, 2u}}) {
        const std::size_t joints = 12;
        const Mesh mesh = random_mesh(seed, 777, joints, influences, targets);
        std::vector<SkinnedVertex> result[2];
        for (int texel = 0; texel < 2; ++texel) {
            AnimationEngineOptions o;
            o.texel_reads = texel == 1;
            AnimationEngine e(o);
            e.upload(set_of({joints}));
            const ResidentMesh resident = e.upload_mesh(mesh);
            const std::vector<Instance> layout(2, Instance{0, 0, 0.0f, WrapMode::clamp});
            ModelPoses skinning = e.make_model_poses(layout);
            std::mt19937 rng(seed);
            random_skinning(rng, skinning.matrices(), 4);
            const std::size_t n = mesh.vertex_count();
            SkinnedVertices lbs = e.make_skinned_vertices(2 * n), dqs = e.make_skinned_vertices(2 * n);
            const ModelPoses* poses = mesh.skinned ? &skinning : nullptr;
            const std::vector<float> caller(2 * mesh.targets.size(), 0.375f);
            Frame frame(e);
            frame.begin();
            REQUIRE(frame.add(SkinMeshJob{&resident, poses, 0, 2, {}, SkinningMethod::lbs, &lbs}));
            REQUIRE(frame.add(SkinMeshJob{&resident, poses, 0, 2, caller, SkinningMethod::dqs, &dqs}));
            frame.run();
            result[texel].assign(lbs.vertices().begin(), lbs.vertices().end());
            result[texel].insert(result[texel].end(), dqs.vertices().begin(), dqs.vertices().end());
        }
        INFO("seed " << seed);
        REQUIRE(result[0].size() == result[1].size());
        CHECK(std::memcmp(result[0].data(), result[1].data(), result[0].size() * sizeof(SkinnedVertex)) == 0);
    }
    watch.check();
}
