// Clip::build and Skeleton::validate: every invalid input one by one, each error naming the clip,
// track and key (or the joint) that fail.
#include "anim/anim_test_util.hpp"

#include <catch2/catch.hpp>

#include <glm/gtc/type_ptr.hpp>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

constexpr TrackPath R = TrackPath::rotation;
constexpr TrackPath T = TrackPath::translation;
constexpr Interpolation L = Interpolation::linear;

// Builds "walk" with a valid track 0 and the track under test as track 1.
void build_with(Track bad) {
    Clip::build("walk", {make_track(0, T, L, {0, 1}, {0, 0, 0, 1, 1, 1}), std::move(bad)}, 4);
}

}  // namespace

TEST_CASE("Clip::build accepts a valid clip", "[anim][validation]") {
    const Clip c = Clip::build("walk", {make_track(0, T, L, {0.5f, 1}, {0, 0, 0, 1, 1, 1}),
                                        make_track(3, R, Interpolation::step, {0.25f}, {0, 0, 0, 1})}, 4);
    CHECK(c.name == "walk");
    CHECK(c.start_time == 0.25f);
    CHECK(c.end_time == 1.0f);
    CHECK(c.tracks.size() == 2);
    const Clip empty = Clip::build("empty", {}, 4);
    CHECK(empty.duration() == 0.0f);
}

TEST_CASE("Clip::build rejects each invalid track, naming clip, track and key", "[anim][validation]") {
    SECTION("repeated key time") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {0, 0.5f, 0.5f}, std::vector<float>(9, 0))),
                          Contains("clip 'walk'") && Contains("track 1 (joint 1 translation)") &&
                              Contains("key 2") && Contains("strictly increasing"));
    }
    SECTION("decreasing key time") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {0, 1, 0.5f}, std::vector<float>(9, 0))),
                          Contains("track 1") && Contains("key 2"));
    }
    SECTION("NaN key time") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {0, NAN}, std::vector<float>(6, 0))),
                          Contains("track 1") && Contains("key 1: time is not finite"));
    }
    SECTION("infinite key time") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {-INFINITY, 0}, std::vector<float>(6, 0))),
                          Contains("key 0: time is not finite"));
    }
    SECTION("NaN value") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {0, 1, 2}, {0, 0, 0, 0, 0, 0, 0, NAN, 0})),
                          Contains("track 1") && Contains("key 2: value is not finite"));
    }
    SECTION("value count that does not match the keys") {
        CHECK_THROWS_WITH(build_with(make_track(1, T, L, {0, 1}, std::vector<float>(5, 0))),
                          Contains("need 6 values, got 5"));
    }
    SECTION("CUBICSPLINE without three elements per key") {
        CHECK_THROWS_WITH(build_with(make_track(1, R, Interpolation::cubic_spline, {0, 1}, std::vector<float>(8, 1))),
                          Contains("CUBICSPLINE rotation need 24 values, got 8"));
    }
    SECTION("zero rotation key") {
        CHECK_THROWS_WITH(build_with(make_track(1, R, L, {0, 1}, {0, 0, 0, 1, 0, 0, 0, 0})),
                          Contains("track 1 (joint 1 rotation)") && Contains("key 1: rotation is zero"));
    }
    SECTION("joint out of range") {
        CHECK_THROWS_WITH(build_with(make_track(4, T, L, {0}, {0, 0, 0})),
                          Contains("joint 4") && Contains("out of range"));
        CHECK_THROWS_WITH(build_with(make_track(-1, T, L, {0}, {0, 0, 0})), Contains("out of range"));
    }
    SECTION("no keys") {
        CHECK_THROWS_WITH(build_with(make_track(2, T, L, {}, {})), Contains("track 1") && Contains("no keys"));
    }
    SECTION("two tracks for one joint and path") {
        CHECK_THROWS_WITH(build_with(make_track(0, T, L, {0}, {0, 0, 0})),
                          Contains("track 1") && Contains("same joint and path as track 0"));
    }
    SECTION("unknown interpolation") {
        Track t = make_track(1, T, L, {0}, {0, 0, 0});
        t.interpolation = static_cast<Interpolation>(7);
        CHECK_THROWS_WITH(build_with(t), Contains("unknown interpolation"));
    }
}

TEST_CASE("Skeleton::validate and depth", "[anim][validation]") {
    Skeleton s = chain_skeleton(40);
    CHECK_NOTHROW(s.validate());
    CHECK(s.depth() == 40);
    CHECK(chain_skeleton(1).depth() == 1);
    Skeleton roots;  // two roots: 0 ← 1 ← 2 and 3 ← 4
    roots.parents = {-1, 0, 1, -1, 3};
    roots.rest_pose.resize(5);
    CHECK_NOTHROW(roots.validate());
    CHECK(roots.depth() == 3);

    SECTION("parent after the child") {
        s.parents[5] = 7;
        CHECK_THROWS_WITH(s.validate(), Contains("joint 5") && Contains("parent-before-child"));
    }
    SECTION("parent of itself") {
        s.parents[5] = 5;
        CHECK_THROWS_WITH(s.validate(), Contains("joint 5"));
    }
    SECTION("parent below −1") {
        s.parents[2] = -2;
        CHECK_THROWS_WITH(s.validate(), Contains("joint 2"));
    }
    SECTION("rest pose count") {
        s.rest_pose.pop_back();
        CHECK_THROWS_WITH(s.validate(), Contains("40 parents but 39 rest transforms"));
    }
    SECTION("inverse bind count") {
        s.inverse_bind.resize(3);
        CHECK_THROWS_WITH(s.validate(), Contains("3 inverse bind matrices"));
    }
    SECTION("names count") {
        s.joint_names = {"a"};
        CHECK_THROWS_WITH(s.validate(), Contains("1 names"));
    }
    SECTION("NaN rest translation") {
        s.rest_pose[9].translation.y = NAN;
        CHECK_THROWS_WITH(s.validate(), Contains("joint 9: rest translation is not finite"));
    }
    SECTION("zero rest rotation") {
        s.rest_pose[3].rotation = glm::quat(0, 0, 0, 0);
        CHECK_THROWS_WITH(s.validate(), Contains("joint 3: rest rotation is zero"));
    }
    SECTION("no joints") {
        CHECK_THROWS_WITH(Skeleton{}.validate(), Contains("no joints"));
    }
}

TEST_CASE("the generator is deterministic and valid", "[anim][generator]") {
    GeneratorOptions o;
    o.joints = 64;
    const Skeleton a = generate_skeleton(o), b = generate_skeleton(o);
    CHECK(a.parents == b.parents);
    CHECK_NOTHROW(a.validate());
    CHECK(a.depth() >= 5);
    CHECK(a.depth() <= 20);
    const Clip c = generate_clip(a, o, 3);
    CHECK(c.tracks.size() == 65);
    CHECK(c.tracks[0].times.size() == 61);  // 2 s at 30 keys/s
    CHECK(c.start_time == 0.0f);
    CHECK(c.end_time == 2.0f);
    CrowdOptions co;
    co.instances = 10;
    const Crowd crowd = generate_crowd(co);
    CHECK(crowd.instances.size() == 10);
    CHECK(crowd.set.clips.size() == 4);
}

TEST_CASE("generator: full TRS gives every joint LINEAR rotation, translation and scale tracks", "[anim][generator]") {
    GeneratorOptions o;
    o.seed = 3;
    const Skeleton sk = generate_skeleton(o);
    const Clip rotations = generate_clip(sk, o, 1);
    o.motion = JointMotion::full_trs;
    const Clip trs = generate_clip(sk, o, 1);
    CHECK(rotations.tracks.size() == 65);
    REQUIRE(trs.tracks.size() == 3 * 64);
    std::vector<int> seen(3 * 64, 0);
    for (const Track& t : trs.tracks) {
        ++seen[std::size_t(t.joint) * 3 + std::size_t(t.path)];
        CHECK(t.interpolation == Interpolation::linear);
        CHECK(t.times == rotations.tracks[0].times);  // one grid clip
        const std::size_t comps = t.path == TrackPath::rotation ? 4 : 3, keys = t.times.size();
        // Loops: the last key is the first.
        for (std::size_t e = 0; e < comps; ++e) CHECK(t.values[(keys - 1) * comps + e] == Approx(t.values[e]).margin(1e-6));
        if (t.path == TrackPath::scale) {
            float lo = 2, hi = 0;
            for (float v : t.values) lo = std::min(lo, v), hi = std::max(hi, v);
            CHECK(lo >= 0.9f);
            CHECK(hi <= 1.1f);
            CHECK(hi - lo > 0.02f);  // it moves
        }
        if (t.path == TrackPath::translation && t.joint > 0) {
            const glm::vec3 rest = sk.rest_pose[std::size_t(t.joint)].translation;
            double moved = 0;
            for (std::size_t k = 0; k < keys; ++k)
                moved = std::max(moved, double(glm::distance(glm::make_vec3(&t.values[3 * k]), rest)));
            CHECK(moved > 0.0);
            CHECK(moved <= 0.1 * std::sqrt(3.0) * glm::length(rest) + 1e-6);
        }
    }
    for (int n : seen) CHECK(n == 1);
    // The rotation tracks are those of JointMotion::rotations; the same options, the same clip.
    for (std::size_t j = 0; j < 64; ++j) CHECK(trs.tracks[j].values == rotations.tracks[j].values);
    const Clip again = generate_clip(sk, o, 1);
    for (std::size_t t = 0; t < trs.tracks.size(); ++t) CHECK(again.tracks[t].values == trs.tracks[t].values);
}
