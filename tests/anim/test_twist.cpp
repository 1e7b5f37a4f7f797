// The twist cylinder (generator.hpp generate_twist_cylinder), the candy wrapper of `quatvk render
// --scene twist`: its clip sampled, its mesh skinned by LBS and DQS — on the CPU (sample_cpu,
// skin_cpu) and on the GPU (PoseJob, SkinMeshJob: the vertex buffer the renderer draws) — and the
// middle ring's radius against the hand-computed r·|cos(θ/2)| (LBS) and r (DQS).
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"
#include "gpu/gpu_test_support.hpp"  // ValidationWatch

#include <quatvk/anim_jobs.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/mesh.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

// Float32 throughout (the slerp of the twist, within 3.5e-7 rad of float64 per animation.hpp; the
// skinning, within 3e-7 of the extent per test_skin_gpu.cpp): 2e-6 absolute on a radius of 0.5
// and a height of 2 is several times what both add up to.
constexpr double kTol = 2e-6;

struct Ring {
    double min_radius = 1e9, max_radius = 0, min_y = 1e9, max_y = -1e9;
};

Ring middle_ring(const TwistCylinder& c, std::span<const SkinnedVertex> out) {
    Ring r;
    for (std::size_t k = 0; k < TwistOptions{}.segments; ++k) {
        const glm::vec4 p = out[c.middle_ring_first + k].position;
        const double radius = std::hypot(double(p.x), double(p.z));
        r.min_radius = std::min(r.min_radius, radius);
        r.max_radius = std::max(r.max_radius, radius);
        r.min_y = std::min(r.min_y, double(p.y));
        r.max_y = std::max(r.max_y, double(p.y));
    }
    return r;
}

// The twist at time t by the generator's contract: linear from 0 to `twist` over the clip.
double angle_at(double t) { return double(TwistOptions{}.twist) * t / double(TwistOptions{}.duration); }

}  // namespace

TEST_CASE("generate_twist_cylinder: the mesh, skeleton and clip it promises", "[anim][generator][twist]") {
    const TwistOptions o;
    const TwistCylinder c = generate_twist_cylinder(o);
    REQUIRE(c.mesh.vertex_count() == o.rings * o.segments);
    CHECK(c.mesh.indices.size() == 6 * (o.rings - 1) * o.segments);
    CHECK(c.mesh.skinned);
    CHECK_NOTHROW(c.mesh.validate(c.skeleton.joint_count()));
    CHECK_NOTHROW(c.skeleton.validate());
    CHECK(c.clip.duration() == o.duration);
    // The middle ring: at mid-height, radius r, weighted 50/50 between the two joints.
    for (std::size_t k = 0; k < o.segments; ++k) {
        const std::size_t v = c.middle_ring_first + k;
        CHECK(c.mesh.positions[v].y == Approx(0.5 * o.height).margin(1e-7));
        CHECK(std::hypot(c.mesh.positions[v].x, c.mesh.positions[v].z) == Approx(o.radius).margin(1e-7));
        CHECK(c.mesh.weights[v] == glm::vec4(0.5f, 0.5f, 0, 0));
        CHECK(c.mesh.joints[v] == glm::uvec4(0, 1, 0, 0));
    }
    CHECK_THROWS_WITH(generate_twist_cylinder({.rings = 8}), Contains("odd"));
    CHECK_THROWS_WITH(generate_twist_cylinder({.segments = 2}), Contains("segments"));
    CHECK_THROWS_WITH(generate_twist_cylinder({.twist = 3.2f}), Contains("[0, pi)"));
    CHECK_THROWS_WITH(generate_twist_cylinder({.radius = -1}), Contains("positive"));
}

TEST_CASE("twist cylinder on the CPU: LBS shrinks the middle ring to r|cos(theta/2)|, DQS keeps r", "[anim][skin][twist]") {
    const TwistOptions o;
    const TwistCylinder c = generate_twist_cylinder(o);
    const AnimationSet set{{c.skeleton}, {c.clip}};
    std::vector<SkinnedVertex> out(c.mesh.vertex_count());
    for (double t : {0.0, 0.5, 1.0, 2.0}) {
        const Instance instance{0, 0, float(t), WrapMode::clamp};
        const PoseBatch pose = sample_cpu(set, {&instance, 1});
        const double theta = angle_at(t);
        INFO("t = " << t << " s, twist " << theta * 180 / std::numbers::pi << " degrees");
        skin_cpu(c.mesh, pose.skinning, {}, SkinningMethod::lbs, out);
        const Ring lbs = middle_ring(c, out);
        CHECK(lbs.min_radius == Approx(o.radius * std::abs(std::cos(theta / 2))).margin(kTol));
        CHECK(lbs.max_radius == Approx(o.radius * std::abs(std::cos(theta / 2))).margin(kTol));
        CHECK(lbs.min_y == Approx(1).margin(kTol));
        CHECK(lbs.max_y == Approx(1).margin(kTol));
        const SkinStats stats = skin_cpu(c.mesh, pose.skinning, {}, SkinningMethod::dqs, out);
        CHECK(stats.rigid_fallbacks == 0);
        const Ring dqs = middle_ring(c, out);
        CHECK(dqs.min_radius == Approx(o.radius).margin(kTol));
        CHECK(dqs.max_radius == Approx(o.radius).margin(kTol));
        CHECK(dqs.min_y == Approx(1).margin(kTol));
        CHECK(dqs.max_y == Approx(1).margin(kTol));
    }
}

TEST_CASE("twist cylinder on the GPU: the skin cache's vertex buffer, LBS collapses and DQS keeps the radius",
          "[anim][gpu][skin][twist]") {
    QUATVK_REQUIRE_DEVICE();
    quatvk::test::ValidationWatch watch;
    const TwistOptions o;
    const TwistCylinder c = generate_twist_cylinder(o);
    AnimationEngine e;
    e.upload(AnimationSet{{c.skeleton}, {c.clip}});
    const ResidentMesh mesh = e.upload_mesh(c.mesh);
    const Instance layout{0, 0, 0.0f, WrapMode::clamp};
    ModelPoses model = e.make_model_poses({&layout, 1}), skinning = e.make_model_poses({&layout, 1});
    SkinnedVertices lbs = e.make_skinned_vertices(c.mesh.vertex_count()), dqs = e.make_skinned_vertices(c.mesh.vertex_count());
    Frame frame(e);
    for (double t : {0.0, 1.0, 2.0}) {
        const Instance instance{0, 0, float(t), WrapMode::clamp};
        frame.begin();  // the whole path as the renderer records it: pose, then both skin jobs
        REQUIRE(frame.add(PoseJob{{&instance, 1}, &model, &skinning}));
        REQUIRE(frame.add(SkinMeshJob{.mesh = &mesh, .skinning = &skinning, .method = SkinningMethod::lbs, .output = &lbs}));
        REQUIRE(frame.add(SkinMeshJob{.mesh = &mesh, .skinning = &skinning, .method = SkinningMethod::dqs, .output = &dqs}));
        frame.run();
        const double theta = angle_at(t);
        INFO("t = " << t << " s, twist " << theta * 180 / std::numbers::pi << " degrees");
        const Ring l = middle_ring(c, lbs.vertices()), d = middle_ring(c, dqs.vertices());
        CHECK(l.min_radius == Approx(o.radius * std::abs(std::cos(theta / 2))).margin(kTol));
        CHECK(l.max_radius == Approx(o.radius * std::abs(std::cos(theta / 2))).margin(kTol));
        CHECK(d.min_radius == Approx(o.radius).margin(kTol));
        CHECK(d.max_radius == Approx(o.radius).margin(kTol));
        CHECK(l.min_y == Approx(1).margin(kTol));
        CHECK(d.max_y == Approx(1).margin(kTol));
        CHECK(dqs.rigid_fallbacks() == 0);
    }
    watch.check();
}
