// The CPU reference sampler against hand-computed values: STEP, LINEAR, CUBICSPLINE, one key,
// no track, clips that do not start at 0, clamp/loop, shortest path (sign flips and BoxAnimated's
// dot of −4.5e-11).
#include "anim/anim_test_util.hpp"

#include <catch2/catch.hpp>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

constexpr TrackPath R = TrackPath::rotation;
constexpr TrackPath T = TrackPath::translation;
constexpr TrackPath S = TrackPath::scale;

glm::vec3 translation_at(const Clip& c, float t) { return sample_one(chain_skeleton(1), c, t).local[0].translation; }
glm::quat rotation_at(const Clip& c, float t) { return sample_one(chain_skeleton(1), c, t).local[0].rotation; }

}  // namespace

TEST_CASE("STEP holds each key until the next", "[anim][sampling]") {
    const Clip c = Clip::build("step", {make_track(0, T, Interpolation::step, {1, 2, 3}, {1, 0, 0, 2, 0, 0, 3, 0, 0})}, 1);
    CHECK(translation_at(c, 0.0f).x == 1.0f);   // before the first key: held (after clamping to 1)
    CHECK(translation_at(c, 1.5f).x == 1.0f);
    CHECK(translation_at(c, 2.0f).x == 2.0f);   // exactly on a key: that key
    CHECK(translation_at(c, 2.999f).x == 2.0f);
    CHECK(translation_at(c, 3.0f).x == 3.0f);
    CHECK(translation_at(c, 9.0f).x == 3.0f);
}

TEST_CASE("LINEAR lerps translations and scales", "[anim][sampling]") {
    const Clip c = Clip::build("lin", {make_track(0, T, Interpolation::linear, {0, 1}, {0, 0, 0, 2, 4, 6}),
                                       make_track(0, S, Interpolation::linear, {0, 1}, {1, 1, 1, 3, 1, 1})}, 1);
    const PoseBatch p = sample_one(chain_skeleton(1), c, 0.25f);
    CHECK(p.local[0].translation.x == Approx(0.5f).margin(1e-7));
    CHECK(p.local[0].translation.y == Approx(1.0f).margin(1e-7));
    CHECK(p.local[0].translation.z == Approx(1.5f).margin(1e-7));
    CHECK(p.local[0].scale.x == Approx(1.5f).margin(1e-7));
    // The model matrix is [R·S | T] (rest rotation: identity).
    CHECK(p.model[0].rows[0][0] == Approx(1.5f).margin(1e-7));
    CHECK(p.model[0].rows[1][3] == Approx(1.0f).margin(1e-7));
}

TEST_CASE("LINEAR slerps rotations at constant angular speed", "[anim][sampling]") {
    const float s = std::sin(0.25f * 3.14159265f), co = std::cos(0.25f * 3.14159265f);  // 90° about z
    const Clip c = Clip::build("rot", {make_track(0, R, Interpolation::linear, {0, 1}, {0, 0, 0, 1, 0, 0, s, co})}, 1);
    for (float u : {0.0f, 0.1f, 0.5f, 0.9f, 1.0f}) {
        const double half = 0.5 * u * 3.14159265358979 / 2;
        const glm::quat expected = quat_xyzw(0, 0, float(std::sin(half)), float(std::cos(half)));
        CHECK(angle_between(rotation_at(c, u), expected) < 1e-6);
    }
}

TEST_CASE("CUBICSPLINE is glTF's Hermite with tangents times the key interval", "[anim][sampling]") {
    // Keys at 0 and 2 (interval 2), x: value 0 → 1, out-tangent of key 0 = 1, in-tangent of key 1 = 0.
    // u = 0.5: h00 = .5, h10 = .125, h01 = .5, h11 = −.125 → 0 + .125·2·1 + .5·1 + 0 = 0.75.
    // Per key: in-tangent, value, out-tangent.
    const Clip c = Clip::build("cubic", {make_track(0, T, Interpolation::cubic_spline, {0, 2},
                                                    {0, 0, 0, 0, 0, 0, 1, 0, 0,  /* key 0 */
                                                     0, 0, 0, 1, 0, 0, 9, 9, 9 /* key 1 */})}, 1);
    CHECK(translation_at(c, 1.0f).x == Approx(0.75f).margin(1e-6));
    // u = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625 → 0.28125 + 0.15625 = 0.4375.
    CHECK(translation_at(c, 0.5f).x == Approx(0.4375f).margin(1e-6));
    CHECK(translation_at(c, 2.0f).x == 1.0f);  // at / after the last key: its value, not a tangent
    CHECK(translation_at(c, -1.0f).x == 0.0f);
}

TEST_CASE("CUBICSPLINE rotations are normalized after the Hermite", "[anim][sampling]") {
    const float h = std::sqrt(0.5f);
    // Value keys identity and 90° about z, zero tangents: at u = .5 the Hermite gives the plain
    // average (0, 0, h/2, (1+h)/2), not unit length; normalized it is the 45° rotation.
    const Clip c = Clip::build("cubic_rot", {make_track(0, R, Interpolation::cubic_spline, {0, 1},
                                                        {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                                                         0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0})}, 1);
    const glm::quat q = rotation_at(c, 0.5f);
    CHECK(glm::length(q) == Approx(1.0f).margin(1e-6));
    CHECK(angle_between(q, quat_xyzw(0, 0, std::sin(3.14159265f / 8), std::cos(3.14159265f / 8))) < 1e-6);
}

TEST_CASE("a track with one key is constant, a joint without a track keeps its rest value", "[anim][sampling]") {
    Skeleton s = chain_skeleton(2);
    s.rest_pose[1].translation = {0, 2, 0};
    s.rest_pose[1].scale = {3, 3, 3};
    const Clip c = Clip::build("one", {make_track(0, T, Interpolation::linear, {0.5f}, {7, 8, 9}),
                                       make_track(1, R, Interpolation::linear, {0, 1}, {0, 0, 0, 1, 0, 0, 1, 0})}, 2);
    for (float t : {-1.0f, 0.5f, 0.75f, 3.0f}) {
        const PoseBatch p = sample_one(s, c, t);
        CHECK(p.local[0].translation == glm::vec3(7, 8, 9));
        CHECK(p.local[1].translation == glm::vec3(0, 2, 0));
        CHECK(p.local[1].scale == glm::vec3(3, 3, 3));
    }
}

TEST_CASE("a track whose keys start after the clip starts holds its first key", "[anim][sampling]") {
    // BoxAnimated's layout: rotation keys 1.25–2.5 s in a 0–3.708 s clip.
    const Clip c = Clip::build("box", {make_track(0, T, Interpolation::linear, {0, 3.708f}, {0, 0, 0, 1, 0, 0}),
                                       make_track(0, R, Interpolation::linear, {1.25f, 2.5f},
                                                  {0, 0, 0, 1, 0, 0, 1, 0})}, 1);
    CHECK(c.start_time == 0.0f);
    CHECK(c.end_time == 3.708f);
    CHECK(angle_between(rotation_at(c, 0.0f), quat_xyzw(0, 0, 0, 1)) == 0.0);
    CHECK(angle_between(rotation_at(c, 1.0f), quat_xyzw(0, 0, 0, 1)) == 0.0);
    CHECK(angle_between(rotation_at(c, 3.0f), quat_xyzw(0, 0, 1, 0)) < 1e-7);
}

TEST_CASE("clip_time clamps or loops into a clip that does not start at 0", "[anim][sampling]") {
    const Clip c = Clip::build("late", {make_track(0, T, Interpolation::linear, {1, 3}, {0, 0, 0, 2, 0, 0})}, 1);
    CHECK(c.start_time == 1.0f);
    CHECK(c.duration() == 2.0f);
    CHECK(clip_time(c, 0.0f, WrapMode::clamp) == 1.0f);
    CHECK(clip_time(c, 2.5f, WrapMode::clamp) == 2.5f);
    CHECK(clip_time(c, 7.0f, WrapMode::clamp) == 3.0f);
    CHECK(clip_time(c, 3.5f, WrapMode::loop) == 1.5f);
    CHECK(clip_time(c, 0.5f, WrapMode::loop) == 2.5f);
    CHECK(clip_time(c, -1.0f, WrapMode::loop) == 1.0f);
    CHECK(clip_time(c, 12.25f, WrapMode::loop) == 2.25f);
    CHECK(clip_time(c, INFINITY, WrapMode::clamp) == 3.0f);
    CHECK_THROWS_AS(clip_time(c, NAN, WrapMode::clamp), quatvk::InvalidInput);
    CHECK_THROWS_AS(clip_time(c, INFINITY, WrapMode::loop), quatvk::InvalidInput);
    // Sampling uses the wrapped time: t = 3.5 looping is t = 1.5 → x = 0.5.
    CHECK(sample_one(chain_skeleton(1), c, 3.5f, WrapMode::loop).local[0].translation.x == Approx(0.5f));
    // A clip of one instant: every time samples it.
    const Clip one = Clip::build("instant", {make_track(0, T, Interpolation::linear, {2}, {5, 0, 0})}, 1);
    CHECK(clip_time(one, 9.0f, WrapMode::loop) == 2.0f);
}

TEST_CASE("LINEAR rotations take the shortest path when keys flip sign", "[anim][sampling]") {
    // AnimatedTriangle's last interval: 270° → 360° about z, stored (0,0,.707,−.707) → (0,0,0,1):
    // dot = −0.707, so the path continues the spin (+45° at u = .5: 315° in all), not 225° back.
    const Clip c = Clip::build("tri", {make_track(0, R, Interpolation::linear, {0, 1},
                                                  {0, 0, 0.707f, -0.707f, 0, 0, 0, 1})}, 1);
    const double a = 315.0 / 2 * 3.14159265358979 / 180;
    CHECK(angle_between(rotation_at(c, 0.5f), quat_xyzw(0, 0, float(std::sin(a)), float(std::cos(a)))) < 1e-6);
}

TEST_CASE("BoxAnimated's 180° turn: the path follows the sign of a dot of −4.5e-11", "[anim][sampling]") {
    // Keys (−0,−0,−0,−1) → (1,0,0,4.49e-11): dot = −4.49e-11 < 0, so the second key is negated
    // and the turn at u = .5 is +90° about x: ±(0.7071, 0, 0, 0.7071). A sampler that treats
    // |dot| < ε as "no flip" turns the other way: ±(0.7071, 0, 0, −0.7071).
    const Clip c = Clip::build("box180", {make_track(0, R, Interpolation::linear, {1.25f, 2.5f},
                                                     {-0.0f, -0.0f, -0.0f, -1.0f, 1.0f, 0.0f, 0.0f, 4.49e-11f})}, 1);
    const glm::quat q = rotation_at(c, 1.875f);
    const float h = std::sqrt(0.5f);
    CHECK(angle_between(q, quat_xyzw(h, 0, 0, h)) < 1e-6);
    CHECK(q.x * q.w > 0.0f);  // +90° about x
    const glm::quat q1 = rotation_at(c, 1.5625f);  // u = .25: +45° about x
    CHECK(angle_between(q1, quat_xyzw(std::sin(3.14159265f / 8), 0, 0, std::cos(3.14159265f / 8))) < 1e-6);
}

TEST_CASE("rotation keys are normalized when the clip is built", "[anim][validation]") {
    const Clip c = Clip::build("norm", {make_track(0, R, Interpolation::linear, {0, 1},
                                                   {0, 0, 0.707f, 0.707f, 0, 0, 0, 2})}, 1);
    const auto& v = c.tracks[0].values;
    CHECK(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]) == Approx(1.0f).margin(1e-7));
    CHECK(v[7] == 1.0f);
    CHECK(c.tracks[0].times == std::vector<float>{0, 1});
}

TEST_CASE("sample_cpu rejects bad batches", "[anim][validation]") {
    AnimationSet set;
    set.skeletons.push_back(chain_skeleton(2));
    set.clips.push_back(Clip::build("c", {make_track(1, T, Interpolation::linear, {0, 1}, {0, 0, 0, 1, 1, 1})}, 2));
    std::vector<Instance> in{{0, 0, 0.5f, WrapMode::clamp}};
    CHECK_NOTHROW(sample_cpu(set, in));
    const PoseBatch none = sample_cpu(set, std::span<const Instance>());  // empty batch: empty pose
    CHECK(none.first_joint.empty());
    CHECK(none.model.empty());
    in[0].clip = 1;
    CHECK_THROWS_WITH(sample_cpu(set, in), Contains("instance 0") && Contains("clip 1 out of range"));
    in[0] = {3, 0, 0.5f, WrapMode::clamp};
    CHECK_THROWS_WITH(sample_cpu(set, in), Contains("skeleton 3 out of range"));
    in[0] = {0, 0, NAN, WrapMode::loop};
    CHECK_THROWS_WITH(sample_cpu(set, in), Contains("NaN"));
    set.skeletons[0] = chain_skeleton(1);  // the clip animates joint 1: not in this skeleton
    in[0] = {0, 0, 0.5f, WrapMode::clamp};
    CHECK_THROWS_WITH(sample_cpu(set, in), Contains("animates joint 1"));
}
