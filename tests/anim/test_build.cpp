// anim::build (pure CPU, no device): validation, level order, track packing for every
// interpolation kind, the grid layout, the slerp series length per key rate, pipeline features;
// the .qvk file round trip and its errors; and, with a device, that a loaded set samples the same
// bits as the set it was built from.
#include "anim/set_access.hpp"
#include "anim/anim_test_util.hpp"
#include "device_skip.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>

#include <catch2/catch.hpp>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace anim_test;
using Catch::Matchers::Contains;

namespace {

std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f); }

// Joint 0 the root, 1 and 2 its children, 3 a child of 1 (depths 0, 1, 1, 2).
Skeleton small_tree() {
    Skeleton s;
    s.parents = {-1, 0, 0, 1};
    s.rest_pose.resize(4);
    s.rest_pose[1].translation = glm::vec3(1, 2, 3);
    s.rest_pose[2].scale = glm::vec3(2, 2, 2);
    return s;
}

std::filesystem::path temp_file(const char* name) {
    return std::filesystem::temp_directory_path() / (std::string("quatvk_test_build_") + name);
}

}  // namespace

TEST_CASE("build: level order, joint records and skeleton summaries", "[anim][build]") {
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    const GpuAnimationSet b = build(set);
    REQUIRE(detail::arrays(b).skeletons.size() == 2);
    CHECK(detail::arrays(b).skeletons[0] == glm::uvec4(0, 4, 0, 3));  // first joint, joints, level offset, depth
    CHECK(detail::arrays(b).skeletons[1].x == 0xffffffffu);  // no inverse binds
    // Level starts 0, 1, 3, 4, then the joints level by level: 0 | 1 2 | 3.
    CHECK(detail::arrays(b).levels == std::vector<std::uint32_t>{0, 1, 3, 4, 0, 1, 2, 3});
    CHECK(detail::arrays(b).level_width == std::vector<std::uint32_t>{1, 2, 1});
    REQUIRE(detail::arrays(b).joints.size() == 4);
    CHECK(detail::arrays(b).joints[1].translation == glm::vec4(1, 2, 3, 0.0f));  // .w = parent 0
    CHECK(detail::arrays(b).joints[3].translation.w == 1.0f);                    // parent 1, as a float
    CHECK(detail::arrays(b).joints[3].info == glm::ivec4(1, 2, 0, 0));           // parent, depth
    CHECK(detail::arrays(b).joints[2].scale == glm::vec4(2, 2, 2, 0));
    CHECK(detail::arrays(b).joints[0].rotation == glm::vec4(0, 0, 0, 1));
    CHECK(detail::arrays(b).skeleton_summaries == std::vector<GpuAnimationSet::SkeletonSummary>{{4, false}});
    CHECK(detail::arrays(b).features.scale_used);  // a rest scale of 2
    CHECK_FALSE(detail::arrays(b).features.has_bind);
}

TEST_CASE("build: tracks of every interpolation kind are packed as the shaders read them", "[anim][build]") {
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    const float h = std::sqrt(0.5f);
    std::vector<Track> tracks = {
        make_track(0, TrackPath::rotation, Interpolation::step, {0.0f, 1.0f}, {0, 0, 0, 1, h, 0, 0, h}),
        make_track(1, TrackPath::translation, Interpolation::linear, {0.0f, 0.5f, 2.0f}, {1, 2, 3, 4, 5, 6, 7, 8, 9}),
        make_track(1, TrackPath::scale, Interpolation::cubic_spline, {0.0f, 1.0f},
                   {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2, 2, 0, 0, 0}),
    };
    set.clips.push_back(Clip::build("kinds", tracks, 4));
    const GpuAnimationSet b = build(set);
    REQUIRE(detail::arrays(b).clips.size() == 2);
    CHECK(detail::arrays(b).clips[0] == glm::uvec4(0, 2, 0, 0));  // first descriptor, joints in the table (1 + 1)
    CHECK(detail::arrays(b).clips[1] == glm::uvec4(0));           // not a grid clip
    REQUIRE(detail::arrays(b).tracks.size() == 6);                // three paths × two joints
    const glm::uvec4 rot = detail::arrays(b).tracks[0 * 3 + 0], tr = detail::arrays(b).tracks[1 * 3 + 1], sc = detail::arrays(b).tracks[1 * 3 + 2];
    CHECK(detail::arrays(b).tracks[0 * 3 + 1] == glm::uvec4(0));  // joint 0 has no translation track: rest value
    // (first time, first value, keys | flags << 24, bits of 1 / key interval)
    CHECK(rot.x == 0);
    CHECK((rot.z & 0xffffffu) == 2);
    CHECK((rot.z >> 24) == (0u | 4u));  // STEP, uniform
    CHECK(rot.w == float_bits(1.0f));
    CHECK(tr.x == 2);
    CHECK((tr.z & 0xffffffu) == 3);
    CHECK((tr.z >> 24) == 1u);  // LINEAR, key times not uniform: searched
    CHECK(tr.w == 0);
    CHECK(sc.x == 5);
    CHECK((sc.z >> 24) == (2u | 4u));  // CUBICSPLINE, uniform
    REQUIRE(detail::arrays(b).times == std::vector<float>{0, 1, 0, 0.5f, 2, 0, 1});
    // Values: 2 rotation keys, 3 translation keys (w 0), 2 × 3 cubic elements.
    REQUIRE(detail::arrays(b).values.size() == 2 + 3 + 6);
    CHECK(detail::arrays(b).values[1] == glm::vec4(h, 0, 0, h));
    CHECK(rot.y == 0);
    CHECK(tr.y == 2);
    CHECK(detail::arrays(b).values[tr.y + 2] == glm::vec4(7, 8, 9, 0));
    CHECK(sc.y == 5);
    CHECK(detail::arrays(b).values[sc.y + 4] == glm::vec4(2, 2, 2, 0));  // key 1's value (in-tangent, value, out)
    CHECK(detail::arrays(b).features.has_step);
    CHECK(detail::arrays(b).features.has_cubic);
    CHECK(detail::arrays(b).features.has_search);
    CHECK(detail::arrays(b).features.has_scale);
    CHECK(detail::arrays(b).clip_summaries == std::vector<GpuAnimationSet::ClipSummary>{{0.0f, 2.0f, 2, false}});
}

TEST_CASE("build: a grid clip gets dense key blocks and one record per joint", "[anim][build]") {
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    const float h = std::sqrt(0.5f);
    const std::vector<float> times = {0.0f, 0.5f, 1.0f};
    set.clips.push_back(Clip::build("grid",
                                    {make_track(0, TrackPath::rotation, Interpolation::linear, times,
                                                {0, 0, 0, 1, 0, 0, h, h, 0, 0, 1, 0}),
                                     make_track(2, TrackPath::rotation, Interpolation::linear, times,
                                                {h, 0, 0, h, 0, 0, 0, 1, h, 0, 0, h}),
                                     make_track(2, TrackPath::translation, Interpolation::linear, times,
                                                {1, 0, 0, 2, 0, 0, 3, 0, 0})},
                                    4));
    // The same key times but one track STEP: the general path.
    set.clips.push_back(Clip::build("not grid",
                                    {make_track(0, TrackPath::rotation, Interpolation::step, times,
                                                {0, 0, 0, 1, 0, 0, h, h, 0, 0, 1, 0})},
                                    4));
    const GpuAnimationSet b = build(set);
    REQUIRE(detail::arrays(b).clip_summaries.size() == 2);
    CHECK(detail::arrays(b).clip_summaries[0].grid);
    CHECK_FALSE(detail::arrays(b).clip_summaries[1].grid);
    const glm::uvec4 g = detail::arrays(b).clips[1];  // (first key time, keys, first value, first grid record)
    CHECK(g.y == 3);
    CHECK(detail::arrays(b).times[g.x] == 0.0f);
    CHECK(detail::arrays(b).times[g.x + 2] == 1.0f);
    CHECK(detail::arrays(b).clips[0].z == 0b011u);  // rotation and translation animated
    // Dense values: per key, one block per animated path of `table` (= 3) joints.
    const std::uint32_t table = detail::arrays(b).clips[0].y, v0 = g.z;
    REQUIRE(table == 3);
    auto at = [&](std::uint32_t key, std::uint32_t block, std::uint32_t joint) {
        return detail::arrays(b).values.at(v0 + (key * 2 + block) * table + joint);
    };
    CHECK(at(1, 0, 0) == glm::vec4(0, 0, h, h));  // key 1, rotation, joint 0
    CHECK(at(2, 0, 2) == glm::vec4(h, 0, 0, h));  // key 2, rotation, joint 2
    CHECK(at(1, 1, 2) == glm::vec4(2, 0, 0, 0));  // key 1, translation, joint 2
    // One record per joint: rest translation bits, (parent + 1) | animated paths << 24.
    REQUIRE(detail::arrays(b).grid_joints.size() >= g.w + 4);
    CHECK(detail::arrays(b).grid_joints[g.w + 1] == glm::uvec4(float_bits(1), float_bits(2), float_bits(3), 1u | (0u << 24)));
    CHECK(detail::arrays(b).grid_joints[g.w + 2].w == (1u | (0b011u << 24)));
    CHECK(detail::arrays(b).grid_joints[g.w + 0].w == (0u | (0b001u << 24)));  // the root: parent −1 + 1 = 0
    CHECK(detail::arrays(b).clips[3] == glm::uvec4(0));  // the second clip has no grid record
}

TEST_CASE("build: the slerp series length follows the widest step between LINEAR rotation keys", "[anim][build]") {
    // 1 term for identical keys, 2 at 30 keys/s (the default crowd), more at lower rates, 8 for
    // keys far apart. (Below 1 key/s the generator's 2 s loop has two equal keys: not a test.)
    std::uint32_t previous = 9;
    for (float rate : {1.5f, 3.0f, 6.0f, 12.0f, 30.0f, 120.0f}) {
        CrowdOptions co;
        co.instances = 1;
        co.character.keys_per_second = rate;
        co.seed = 5;
        const std::uint32_t terms = build(generate_crowd(co).set).features().slerp_terms;
        INFO("keys per second " << rate << ": " << terms << " terms");
        std::printf("measured slerp series at %g keys/s: %u terms\n", double(rate), terms);
        CHECK(terms >= 1);
        CHECK(terms <= previous);  // closer keys never need more terms
        if (rate == 30.0f) CHECK(terms == 2);
        previous = terms;
    }
    AnimationSet set;
    set.skeletons.push_back(chain_skeleton(1));
    set.clips.push_back(Clip::build("still", {make_track(0, TrackPath::rotation, Interpolation::linear, {0, 1},
                                                         {0, 0, 0, 1, 0, 0, 0, 1})}, 1));
    CHECK(build(set).features().slerp_terms == 1);
    set.clips.push_back(Clip::build("half turn", {make_track(0, TrackPath::rotation, Interpolation::linear, {0, 1},
                                                             {0, 0, 0, 1, 1, 0, 0, 0})}, 1));
    CHECK(build(set).features().slerp_terms == 8);
}

TEST_CASE("build: invalid skeletons and clips are refused, naming them", "[anim][build]") {
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    set.skeletons.push_back(small_tree());
    set.skeletons[1].parents[1] = 3;  // parent after child
    CHECK_THROWS_WITH(build(set), Contains("skeleton 1"));
    set.skeletons.pop_back();
    Clip c = Clip::build("far", {make_track(3, TrackPath::rotation, Interpolation::linear, {0, 1},
                                            {0, 0, 0, 1, 0, 0, 0, 1})}, 4);
    c.tracks[0].joint = 9;  // edited after Clip::build
    set.clips.push_back(c);
    CHECK_THROWS_WITH(build(set), Contains("far"));
}

TEST_CASE("build file: save and load give back the same set, damaged files are refused, naming the problem",
          "[anim][build]") {
    CrowdOptions co;
    co.instances = 3;
    co.character.inverse_bind = true;
    const GpuAnimationSet b = build(generate_crowd(co).set);
    const auto file = temp_file("roundtrip.qvk");
    save(b, file);
    CHECK(is_gpu_animation_file(file));
    CHECK(load(file) == b);

    std::string bytes;
    {
        std::ifstream in(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    auto write_variant = [&](const std::string& content) {
        const auto f = temp_file("damaged.qvk");
        std::ofstream(f, std::ios::binary | std::ios::trunc).write(content.data(), static_cast<std::streamsize>(content.size()));
        return f;
    };
    std::string other = bytes;
    other[8] = 7;  // format version 7
    CHECK_THROWS_WITH(load(write_variant(other)), Contains("format version 7, this quatvk reads version " + std::to_string(gpu_animation_format_version)));
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    CHECK_THROWS_WITH(load(write_variant(flipped)), Contains("corrupt (checksum mismatch)"));
    CHECK_THROWS_WITH(load(write_variant(bytes.substr(0, bytes.size() - 5))), Contains("truncated"));
    CHECK_THROWS_WITH(load(write_variant(bytes.substr(0, 20))), Contains("truncated"));
    CHECK_THROWS_WITH(load(write_variant("glTF and more")), Contains("not a quatvk animation file"));
    CHECK_FALSE(is_gpu_animation_file(write_variant("glTF")));
    CHECK_THROWS_WITH(load(temp_file("missing.qvk")), Contains("cannot open file"));
    // A valid checksum over hostile contents: every index the shaders follow is checked.
    auto tampered = [&](auto&& edit) {
        GpuAnimationSet t = b;
        edit(t);
        const auto f = temp_file("tampered.qvk");
        save(t, f);
        return f;
    };
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).tracks[0].x = 1u << 30; })), Contains("keys"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).tracks[0].z = (detail::arrays(t).tracks[0].z & 0xff000000u) | 0xffffffu; })),
                      Contains("keys"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).joints[3].translation.w = 7.0f; })), Contains("parent"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).clips[1].z = 1u << 28; })), Contains("grid record"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).skeletons[1].x = 5; })), Contains("inverse binds"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).levels.back() = 999; })), Contains("level order"));
    std::filesystem::remove(temp_file("tampered.qvk"));
    std::filesystem::remove(temp_file("damaged.qvk"));
    std::filesystem::remove(file);
}

TEST_CASE("build file: a loaded set samples the same bits on the GPU as the set it was built from",
          "[anim][build][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 50;
    co.character.inverse_bind = true;
    co.seed = 31;
    const Crowd crowd = generate_crowd(co);
    const auto file = temp_file("gpu.qvk");
    save(build(crowd.set), file);
    AnimationEngine direct, loaded;
    direct.upload(crowd.set);
    loaded.upload(load(file));
    PoseBatch a, b;
    direct.sample(crowd.instances, a);
    loaded.sample(crowd.instances, b);
    check_bitwise_equal(a, b);
    std::filesystem::remove(file);
}

TEST_CASE("build: quantized keys refuse bad keys as the float path does, naming clip, track and key",
          "[anim][build][quantize]") {
    // build() re-checks every clip as Clip::build does before it encodes: a NaN key and a zero
    // rotation are refused with the same message as for float keys; a rotation off unit length
    // is normalized first (files in the wild store 2e-4 off), so it gives the unit key's bytes.
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    const float h = std::sqrt(0.5f);
    Clip c = Clip::build("walk", {make_track(0, TrackPath::rotation, Interpolation::linear, {0, 1, 2},
                                             {0, 0, 0, 1, 0, 0, h, h, 0, 0, 1, 0}),
                                  make_track(1, TrackPath::translation, Interpolation::linear, {0, 1},
                                             {0, 0, 0, 1, 2, 3})},
                         4);
    set.clips.push_back(c);
    const GpuAnimationSet unit = build(set, all);
    for (const BuildOptions& o : {BuildOptions{}, all}) {
        set.clips[0] = c;
        set.clips[0].tracks[0].values[5] = NAN;  // edited after Clip::build
        CHECK_THROWS_WITH(build(set, o), Contains("clip 'walk': track 0 (joint 0 rotation): key 1: value is not finite"));
        set.clips[0] = c;
        set.clips[0].tracks[1].values[4] = INFINITY;
        CHECK_THROWS_WITH(build(set, o), Contains("clip 'walk': track 1 (joint 1 translation): key 1: value is not finite"));
        set.clips[0] = c;
        for (int e = 0; e < 4; ++e) set.clips[0].tracks[0].values[8 + e] = 0;
        CHECK_THROWS_WITH(build(set, o), Contains("clip 'walk': track 0 (joint 0 rotation): key 2: rotation is zero"));
    }
    set.clips[0] = c;
    for (int e = 0; e < 4; ++e) set.clips[0].tracks[0].values[4 + e] *= 3.0f;  // |q| = 3
    CHECK(build(set, all) == unit);
    // A translation whose range overflows a float keeps float keys (and the clip the general path).
    set.clips[0] = c;
    set.clips[0].tracks[1].values = {-3e38f, 0, 0, 3e38f, 0, 0};
    const GpuAnimationSet huge = build(set, all);
    CHECK_FALSE(quantized(*descriptor(huge, 0, 1, TrackPath::translation)));
    CHECK(quantized(*descriptor(huge, 0, 0, TrackPath::rotation)));
}

TEST_CASE("build: a grid clip with a track that stays float in a quantized set takes the general path",
          "[anim][build][quantize]") {
    // The grid shader reads every grid clip's rotations in the set's one format; a half turn
    // between adjacent keys (|dot| < kHalfTurnDot) keeps its float keys, so its clip is sampled by
    // the general path, which reads the format per track.
    const BuildOptions rotations{RotationFormat::smallest_three_48, VectorFormat::float32, {}};
    AnimationSet set;
    set.skeletons.push_back(small_tree());
    const float h = std::sqrt(0.5f);
    const std::vector<float> times = {0, 1};
    set.clips.push_back(Clip::build("quarter", {make_track(0, TrackPath::rotation, Interpolation::linear, times,
                                                           {0, 0, 0, 1, 0, 0, h, h})}, 4));
    set.clips.push_back(Clip::build("half", {make_track(0, TrackPath::rotation, Interpolation::linear, times,
                                                        {0, 0, 0, 1, 1, 0, 0, 4.49e-11f})}, 4));
    const GpuAnimationSet b = build(set, rotations);
    CHECK(detail::arrays(b).clip_summaries[0].grid);
    CHECK_FALSE(detail::arrays(b).clip_summaries[1].grid);
    CHECK(quantized(*descriptor(b, 0, 0, TrackPath::rotation)));
    CHECK_FALSE(quantized(*descriptor(b, 1, 0, TrackPath::rotation)));
    CHECK(build(set).clips()[1].grid);  // with float keys it is a grid clip
}

TEST_CASE("build file: quantized sets round trip, hostile quantized contents are refused", "[anim][build][quantize]") {
    CrowdOptions co;
    co.instances = 3;
    co.character.motion = JointMotion::full_trs;
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    const GpuAnimationSet b = build(generate_crowd(co).set, all);
    REQUIRE_FALSE(detail::arrays(b).packed.empty());
    const auto file = temp_file("quantized.qvk");
    save(b, file);
    const GpuAnimationSet loaded = load(file);
    CHECK(loaded == b);
    CHECK(detail::arrays(loaded).features.quantized_rotations);
    CHECK(detail::arrays(loaded).features.quantized_vectors);
    // operator== sees the packed keys and the formats.
    GpuAnimationSet other = b;
    detail::arrays(other).packed[7] ^= 1u;
    CHECK_FALSE(other == b);
    other = b;
    detail::arrays(other).features.quantized_vectors = false;
    CHECK_FALSE(other == b);
    CHECK_FALSE(build(generate_crowd(co).set) == b);

    auto tampered = [&](auto&& edit) {
        GpuAnimationSet t = b;
        edit(t);
        save(t, file);
        return file;
    };
    // A quantized track's keys past the end of the packed array.
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).tracks[0].y = static_cast<std::uint32_t>(detail::arrays(t).packed.size()) - 10; })),
                      Contains("track 0 keys"));
    // Quantized CUBICSPLINE (never built: the shader would read it as neither).
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).tracks[0].z = (detail::arrays(t).tracks[0].z & ~(3u << 24)) | (2u << 24); })),
                      Contains("track 0 keys"));
    // Quantized tracks in a set whose features say none (the shader would read them as floats).
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).features.has_quantized = false; })), Contains("keys"));
    // The grid clip's packed region past the end, and read in another format than built.
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).clips[0].w = static_cast<std::uint32_t>(detail::arrays(t).packed.size()); })),
                      Contains("grid record"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).clips[0].w += 1; })),  // ranges not 8-byte aligned
                      Contains("grid record"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).packed.resize(detail::arrays(t).packed.size() - 1); })),
                      Contains("grid record"));
    CHECK_THROWS_WITH(load(tampered([](GpuAnimationSet& t) { detail::arrays(t).features.quantized_rotations = false; })),
                      Contains("grid record"));
    // A grid joint record claiming a path the clip does not animate (its block would not exist).
    GpuAnimationSet rot_only = build(generate_crowd(CrowdOptions{}).set, all);  // rotation + root translation
    REQUIRE(detail::arrays(rot_only).clips[0].z == 0b011u);
    detail::arrays(rot_only).grid_joints[detail::arrays(rot_only).clips[1].w + 5].w |= 4u << 24;
    save(rot_only, file);
    CHECK_THROWS_WITH(load(file), Contains("grid joint 5 paths"));
    std::filesystem::remove(file);
}

TEST_CASE("build file: a loaded quantized set samples the same bits on the GPU as the set it was built from",
          "[anim][build][gpu][quantize]") {
    QUATVK_REQUIRE_DEVICE();
    CrowdOptions co;
    co.instances = 50;
    co.seed = 32;
    co.character.motion = JointMotion::full_trs;
    const Crowd crowd = generate_crowd(co);
    const BuildOptions all{RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    const auto file = temp_file("gpu_quantized.qvk");
    save(build(crowd.set, all), file);
    AnimationEngine direct, loaded;
    direct.upload(build(crowd.set, all));
    loaded.upload(load(file));
    PoseBatch a, b;
    direct.sample(crowd.instances, a);
    loaded.sample(crowd.instances, b);
    check_bitwise_equal(a, b);
    std::filesystem::remove(file);
}
