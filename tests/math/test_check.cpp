// quatvk::check (quatvk/compare.hpp), the pose and skinned-vertex metrics of every stated
// animation and skinning bound, against values worked out by hand.
#include <quatvk/animation.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/mesh.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <limits>
#include <vector>

using quatvk::InvalidInput;
using quatvk::Mat3x4;
using quatvk::anim::PoseBatch;
using quatvk::anim::SkinnedVertex;
using quatvk::anim::Transform;
namespace check = quatvk::check;

namespace {

// [I | t]: rows (1,0,0,tx), (0,1,0,ty), (0,0,1,tz).
Mat3x4 translated(float x, float y, float z) {
    Mat3x4 m{};
    m.rows[0] = {1, 0, 0, x};
    m.rows[1] = {0, 1, 0, y};
    m.rows[2] = {0, 0, 1, z};
    return m;
}

// A pose of `n` joints at rest with model = skinning = [I | (j, 0, 0)].
PoseBatch rest_pose(std::size_t n) {
    PoseBatch p;
    p.first_joint = {0};
    for (std::size_t j = 0; j < n; ++j) {
        p.local.push_back({});
        p.model.push_back(translated(float(j), 0, 0));
        p.skinning.push_back(p.model.back());
    }
    return p;
}

SkinnedVertex vertex(glm::vec3 p, glm::vec3 n, glm::vec4 t) { return {glm::vec4(p, 1), glm::vec4(n, 0), t}; }

}  // namespace

TEST_CASE("check: matrix difference and relative matrix error by hand", "[math][check]") {
    const Mat3x4 a = translated(0, 0, 0);
    Mat3x4 b = a;
    b.rows[1][2] = 0.25f;  // one element off by 0.25
    CHECK(check::matrix_difference(b, a) == 0.25);
    // Elements ≤ 1: relative to 1 (at least 1), so the same 0.25.
    CHECK(check::relative_matrix_error(b, a) == 0.25);
    // A reference whose largest element is 8 (translation x): 0.25 / 8.
    const Mat3x4 far = translated(8, -2, 0);
    Mat3x4 near = far;
    near.rows[0][0] = 1.25f;
    CHECK(check::matrix_difference(near, far) == 0.25);
    CHECK(check::relative_matrix_error(near, far) == 0.25 / 8);
    // The scale is the reference's, not the candidate's: −16 in the candidate leaves it at 1.
    Mat3x4 big = a;
    big.rows[2][3] = -16;
    CHECK(check::relative_matrix_error(big, a) == 16);
    CHECK(check::relative_matrix_error(a, big) == 1);  // 16 / 16
    // Arrays: the largest over the matrices.
    const std::vector<Mat3x4> got{a, near, b}, want{a, far, a};
    CHECK(check::relative_matrix_error(got, want) == 0.25);
    CHECK(check::relative_matrix_error(std::vector<Mat3x4>{}, std::vector<Mat3x4>{}) == 0);
    CHECK_THROWS_AS(check::relative_matrix_error(got, std::vector<Mat3x4>{a}), InvalidInput);
    // NaN is worse than any bound.
    Mat3x4 nan = a;
    nan.rows[0][1] = std::numeric_limits<float>::quiet_NaN();
    CHECK(check::matrix_difference(nan, a) == INFINITY);
    CHECK(check::relative_matrix_error(std::vector<Mat3x4>{a, nan}, std::vector<Mat3x4>{a, a}) == INFINITY);
}

TEST_CASE("check: a pose against its reference, the worst of each quantity and its joint", "[math][check]") {
    const PoseBatch want = rest_pose(4);
    PoseBatch got = want;
    CHECK(check::compare_poses(got, want).angle == 0);
    // Joint 2 turned 0.5 rad about z; joint 1's translation off by (0, 3e-6, 4e-6): 5e-6; joint 3's
    // scale by 2e-6 in x; joint 3's model matrix off by 2e-5 in its translation x (3: relative 2e-5 / 3);
    // joint 0's skinning matrix by 1e-5 (relative to 1).
    got.local[2].rotation = glm::angleAxis(0.5f, glm::vec3(0, 0, 1));
    got.local[1].translation = glm::vec3(0, 3e-6f, 4e-6f);
    got.local[3].scale = glm::vec3(1 + 2e-6f, 1, 1);
    got.model[3].rows[0][3] += 2e-5f;
    got.skinning[0].rows[1][1] += 1e-5f;
    const check::PoseError e = check::compare_poses(got, want);
    CHECK(e.angle == Approx(0.5).epsilon(1e-6));  // the float quaternion's angle
    CHECK(e.angle_joint == 2);
    CHECK(e.translation == Approx(5e-6).epsilon(1e-6));
    CHECK(e.translation_joint == 1);
    CHECK(e.scale == Approx(2e-6).epsilon(0.1));  // 1 + 2e-6 in float: 2.0266e-6
    CHECK(e.scale_joint == 3);
    CHECK(e.model == Approx(2e-5 / 3).epsilon(0.05));
    CHECK(e.model_joint == 3);
    CHECK(e.skinning == Approx(1e-5).epsilon(0.05));
    CHECK(e.skinning_joint == 0);
    // q and −q are the same rotation.
    PoseBatch flipped = want;
    flipped.local[1].rotation = -flipped.local[1].rotation;
    CHECK(check::compare_poses(flipped, want).angle == 0);
    // NaN is the worst, at its joint.
    PoseBatch nan = want;
    nan.local[3].translation.x = std::numeric_limits<float>::quiet_NaN();
    const check::PoseError n = check::compare_poses(nan, want);
    CHECK(n.translation == INFINITY);
    CHECK(n.translation_joint == 3);
    // Other layouts or sizes throw.
    PoseBatch shorter = want;
    shorter.model.pop_back();
    CHECK_THROWS_AS(check::compare_poses(shorter, want), InvalidInput);
    PoseBatch two = want;
    two.first_joint = {0, 2};
    CHECK_THROWS_AS(check::compare_poses(two, want), InvalidInput);
}

TEST_CASE("check: the stated pose and skin bounds, and the crowd extent", "[math][check]") {
    // docs/accuracy.md, "Animation" and "Skinning".
    CHECK(check::pose_bounds.angle == 1e-6);
    CHECK(check::pose_bounds.translation == 1e-6);
    CHECK(check::pose_bounds.matrix == 1e-5);
    CHECK(check::long_chain_bounds.matrix == 2e-5);
    CHECK(check::crowd_bounds.translation == 1e-5);
    CHECK(check::crowd_bounds.matrix == 1e-5);
    CHECK(check::skin_bounds.position == 1e-6);
    CHECK(check::skin_bounds.direction == 2e-6);
    // Quantized keys: 1.51e-4 rad more a rotation; (2·1.51e-4 + 2.7e-5)·depth = 3.29e-4·depth more × extent.
    const check::PoseBounds q = check::quantized_bounds(4);
    CHECK(q.angle == Approx(1.52e-4));
    CHECK(q.translation == Approx(1e-5 + 4 * 3.29e-4));
    CHECK(q.matrix == Approx(1e-5 + 4 * 3.29e-4));
    CHECK(check::quantized_bounds(0).translation == check::crowd_bounds.translation);
    // The extent: the largest joint distance from the origin, at least 1.
    CHECK(check::crowd_extent(std::vector<Mat3x4>{translated(0.5f, 0, 0)}) == 1);
    CHECK(check::crowd_extent(std::vector<Mat3x4>{translated(0.5f, 0, 0), translated(0, 3, 4)}) == 5);
    CHECK(check::crowd_extent({}) == 1);
}

TEST_CASE("check: skinned vertices against their reference", "[math][check]") {
    const glm::vec4 tangent(1, 0, 0, 1);
    // Extent: the largest |coordinate| of the reference's positions, here 4 (the −4 in z).
    const std::vector<SkinnedVertex> want{vertex({1, 2, 0}, {0, 0, 1}, tangent), vertex({0, 1, -4}, {0, 1, 0}, tangent)};
    CHECK(check::vertex_extent(want) == 4);
    std::vector<SkinnedVertex> got = want;
    check::SkinError e = check::compare_skinned(got, want);
    CHECK(e.position == 0);
    CHECK(e.direction == 0);
    CHECK(e.w_mismatches == 0);
    // Vertex 1 moved by (0, 3e-3, 4e-3): 5e-3 / 4; vertex 0's normal turned 0.1 rad about x.
    got[1].position += glm::vec4(0, 3e-3f, 4e-3f, 0);
    got[0].normal = glm::vec4(0, -std::sin(0.1f), std::cos(0.1f), 0);
    got[0].tangent.w = -1;  // the other handedness
    e = check::compare_skinned(got, want);
    CHECK(e.position == Approx(5e-3 / 4).epsilon(1e-3));
    CHECK(e.position_vertex == 1);
    CHECK(e.direction == Approx(0.1).epsilon(1e-5));
    CHECK(e.direction_vertex == 0);
    CHECK(e.w_mismatches == 1);
    // Directions: zero (no tangents) equals zero and is beyond any angle from any other.
    CHECK(check::direction_error(glm::dvec3(0), glm::dvec3(0)) == 0);
    CHECK(check::direction_error(glm::dvec3(0), glm::dvec3(1, 0, 0)) == 4);
    CHECK(check::direction_error(glm::dvec3(0, 2, 0), glm::dvec3(0, 0, 3)) == Approx(M_PI / 2));
    // A NaN normal is the worst; sizes must agree.
    got[1].normal.x = std::numeric_limits<float>::quiet_NaN();
    CHECK(check::compare_skinned(got, want).direction == INFINITY);
    CHECK_THROWS_AS(check::compare_skinned(std::vector<SkinnedVertex>(1), want), InvalidInput);
}
