// The CPU hierarchy (model = parent model · local) and skinning against an independent float64
// recomputation from the sampled local transforms: a 40-level chain, a 1200-joint wide
// skeleton, several roots.
#include "anim/anim_test_util.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

using namespace anim_test;

namespace {

// model[j] in float64 with glm's own matrix functions (not quatvk's multiply / to_mat3x4).
std::vector<glm::dmat4> model_f64(const Skeleton& s, const PoseBatch& p, std::size_t first) {
    std::vector<glm::dmat4> m(s.joint_count());
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
        const Transform& t = p.local[first + j];
        const glm::dmat4 local = glm::translate(glm::dmat4(1), glm::dvec3(t.translation)) *
                                 glm::mat4_cast(glm::normalize(glm::dquat(t.rotation))) *
                                 glm::scale(glm::dmat4(1), glm::dvec3(t.scale));
        m[j] = s.parents[j] < 0 ? local : m[static_cast<std::size_t>(s.parents[j])] * local;
    }
    return m;
}

double max_diff(const Mat3x4& a, const glm::dmat4& b) {
    double d = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(double(a.rows[r][c]) - b[c][r]));
    return d;
}

// Model matrices of every joint of instance 0 vs float64: returns the largest element difference.
double check_model(const Skeleton& s, const Clip& c, float t) {
    const PoseBatch p = sample_one(s, c, t);
    const auto ref = model_f64(s, p, 0);
    double worst = 0;
    for (std::size_t j = 0; j < s.joint_count(); ++j) worst = std::max(worst, max_diff(p.model[j], ref[j]));
    return worst;
}

}  // namespace

TEST_CASE("hierarchy of a 40-level chain matches float64", "[anim][hierarchy]") {
    GeneratorOptions o;
    o.joints = 40;
    Skeleton s = generate_skeleton(o);
    for (std::size_t j = 0; j < 40; ++j) s.parents[j] = static_cast<int>(j) - 1;  // a chain
    s.rest_pose[7].scale = {1.5f, 0.5f, 1.0f};  // non-uniform scale somewhere in the chain
    const Clip c = generate_clip(s, o, 1);
    CHECK(s.depth() == 40);
    // Joint positions stay within about 40 · 0.3 of the root: float rounding grows with depth.
    CHECK(check_model(s, c, 0.7f) < 2e-5);
}

TEST_CASE("hierarchy of a 1200-joint wide skeleton matches float64", "[anim][hierarchy]") {
    GeneratorOptions o;
    o.joints = 1200;
    const Skeleton s = generate_skeleton(o);
    const Clip c = generate_clip(s, o, 2);
    CHECK(s.depth() > 10);
    CHECK(check_model(s, c, 1.3f) < 2e-5);
}

TEST_CASE("hierarchy with several roots matches float64", "[anim][hierarchy]") {
    //   0        3      5
    //   ├─1      └─4
    //   └─2
    Skeleton s;
    s.parents = {-1, 0, 0, -1, 3, -1};
    s.rest_pose.resize(6);
    for (std::size_t j = 0; j < 6; ++j) s.rest_pose[j].translation = {float(j), 1, 0};
    const float h = std::sqrt(0.5f);
    const Clip c = Clip::build("roots", {make_track(3, TrackPath::rotation, Interpolation::linear, {0, 1},
                                                    {0, 0, 0, 1, 0, 0, h, h}),
                                         make_track(4, TrackPath::scale, Interpolation::linear, {0, 1},
                                                    {1, 1, 1, 2, 2, 2})}, 6);
    CHECK(check_model(s, c, 1.0f) < 1e-6);
    const PoseBatch p = sample_one(s, c, 1.0f);
    // Joint 4 = root 3 (at (3,1,0), turned 90° about z) · (4,1,0): at (3,1,0) + Rz(90°)(4,1,0) = (2,5,0).
    CHECK(p.model[4].rows[0][3] == Approx(2.0f).margin(1e-6));
    CHECK(p.model[4].rows[1][3] == Approx(5.0f).margin(1e-6));
    CHECK(p.model[5].rows[0][3] == 5.0f);  // a root without tracks: its rest transform
}

TEST_CASE("skinning is model · inverse bind, identity at the rest pose", "[anim][hierarchy]") {
    GeneratorOptions o;
    o.joints = 30;
    o.inverse_bind = true;
    const Skeleton s = generate_skeleton(o);
    const Clip rest = Clip::build("rest", {}, 30);
    const PoseBatch p = sample_one(s, rest, 0.0f);
    for (std::size_t j = 0; j < 30; ++j) CHECK(matrix_difference(p.skinning[j], Mat3x4{}) < 2e-6);
    // Without inverse binds, skinning = model.
    o.inverse_bind = false;
    const Skeleton plain = generate_skeleton(o);
    const PoseBatch q = sample_one(plain, generate_clip(plain, o, 0), 0.4f);
    for (std::size_t j = 0; j < 30; ++j) CHECK(matrix_difference(q.skinning[j], q.model[j]) == 0.0);
}
