// The virtual-vertex metric (quatvk/compare.hpp, VirtualVertexMetric), the error measure of
// compact clips, against values worked out by hand: a joint's three vertices sit at `shell`
// along its own axes in object space, its error is the largest displacement among them, so a
// rotation by θ of an ancestor moves a vertex at distance r from the rotation axis by the chord
// 2·r·sin(θ/2), and a translation moves every vertex below it by the translation's length.
#include <quatvk/animation.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <limits>
#include <vector>

using quatvk::InvalidInput;
using quatvk::VirtualVertexMetric;
using quatvk::anim::Transform;
using Catch::Matchers::Contains;

namespace {

// Rotation by `angle` radians about +z, in float as a pose holds it.
glm::quat about_z(double angle) {
    return glm::quat(static_cast<float>(std::cos(angle / 2)), 0.0f, 0.0f, static_cast<float>(std::sin(angle / 2)));
}

// The chain root → child → ... with each child 1 unit along +x of its parent, at rest.
std::vector<Transform> chain_rest(std::size_t joints) {
    std::vector<Transform> pose(joints);
    for (std::size_t j = 1; j < joints; ++j) pose[j].translation = glm::vec3(1, 0, 0);
    return pose;
}
std::vector<int> chain_parents(std::size_t joints) {
    std::vector<int> p;
    for (std::size_t j = 0; j < joints; ++j) p.push_back(static_cast<int>(j) - 1);
    return p;
}

// The error of each joint between two single poses, through vertices() and joint_error().
std::vector<double> joint_errors(const VirtualVertexMetric& m, const std::vector<Transform>& a,
                                 const std::vector<Transform>& b) {
    std::vector<glm::dvec3> va(3 * m.joint_count()), vb(3 * m.joint_count());
    m.vertices(a, va);
    m.vertices(b, vb);
    std::vector<double> e;
    for (std::size_t j = 0; j < m.joint_count(); ++j) e.push_back(VirtualVertexMetric::joint_error(va, vb, j));
    return e;
}

}  // namespace

TEST_CASE("virtual vertices: the three vertices of a chain at rest, in object space", "[compare][virtual-vertex]") {
    // Where the vertices are is what every error below is measured from: root at the origin,
    // child at (1,0,0), shell 0.5 along each joint's axes.
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    CHECK(m.joint_count() == 2);
    CHECK(m.shell() == 0.5);
    std::vector<glm::dvec3> v(6);
    m.vertices(chain_rest(2), v);
    CHECK(v[0] == glm::dvec3(0.5, 0, 0));
    CHECK(v[1] == glm::dvec3(0, 0.5, 0));
    CHECK(v[2] == glm::dvec3(0, 0, 0.5));
    CHECK(v[3] == glm::dvec3(1.5, 0, 0));
    CHECK(v[4] == glm::dvec3(1, 0.5, 0));
    CHECK(v[5] == glm::dvec3(1, 0, 0.5));
}

TEST_CASE("virtual vertices: identical poses give 0, and q and -q or 2q are the same pose", "[compare][virtual-vertex]") {
    // The metric compares rotations, not quaternion components: q ≡ −q, and it normalizes.
    const VirtualVertexMetric m(chain_parents(3), 0.5);
    std::vector<Transform> a = chain_rest(3);
    a[0].rotation = glm::normalize(glm::quat(0.9f, 0.1f, -0.3f, 0.2f));
    a[1].rotation = about_z(0.7);
    a[2].scale = glm::vec3(1.5f, 0.5f, 2.0f);
    std::vector<Transform> b = a;
    auto r = m.compare(a, b);
    CHECK(r.count == 3);
    CHECK(r.max_error == 0.0);
    CHECK(r.p99_error == 0.0);
    CHECK(r.non_finite == 0);
    b[0].rotation = -a[0].rotation;
    b[1].rotation = a[1].rotation * 2.0f;
    r = m.compare(a, b);
    CHECK(r.max_error <= 1e-15);
}

TEST_CASE("virtual vertices: a root rotation by θ about z moves the child's farthest vertex by the chord 2·1.5·sin(θ/2)",
          "[compare][virtual-vertex]") {
    // Root vertices: (0.5,0,0) and (0,0.5,0) at 0.5 from the z axis, (0,0,0.5) on it: error
    // 2·0.5·sin(θ/2). Child vertices: (1.5,0,0) at 1.5 from the axis (the farthest), (1,0.5,0)
    // at √1.25, (1,0,0.5) at 1: error 2·1.5·sin(θ/2).
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    for (const double theta : {1e-4, 0.3, 1.0, 2.5}) {
        INFO("theta " << theta);
        std::vector<Transform> b = chain_rest(2);
        b[0].rotation = about_z(theta);
        const double chord = 2 * std::sin(theta / 2);
        const auto e = joint_errors(m, chain_rest(2), b);
        // The float quaternion's angle differs from θ by a float rounding (~6e-8 relative).
        CHECK(e[0] == Approx(0.5 * chord).epsilon(1e-6));
        CHECK(e[1] == Approx(1.5 * chord).epsilon(1e-6));
        const auto r = m.compare(chain_rest(2), b);
        CHECK(r.max_error == Approx(1.5 * chord).epsilon(1e-6));
        CHECK(r.worst_joint == 1);
        CHECK(r.worst_sample == 0);
    }
}

TEST_CASE("virtual vertices: a rotation of the child moves only its own vertices, by 2·shell·sin(θ/2)",
          "[compare][virtual-vertex]") {
    // The child turns about z through its own origin: its x and y vertices are at 0.5 from that
    // axis; the root's vertices do not move.
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    std::vector<Transform> b = chain_rest(2);
    b[1].rotation = about_z(0.8);
    const auto e = joint_errors(m, chain_rest(2), b);
    CHECK(e[0] == 0.0);
    CHECK(e[1] == Approx(2 * 0.5 * std::sin(0.4)).epsilon(1e-6));
}

TEST_CASE("virtual vertices: a root rotation of 90° reaches a grandchild 2 units out: chord 2·2.5·sin(45°)",
          "[compare][virtual-vertex]") {
    // Through two levels: the grandchild's x vertex is at (2.5,0,0), r = 2.5 from the z axis.
    const VirtualVertexMetric m(chain_parents(3), 0.5);
    std::vector<Transform> b = chain_rest(3);
    b[0].rotation = about_z(std::acos(-1.0) / 2);
    const auto e = joint_errors(m, chain_rest(3), b);
    CHECK(e[0] == Approx(2 * 0.5 * std::sqrt(0.5)).epsilon(1e-6));
    CHECK(e[1] == Approx(2 * 1.5 * std::sqrt(0.5)).epsilon(1e-6));
    CHECK(e[2] == Approx(2 * 2.5 * std::sqrt(0.5)).epsilon(1e-6));
}

TEST_CASE("virtual vertices: a translation-only difference gives exactly its length", "[compare][virtual-vertex]") {
    // (0.375, 0.5, 0) is exact in float and its length 0.625 exact in double: every vertex of the
    // root and its child moves by exactly that. A child-only translation moves the child only.
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    std::vector<Transform> b = chain_rest(2);
    b[0].translation = glm::vec3(0.375f, 0.5f, 0.0f);
    auto e = joint_errors(m, chain_rest(2), b);
    CHECK(e[0] == 0.625);
    CHECK(e[1] == 0.625);
    b = chain_rest(2);
    b[1].translation += glm::vec3(0.0f, 0.0f, 0.25f);
    e = joint_errors(m, chain_rest(2), b);
    CHECK(e[0] == 0.0);
    CHECK(e[1] == 0.25);
}

TEST_CASE("virtual vertices: scale moves the vertices along the scaled axes (shell·(s − 1))", "[compare][virtual-vertex]") {
    // The joint's frame is [R·S | T]: scale 2 on x moves the root's x vertex from 0.5 to 1.0
    // out. The child inherits the scale (model = parent · local): its origin, 1 unit along the
    // scaled x axis, moves from 1 to 2, and its x vertex, 0.5 further along that axis scaled by
    // 2, from 1.5 to 3: child error 1.5 (its y vertex moves by 1, with the origin).
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    std::vector<Transform> b = chain_rest(2);
    b[0].scale = glm::vec3(2.0f, 1.0f, 1.0f);
    const auto e = joint_errors(m, chain_rest(2), b);
    CHECK(e[0] == 0.5);
    CHECK(e[1] == 1.5);
}

TEST_CASE("virtual vertices: a NaN candidate counts as not finite, error ∞", "[compare][virtual-vertex]") {
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    std::vector<Transform> b = chain_rest(2);
    b[1].translation.x = std::numeric_limits<float>::quiet_NaN();
    const auto r = m.compare(chain_rest(2), b);
    CHECK(r.non_finite == 1);
    CHECK(std::isinf(r.max_error));
    CHECK(r.worst_joint == 1);
    CHECK_THAT(r.summary(), Contains("not finite"));
}

TEST_CASE("virtual vertices: p99 over 100 joint-samples with outliers, worst sample and joint", "[compare][virtual-vertex]") {
    // Two independent roots, 50 samples: 100 joint-samples. Joint-sample i (sample i / 2, joint
    // i % 2) has a translation error of (i + 1)/1024 (exact in float), except one outlier of 8 at
    // sample 37, joint 1. The 99th percentile is the 99th smallest of 100 (the smallest error at
    // least 99 % do not exceed): the largest regular error. With a second outlier it is that one.
    const std::vector<int> parents{-1, -1};
    const VirtualVertexMetric m(parents, 0.25);
    std::vector<Transform> ref(100), cand(100);
    std::size_t regular = 0;
    for (std::size_t i = 0; i < 100; ++i) {
        if (i == 2 * 37 + 1) {
            cand[i].translation.y = 8.0f;
        } else {
            cand[i].translation.x = float(double(++regular) / 1024.0);
        }
    }
    auto r = m.compare(ref, cand);
    CHECK(r.count == 100);
    CHECK(r.max_error == 8.0);
    CHECK(r.worst_sample == 37);
    CHECK(r.worst_joint == 1);
    CHECK(r.p99_error == 99.0 / 1024.0);
    CHECK_THAT(r.summary(), Contains("sample 37, joint 1"));
    cand[10].translation = glm::vec3(0.0f, 0.0f, 4.0f);  // a second outlier (sample 5, joint 0)
    r = m.compare(ref, cand);
    CHECK(r.max_error == 8.0);
    CHECK(r.p99_error == 4.0);
}

TEST_CASE("virtual vertices: no poses measure nothing", "[compare][virtual-vertex]") {
    const VirtualVertexMetric m(chain_parents(2), 0.5);
    const auto r = m.compare(std::vector<Transform>{}, std::vector<Transform>{});
    CHECK(r.count == 0);
    CHECK(r.max_error == 0.0);
}

TEST_CASE("virtual vertices: bad shells, parents and sizes are refused", "[compare][virtual-vertex]") {
    const std::vector<int> p = chain_parents(2);
    // The shell distance must be finite and > 0.
    for (const double shell : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        INFO("shell " << shell);
        CHECK_THROWS_AS(VirtualVertexMetric(p, shell), InvalidInput);
    }
    CHECK_THROWS_WITH(VirtualVertexMetric(p, 0.0), Contains("shell"));
    // Parents must come before their children (−1 for a root).
    CHECK_THROWS_WITH(VirtualVertexMetric(std::vector<int>{-1, 1}, 0.5), Contains("joint 1"));
    CHECK_THROWS_AS(VirtualVertexMetric(std::vector<int>{-1, 2, 0}, 0.5), InvalidInput);
    CHECK_THROWS_AS(VirtualVertexMetric(std::vector<int>{-2}, 0.5), InvalidInput);
    CHECK_THROWS_AS(VirtualVertexMetric(std::vector<int>{0}, 0.5), InvalidInput);
    // Sizes: poses of another joint count, not whole poses, or reference and candidate differing.
    const VirtualVertexMetric m(p, 0.5);
    std::vector<glm::dvec3> out(6), short_out(5);
    CHECK_THROWS_AS(m.vertices(chain_rest(3), out), InvalidInput);
    CHECK_THROWS_AS(m.vertices(chain_rest(2), short_out), InvalidInput);
    CHECK_THROWS_AS(m.compare(chain_rest(2), chain_rest(4)), InvalidInput);
    CHECK_THROWS_AS(m.compare(chain_rest(3), chain_rest(3)), InvalidInput);
    CHECK_NOTHROW(m.compare(chain_rest(4), chain_rest(4)));  // two whole poses
}
