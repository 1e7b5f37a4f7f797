// The CPU reference of the skin cache (quatvk/mesh.hpp skin_cpu) on hand-computed cases, and
// Mesh::validate's messages.
#include <quatvk/animation.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using namespace quatvk::anim;
using quatvk::Mat3x4;

constexpr double kPi = std::numbers::pi;

// [R | t] of a rotation of `degrees` about `axis` through `pivot`: p ↦ R(p − pivot) + pivot + t.
Mat3x4 rotation_about(glm::dvec3 axis, double degrees, glm::dvec3 pivot = glm::dvec3(0), glm::dvec3 t = glm::dvec3(0)) {
    const glm::dmat3 r = quatvk::axis_rotation_matrix(axis, degrees * kPi / 180);
    const glm::dvec3 translation = pivot - r * pivot + t;
    Mat3x4 m;
    for (int row = 0; row < 3; ++row) {
        for (int c = 0; c < 3; ++c) m.rows[row][c] = float(r[c][row]);
        m.rows[row][3] = float(translation[row]);
    }
    return m;
}

Mesh one_vertex(glm::vec3 p, glm::vec3 n, glm::uvec4 joints, glm::vec4 weights) {
    Mesh m;
    m.name = "test";
    m.skinned = true;
    m.file_normals = true;
    m.positions = {p};
    m.normals = {n};
    m.joints = {joints};
    m.weights = {weights};
    return m;
}

SkinnedVertex skin_one(const Mesh& mesh, std::span<const Mat3x4> skinning, SkinningMethod method,
                       std::size_t* fallbacks = nullptr) {
    SkinnedVertex out;
    const SkinStats stats = skin_cpu(mesh, skinning, {}, method, {&out, 1});
    if (fallbacks) *fallbacks = stats.rigid_fallbacks;
    return out;
}

void check_vec(const glm::vec4& got, glm::dvec3 want, double margin) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y << ", " << want.z << ")");
    CHECK(got.x == Approx(want.x).margin(margin));
    CHECK(got.y == Approx(want.y).margin(margin));
    CHECK(got.z == Approx(want.z).margin(margin));
}

// Float rounding of a few products on coordinates of order 1 (hand-computed references are exact).
constexpr double kMargin = 1e-6;

}  // namespace

TEST_CASE("skin_cpu: a 2-joint chain bent 90 degrees at the elbow, LBS and DQS by hand", "[anim][skin]") {
    // Joint 0 fixed, joint 1 turned 90° about z through the elbow (1, 0, 0).
    const Mat3x4 skinning[2] = {Mat3x4{}, rotation_about({0, 0, 1}, 90, {1, 0, 0})};
    SECTION("a vertex on joint 1 alone follows it") {
        for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
            const SkinnedVertex v = skin_one(one_vertex({2, 0, 0}, {0, 1, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}), skinning, method);
            check_vec(v.position, {1, 1, 0}, kMargin);
            check_vec(v.normal, {-1, 0, 0}, kMargin);
            CHECK(v.position.w == 1);
            CHECK(v.normal.w == 0);
        }
    }
    SECTION("50/50 at (1.5, 0, 0): LBS averages the points, DQS turns 45 degrees about the elbow") {
        const Mesh mesh = one_vertex({1.5f, 0, 0}, {0, 1, 0}, {0, 1, 0, 0}, {0.5f, 0.5f, 0, 0});
        // LBS: ½(1.5, 0, 0) + ½(1, 0.5, 0); the normal by the cofactor of ½(I + Rz(90°)), a
        // scaled Rz(45°).
        const SkinnedVertex l = skin_one(mesh, skinning, SkinningMethod::lbs);
        check_vec(l.position, {1.25, 0.25, 0}, kMargin);
        check_vec(l.normal, {-std::sqrt(0.5), std::sqrt(0.5), 0}, kMargin);
        // DQS: the blend of the identity and a 90° screw about the elbow's axis is a 45° one.
        const SkinnedVertex d = skin_one(mesh, skinning, SkinningMethod::dqs);
        check_vec(d.position, {1 + 0.5 * std::sqrt(0.5), 0.5 * std::sqrt(0.5), 0}, kMargin);
        check_vec(d.normal, {-std::sqrt(0.5), std::sqrt(0.5), 0}, kMargin);
    }
}

TEST_CASE("skin_cpu: a morph target at weight 1/2, by hand", "[anim][skin]") {
    Mesh mesh;
    mesh.name = "morph";
    mesh.positions = {{1, 0, 0}};
    mesh.normals = {{0, 0, 1}};
    mesh.tangents = {{1, 0, 0, -1}};
    MorphTarget t;
    t.positions = {{0, 2, 0}};
    t.normals = {{2, 0, 0}};
    t.tangents = {{0, 2, 0}};
    mesh.targets = {t};
    mesh.default_weights = {0.5f};
    mesh.validate(0);
    SkinnedVertex v;
    SECTION("the mesh's default weights, unskinned: morphed only, normal and tangent normalized") {
        skin_cpu(mesh, {}, {}, SkinningMethod::lbs, {&v, 1});
        check_vec(v.position, {1, 1, 0}, kMargin);
        check_vec(v.normal, {std::sqrt(0.5), 0, std::sqrt(0.5)}, kMargin);
        check_vec(v.tangent, {std::sqrt(0.5), std::sqrt(0.5), 0}, kMargin);
        CHECK(v.tangent.w == -1);  // handedness kept
        // DQS on an unskinned mesh is the same morph (nothing to skin).
        SkinnedVertex d;
        CHECK(skin_cpu(mesh, {}, {}, SkinningMethod::dqs, {&d, 1}).rigid_fallbacks == 0);
        CHECK(d.position == v.position);
    }
    SECTION("the caller's weights replace the defaults") {
        const float w = 0.25f;
        skin_cpu(mesh, {}, {&w, 1}, SkinningMethod::lbs, {&v, 1});
        check_vec(v.position, {1, 0.5, 0}, kMargin);
    }
    SECTION("morphed, then skinned") {
        mesh.skinned = true;
        mesh.joints = {{0, 0, 0, 0}};
        mesh.weights = {{1, 0, 0, 0}};
        const Mat3x4 m = rotation_about({0, 0, 1}, 90, {0, 0, 0}, {0, 0, 3});
        skin_cpu(mesh, {&m, 1}, {}, SkinningMethod::dqs, {&v, 1});
        check_vec(v.position, {-1, 1, 3}, kMargin);  // Rz(90°)(1, 1, 0) + (0, 0, 3)
    }
    SECTION("wrong counts are refused") {
        const float two[2] = {0.5f, 0.5f};
        CHECK_THROWS_WITH(skin_cpu(mesh, {}, two, SkinningMethod::lbs, {&v, 1}),
                          Catch::Contains("2 morph weights for 1 targets"));
        SkinnedVertex none[2];
        CHECK_THROWS_WITH(skin_cpu(mesh, {}, {}, SkinningMethod::lbs, none), Catch::Contains("2 output vertices for 1"));
    }
}

TEST_CASE("skin_cpu: DQS of equal rigid joints equals LBS", "[anim][skin]") {
    const Mat3x4 m = rotation_about({1, 2, 3}, 73, {0.5, -1, 2}, {0.25, 0.5, -0.75});
    const Mat3x4 skinning[3] = {m, m, m};
    const Mesh mesh = one_vertex({0.3f, -0.7f, 1.1f}, glm::normalize(glm::vec3(1, 1, 0)), {0, 1, 2, 0}, {0.2f, 0.3f, 0.5f, 0});
    const SkinnedVertex l = skin_one(mesh, skinning, SkinningMethod::lbs);
    const SkinnedVertex d = skin_one(mesh, skinning, SkinningMethod::dqs);
    // Both are M·p: LBS sums the weights (1) times M, DQS blends three equal dual quaternions.
    // Float rounding of the quaternion conversion on coordinates of order 3.
    check_vec(d.position, glm::dvec3(l.position), 2e-6);
    check_vec(d.normal, glm::dvec3(l.normal), 2e-6);
}

TEST_CASE("skin_cpu: the candy wrapper, a 170 degree twist", "[anim][skin]") {
    // Joint 1 twists 170° about the cylinder's axis x; a vertex at radius r, weighted 50/50.
    const double r = 2;
    const Mat3x4 skinning[2] = {Mat3x4{}, rotation_about({1, 0, 0}, 170)};
    const Mesh mesh = one_vertex({0.5f, float(r), 0}, {0, 1, 0}, {0, 1, 0, 0}, {0.5f, 0.5f, 0, 0});
    const SkinnedVertex l = skin_one(mesh, skinning, SkinningMethod::lbs);
    const SkinnedVertex d = skin_one(mesh, skinning, SkinningMethod::dqs);
    auto radius = [](const SkinnedVertex& v) { return std::hypot(double(v.position.y), double(v.position.z)); };
    // LBS: ½(p + Rx(170°)p) has radius r·|cos 85°| ≈ 0.0872 r; DQS turns it 85°, radius r.
    CHECK(radius(l) == Approx(r * std::abs(std::cos(85 * kPi / 180))).margin(1e-6));
    CHECK(radius(l) / r == Approx(0.0872).margin(1e-4));
    CHECK(radius(d) == Approx(r).margin(1e-6));
    check_vec(d.position, {0.5, r * std::cos(85 * kPi / 180), r * std::sin(85 * kPi / 180)}, kMargin);
    CHECK(d.position.x == Approx(0.5).margin(kMargin));  // along the axis: unmoved
}

TEST_CASE("skin_cpu: DQS aligns antipodal quaternions to the largest influence", "[anim][skin]") {
    // Rz(+170°) and Rz(−170°): quat_from_matrix gives both w ≥ 0, (0,0,±sin 85°, cos 85°), whose
    // dot product is cos 170° < 0. Without alignment their blend would turn the short way round
    // through 0°; aligned, −q2 (the same rotation, −170° = 190°) blends with q1 towards 180°.
    const Mat3x4 skinning[2] = {rotation_about({0, 0, 1}, 170), rotation_about({0, 0, 1}, -170)};
    SECTION("50/50: 180 degrees, whichever influence is the pivot") {
        const SkinnedVertex a = skin_one(one_vertex({1, 0, 0}, {1, 0, 0}, {0, 1, 0, 0}, {0.5f, 0.5f, 0, 0}), skinning,
                                         SkinningMethod::dqs);
        const SkinnedVertex b = skin_one(one_vertex({1, 0, 0}, {1, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}), skinning,
                                         SkinningMethod::dqs);
        check_vec(a.position, {-1, 0, 0}, kMargin);
        check_vec(b.position, {-1, 0, 0}, kMargin);
        check_vec(a.normal, {-1, 0, 0}, kMargin);
    }
    SECTION("0.6/0.4: the pivot's sign is kept, the result the same either way round") {
        // Blended real part ∝ (0, 0, sin 85°, 0.6 cos 85° − 0.4 cos 85°) (pivot q1), a rotation
        // about z by 2·atan2(sin 85°, 0.2 cos 85°).
        const double angle = 2 * std::atan2(std::sin(85 * kPi / 180), 0.2 * std::cos(85 * kPi / 180));
        const SkinnedVertex a = skin_one(one_vertex({1, 0, 0}, {1, 0, 0}, {0, 1, 0, 0}, {0.6f, 0.4f, 0, 0}), skinning,
                                         SkinningMethod::dqs);
        // The same influences listed the other way round (pivot now at index 1).
        const SkinnedVertex b = skin_one(one_vertex({1, 0, 0}, {1, 0, 0}, {1, 0, 0, 0}, {0.4f, 0.6f, 0, 0}), skinning,
                                         SkinningMethod::dqs);
        check_vec(a.position, {std::cos(angle), std::sin(angle), 0}, kMargin);
        check_vec(b.position, {std::cos(angle), std::sin(angle), 0}, kMargin);
    }
}

TEST_CASE("skin_cpu: a non-rigid influence falls back to LBS and is counted", "[anim][skin]") {
    Mat3x4 scaled = rotation_about({0, 1, 0}, 30);
    for (int c = 0; c < 3; ++c) scaled.rows[0][c] *= 2.0f;  // a non-uniform scale: not a rotation
    Mat3x4 mirror;
    mirror.rows[2][2] = -1;  // R·Rᵀ = I, det −1: not rigid either
    Mat3x4 near_rigid = rotation_about({0, 1, 0}, 30);
    near_rigid.rows[0][0] += 5e-5f;  // within kRigidTolerance (1e-4) of a rotation
    const Mat3x4 skinning[4] = {Mat3x4{}, scaled, mirror, near_rigid};
    Mesh mesh;
    mesh.name = "fallback";
    mesh.skinned = true;
    mesh.positions = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    mesh.joints = {{0, 1, 0, 0}, {0, 2, 0, 0}, {0, 1, 0, 0}, {0, 3, 0, 0}};
    // Vertex 2 has weight 0 on the scaled joint: that joint is not read, so it does not fall back.
    mesh.weights = {{0.5f, 0.5f, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}};
    mesh.validate(4);
    std::vector<SkinnedVertex> l(4), d(4);
    CHECK(skin_cpu(mesh, skinning, {}, SkinningMethod::lbs, l).rigid_fallbacks == 0);
    const SkinStats stats = skin_cpu(mesh, skinning, {}, SkinningMethod::dqs, d);
    CHECK(stats.vertices == 4);
    CHECK(stats.rigid_fallbacks == 2);
    CHECK(d[0].position == l[0].position);
    CHECK(d[0].normal == l[0].normal);
    CHECK(d[1].position == l[1].position);
    // The scaled joint's LBS by hand: ½(1, 2, 3) + ½(2·(Ry(30°)p).x, (Ry p).y, (Ry p).z).
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    check_vec(l[0].position, {0.5 * 1 + 0.5 * 2 * (c * 1 + s * 3), 2, 0.5 * 3 + 0.5 * (-s * 1 + c * 3)}, 2e-6);
    check_vec(d[2].position, {1, 2, 3}, 0);
}

TEST_CASE("skin_cpu: eight influences (JOINTS_1, WEIGHTS_1), by hand", "[anim][skin]") {
    // Joint i translates by (i, 0, 0) and turns by 0°: both methods give p + Σ a_i t_i / Σ a_i
    // (LBS with weights summing to 1; DQS's sum of translations over its real part's norm).
    std::vector<Mat3x4> skinning(8);
    for (int i = 0; i < 8; ++i) skinning[std::size_t(i)].rows[0][3] = float(i);
    Mesh mesh = one_vertex({1, 1, 1}, {0, 1, 0}, {0, 1, 2, 3}, {0.05f, 0.1f, 0.15f, 0.2f});
    mesh.joints1 = {{4, 5, 6, 7}};
    mesh.weights1 = {{0.05f, 0.1f, 0.15f, 0.2f}};
    mesh.validate(8);
    CHECK(mesh.influences() == 8);
    const double x = 0.05 * 0 + 0.1 * 1 + 0.15 * 2 + 0.2 * 3 + 0.05 * 4 + 0.1 * 5 + 0.15 * 6 + 0.2 * 7;
    for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
        const SkinnedVertex v = skin_one(mesh, skinning, method);
        check_vec(v.position, {1 + x, 1, 1}, 2e-6);
        check_vec(v.normal, {0, 1, 0}, kMargin);
    }
}

TEST_CASE("skin_cpu: LBS uses the influence weights as given", "[anim][skin]") {
    const Mat3x4 identity[1] = {Mat3x4{}};
    const Mesh mesh = one_vertex({2, 4, 6}, {0, 1, 0}, {0, 0, 0, 0}, {0.25f, 0.25f, 0, 0});
    check_vec(skin_one(mesh, identity, SkinningMethod::lbs).position, {1, 2, 3}, kMargin);  // Σ a = ½
    check_vec(skin_one(mesh, identity, SkinningMethod::dqs).position, {2, 4, 6}, kMargin);  // normalized by |real|
    SkinnedVertex v;
    CHECK_THROWS_WITH(skin_cpu(one_vertex({0, 0, 0}, {0, 1, 0}, {3, 0, 0, 0}, {1, 0, 0, 0}), identity, {},
                               SkinningMethod::lbs, {&v, 1}),
                      Catch::Contains("vertex 0 names joint 3 (1 skinning matrices)"));
}

TEST_CASE("Mesh::validate names the attribute and the vertex", "[anim][skin]") {
    Mesh m = one_vertex({0, 0, 0}, {0, 1, 0}, {0, 1, 0, 0}, {0.5f, 0.5f, 0, 0});
    m.name = "Cylinder";
    m.mesh = 0;
    m.primitive = 0;
    m.positions.resize(13);
    m.normals.resize(13, glm::vec3(0, 1, 0));
    m.joints.resize(13, glm::uvec4(0));
    m.weights.resize(13, glm::vec4(1, 0, 0, 0));
    REQUIRE_NOTHROW(m.validate(2));
    SECTION("weights summing to 0") {
        m.weights[12] = glm::vec4(0);
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: WEIGHTS_0 of vertex 12 sums to 0");
    }
    SECTION("a joint out of range") {
        m.joints[3].y = 2;
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: JOINTS_0 of vertex 3 names joint 2 (the skeleton has 2)");
    }
    SECTION("a negative or NaN weight") {
        m.weights[5].z = -0.5f;
        CHECK_THROWS_WITH(m.validate(2), Catch::StartsWith("mesh 'Cylinder' primitive 0: WEIGHTS_0 of vertex 5 has weight -0.5"));
        m.weights[5].z = std::nanf("");
        CHECK_THROWS_WITH(m.validate(2), Catch::Contains("WEIGHTS_0 of vertex 5 has weight nan"));
    }
    SECTION("JOINTS_1 out of range") {
        m.joints1.assign(13, glm::uvec4(0));
        m.weights1.assign(13, glm::vec4(0));
        m.joints1[7].w = 9;
        CHECK_THROWS_WITH(m.validate(2), Catch::Contains("JOINTS_1 of vertex 7 names joint 9"));
    }
    SECTION("a NaN morph delta") {
        MorphTarget t;
        t.normals.assign(13, glm::vec3(0));
        t.normals[4].y = std::nanf("");
        m.targets = {t};
        m.default_weights = {0};
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: morph target 0 NORMAL delta of vertex 4 is not finite");
    }
    SECTION("a target count that differs from the default weights") {
        m.targets.resize(2);
        m.default_weights = {0.5f};
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: 2 morph targets but 1 default weights");
    }
    SECTION("counts that differ") {
        m.weights.pop_back();
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: WEIGHTS_0 has 12 elements for 13 vertices");
    }
    SECTION("an index out of range") {
        m.indices = {0, 1, 13};
        CHECK_THROWS_WITH(m.validate(2), "mesh 'Cylinder' primitive 0: index 2 is 13 (13 vertices)");
    }
    CHECK(parse_skinning_method("dqs") == SkinningMethod::dqs);
    CHECK(skinning_method_name(SkinningMethod::lbs) == "lbs");
    CHECK_THROWS_WITH(parse_skinning_method("slerp"), "unknown skinning method 'slerp' (known: lbs, dqs)");
}
