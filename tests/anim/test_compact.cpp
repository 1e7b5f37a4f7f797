// Compact clips (CompressOptions, src/anim/compact.cpp, shaders/anim_compact.glsl), each case
// checked against an independent reference, never the builder's own report alone: the
// virtual-vertex error (VirtualVertexMetric) between sample_cpu of the ORIGINAL set and
// sample_cpu of anim::decode(built), at every sample time and halfway between samples, within
// CompressOptions::error; on the GPU, the engine's poses of the compact set against
// sample_cpu(anim::decode(built)) within the float-key tolerances of test_gpu_sampler.cpp.
// Slices of a few dozen samples: every case runs in well under a second on the CPU.
#include "anim/anim_test_util.hpp"
#include "anim/compact.hpp"
#include "anim/set_access.hpp"
#include "anim/set_layout.hpp"
#include "device_skip.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

using namespace anim_test;
using Catch::Matchers::Contains;
using quatvk::VirtualVertexMetric;
using quatvk::VirtualVertexReport;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kRate = 30;  // Hz: the hand-made clips' key rate

void check_no_validation_messages() { CHECK(quatvk::validation_counts().total() == 0); }

BuildOptions compress(double error = 1e-4, double shell = 0.03, double rate = 30) {
    BuildOptions o;
    o.compress.enabled = true;
    o.compress.error = error;
    o.compress.shell = shell;
    o.compress.rate = rate;
    return o;
}

// The hand-made clips' skeleton: a chain of three joints 1 unit apart along x, joint 1 with a
// rest rotation of 0.4 rad about y (so that a track equal to it is not the identity).
Skeleton test_skeleton() {
    Skeleton s = chain_skeleton(3);
    s.rest_pose[1].translation = glm::vec3(1, 0, 0);
    s.rest_pose[1].rotation = glm::quat(float(std::cos(0.2)), 0.0f, float(std::sin(0.2)), 0.0f);
    s.rest_pose[2].translation = glm::vec3(1, 0, 0);
    return s;
}

// Rotation by `angle` about the unit axis, as x, y, z, w floats (a track's key layout).
std::vector<float> axis_angle(glm::dvec3 axis, double angle) {
    axis = glm::normalize(axis);
    const double s = std::sin(angle / 2);
    return {float(axis.x * s), float(axis.y * s), float(axis.z * s), float(std::cos(angle / 2))};
}
std::vector<float> key_times(std::size_t n, float rate = kRate) {
    std::vector<float> t(n);
    for (std::size_t k = 0; k < n; ++k) t[k] = float(double(k) / rate);
    return t;
}

// A smooth LINEAR motion of the test skeleton over n keys: every joint turns (sums of sines, up to
// ~0.5 rad), the root translates.
Clip smooth_clip(std::size_t n, std::uint32_t seed = 1) {
    const std::vector<float> times = key_times(n);
    std::vector<Track> tracks;
    for (int j = 0; j < 3; ++j) {
        std::vector<float> r;
        for (std::size_t k = 0; k < n; ++k) {
            const double t = times[k];
            const double a = 0.5 * std::sin(2.1 * t + j + seed) + 0.2 * std::sin(5.3 * t + 2 * j);
            const auto q = axis_angle({std::sin(j + 1.0 + seed), std::cos(2.0 * j), 0.5 + 0.1 * j}, a);
            r.insert(r.end(), q.begin(), q.end());
        }
        tracks.push_back(make_track(j, TrackPath::rotation, Interpolation::linear, times, r));
    }
    std::vector<float> tr;
    for (std::size_t k = 0; k < n; ++k) {
        const double t = times[k];
        tr.insert(tr.end(), {float(0.3 * std::sin(1.7 * t + seed)), float(0.1 * t), float(-0.2 * std::cos(3.1 * t))});
    }
    tracks.push_back(make_track(0, TrackPath::translation, Interpolation::linear, times, tr));
    return Clip::build("smooth", std::move(tracks), 3);
}

AnimationSet one_clip_set(Clip c, Skeleton s = test_skeleton()) {
    AnimationSet set;
    set.skeletons.push_back(std::move(s));
    set.clips.push_back(std::move(c));
    return set;
}

// Every sample time of an n-sample grid over [start, end] and the midpoints between them,
// computed here in double (not with the builder's sample_time).
std::vector<float> samples_and_midpoints(float start, float end, std::uint32_t n) {
    std::vector<float> at;
    const double step = n > 1 ? (double(end) - double(start)) / double(n - 1) : 0.0;
    for (std::uint32_t k = 0; k < n; ++k) {
        at.push_back(float(double(start) + step * k));
        if (k + 1 < n) at.push_back(float(double(start) + step * (k + 0.5)));
    }
    return at;
}

std::vector<Instance> instances_at(std::uint32_t clip, const std::vector<float>& times, WrapMode wrap = WrapMode::clamp) {
    std::vector<Instance> in;
    for (const float t : times) in.push_back({0, clip, t, wrap});
    return in;
}

// The virtual-vertex error of the candidate set's clip against the original's at `times`, on
// skeleton 0 of the original (local poses through the hierarchy, as the metric defines).
VirtualVertexReport measure(const AnimationSet& original, const AnimationSet& candidate, std::uint32_t clip,
                            const std::vector<float>& times, double shell) {
    const auto in = instances_at(clip, times);
    const PoseBatch a = sample_cpu(original, in), b = sample_cpu(candidate, in);
    return VirtualVertexMetric(original.skeletons[0].parents, shell).compare(a.local, b.local);
}

// The decoded set's clip, measured against the original at the grid of `samples` samples over the
// original clip's range (every sample and midpoint): within the bound.
VirtualVertexReport check_within_bound(const AnimationSet& set, const GpuAnimationSet& built, std::uint32_t clip,
                                       std::uint32_t samples, const BuildOptions& o) {
    const AnimationSet decoded = decode(built);
    REQUIRE(decoded.skeletons[0].parents == set.skeletons[0].parents);
    const Clip& c = set.clips[clip];
    const VirtualVertexReport r =
        measure(set, decoded, clip, samples_and_midpoints(c.start_time, c.end_time, samples), o.compress.shell);
    INFO("measured " << r.summary() << ", bound " << o.compress.error);
    CHECK(r.non_finite == 0);
    CHECK(r.max_error <= o.compress.error);
    return r;
}

const Track* find_track(const Clip& c, int joint, TrackPath path) {
    for (const Track& t : c.tracks)
        if (t.joint == joint && t.path == path) return &t;
    return nullptr;
}

// The compact clip's words in the packed array: header (ranges offset, animated tracks A,
// segments G, records offset R), then the segment records from R and the entries from R + 2G.
struct CompactWords {
    const std::vector<std::uint32_t>& packed;
    std::uint32_t P;
    std::uint32_t animated() const { return packed[P + 1]; }
    std::uint32_t segments() const { return packed[P + 2]; }
    std::uint32_t records() const { return packed[P + 3]; }
    // Segment g's entry of animated track a: (min8, ext8, bits) of stored component i.
    std::uint32_t entry(std::uint32_t g, std::uint32_t a, int word) const {
        return packed[P + records() + 2 * segments() + 2 * (g * animated() + a) + std::uint32_t(word)];
    }
    std::uint32_t min8(std::uint32_t g, std::uint32_t a, int i) const { return (entry(g, a, 0) >> (8 * i)) & 255u; }
    std::uint32_t ext8(std::uint32_t g, std::uint32_t a, int i) const {
        return i == 0 ? entry(g, a, 0) >> 24 : (entry(g, a, 1) >> (8 * (i - 1))) & 255u;
    }
    // From bit 16 of word 1: three 4-bit codes of the bits per component (0–13: that many,
    // 14: 16 bits, 15: 19 bits), then the dropped component.
    std::uint32_t bits(std::uint32_t g, std::uint32_t a, int i) const {
        const std::uint32_t code = (entry(g, a, 1) >> (16 + 4 * i)) & 15u;
        return code < 14 ? code : code == 14 ? 16 : 19;
    }
};
CompactWords words_of(const GpuAnimationSet& built, std::size_t clip) {
    return {detail::arrays(built).packed, detail::arrays(built).clips[2 * clip].w};
}

// A folder of this test process's own, removed at the end of the case.
struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string& name)
        : path(std::filesystem::temp_directory_path() / ("quatvk_test_compact_" + std::to_string(::getpid()) + "_" + name)) {
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

// The clip of a rotation about z from 170° to 190° over n keys (w changes sign at 180°), on joint
// 0 of the test skeleton. canonical: every key stored with w ≥ 0 (as many exporters write them),
// so adjacent keys across 180° have a negative dot product and the stored z jumps from +1 to −1.
Clip half_turn_clip(std::size_t n, bool canonical) {
    const std::vector<float> times = key_times(n);
    std::vector<float> r;
    for (std::size_t k = 0; k < n; ++k) {
        auto q = axis_angle({0, 0, 1}, (170.0 + 20.0 * double(k) / double(n - 1)) * kPi / 180.0);
        if (canonical && q[3] < 0)
            for (float& c : q) c = -c;
        r.insert(r.end(), q.begin(), q.end());
    }
    return Clip::build(canonical ? "half turn, w >= 0" : "half turn", {make_track(0, TrackPath::rotation, Interpolation::linear, times, r)}, 3);
}

}  // namespace

TEST_CASE("compact: a constant track is kept as one value, a track at the rest pose is stripped", "[anim][compact]") {
    // Joint 1's rotation equals its rest rotation at every key (a default track), joint 2's
    // translation its rest translation; joint 1's translation is one value at every key, not the
    // rest (a constant track); joints 0 and 2 turn (animated).
    const std::size_t n = 30;
    const std::vector<float> times = key_times(n);
    const Skeleton s = test_skeleton();
    const glm::quat r1 = s.rest_pose[1].rotation;
    std::vector<float> rest_rotation, constant, rest_translation, turn0, turn2;
    for (std::size_t k = 0; k < n; ++k) {
        rest_rotation.insert(rest_rotation.end(), {r1.x, r1.y, r1.z, r1.w});
        constant.insert(constant.end(), {0.5f, 0.25f, -0.125f});
        rest_translation.insert(rest_translation.end(), {1.0f, 0.0f, 0.0f});
        const auto a = axis_angle({0, 0, 1}, 0.03 * double(k)), b = axis_angle({1, 0, 0}, -0.02 * double(k));
        turn0.insert(turn0.end(), a.begin(), a.end());
        turn2.insert(turn2.end(), b.begin(), b.end());
    }
    const AnimationSet set = one_clip_set(Clip::build("classes", {
        make_track(0, TrackPath::rotation, Interpolation::linear, times, turn0),
        make_track(1, TrackPath::rotation, Interpolation::linear, times, rest_rotation),
        make_track(1, TrackPath::translation, Interpolation::linear, times, constant),
        make_track(2, TrackPath::rotation, Interpolation::linear, times, turn2),
        make_track(2, TrackPath::translation, Interpolation::linear, times, rest_translation)}, 3));
    const BuildOptions o = compress();
    BuildReport report;
    const GpuAnimationSet built = build(set, o, &report);
    REQUIRE(report.clips.size() == 1);
    const ClipBuildReport& rep = report.clips[0];
    INFO("note: " << rep.note);
    REQUIRE(rep.compact);
    CHECK(built.clips()[0].compact);
    CHECK(rep.default_tracks == 2);
    CHECK(rep.constant_tracks == 1);
    CHECK(rep.animated_tracks == 2);
    CHECK(rep.samples == n);
    CHECK_FALSE(rep.resampled);
    // Stripped tracks are not animated in the built set; the others are.
    CHECK_FALSE(built.animates(0, 1, TrackPath::rotation));
    CHECK_FALSE(built.animates(0, 2, TrackPath::translation));
    CHECK(built.animates(0, 1, TrackPath::translation));
    CHECK(built.animates(0, 0, TrackPath::rotation));
    CHECK(built.animates(0, 2, TrackPath::rotation));
    CHECK_FALSE(built.animates(0, 0, TrackPath::scale));
    // The decoded clip: the constant as one key holding the value (exact in float), no track for
    // the stripped ones, one key per sample for the animated ones.
    const AnimationSet decoded = decode(built);
    const Clip& d = decoded.clips[0];
    const Track* c = find_track(d, 1, TrackPath::translation);
    REQUIRE(c);
    CHECK(c->times.size() == 1);
    CHECK(c->values == std::vector<float>{0.5f, 0.25f, -0.125f});
    CHECK_FALSE(find_track(d, 1, TrackPath::rotation));
    CHECK_FALSE(find_track(d, 2, TrackPath::translation));
    REQUIRE(find_track(d, 0, TrackPath::rotation));
    CHECK(find_track(d, 0, TrackPath::rotation)->times.size() == n);
    check_within_bound(set, built, 0, n, o);
}

TEST_CASE("compact: an exact ramp takes the bits its segment range needs, and a tighter bound costs bytes",
          "[anim][compact]") {
    // One joint, translation x = k/64 at sample k (64 samples: 4 segments of 16), y = z = 0. The
    // root's vertices move exactly as its translation: the error is the decoded x's. Segment g
    // spans k/63 of the clip range for k in [16g, 16g + 15]: stored as 8-bit fractions min8 =
    // floor(255·16g/63), ext8 = ceil(255·(16g + 15)/63) − min8, a span S = ext8/255 · 63/64. With
    // b bits the span is cut into 2^b cells and a value decodes to the middle of its cell, so it
    // errs by at most S/2^(b+1): b is at most the first bit count the format has (0–13, 16, 19)
    // with S/2^(b+1) within the encoder's target (0.95 of the bound; 0.9 here for float
    // rounding), and the next lower count must have failed that target (the encoder lowers bits
    // until the next step fails).
    const std::size_t n = 64;
    Skeleton s = chain_skeleton(1);
    std::vector<float> ramp;
    for (std::size_t k = 0; k < n; ++k) ramp.insert(ramp.end(), {float(k) / 64.0f, 0.0f, 0.0f});
    const AnimationSet set =
        one_clip_set(Clip::build("ramp", {make_track(0, TrackPath::translation, Interpolation::linear, key_times(n), ramp)}, 1), s);
    const std::size_t float_bytes = build(set).clip_bytes(0);
    std::size_t previous = 0;
    for (const double error : {1e-2, 1e-3, 1e-4, 1e-5}) {
        INFO("error " << error);
        const BuildOptions o = compress(error);
        BuildReport report;
        const GpuAnimationSet built = build(set, o, &report);
        REQUIRE(report.clips[0].compact);
        CHECK(report.clips[0].animated_tracks == 1);
        const CompactWords w = words_of(built, 0);
        REQUIRE(w.segments() == 4);
        REQUIRE(w.animated() == 1);
        for (std::uint32_t g = 0; g < 4; ++g) {
            INFO("segment " << g);
            const std::uint32_t m8 = static_cast<std::uint32_t>(std::floor(255.0 * 16 * g / 63.0));
            const std::uint32_t x8 = static_cast<std::uint32_t>(std::ceil(255.0 * (16 * g + 15) / 63.0)) - m8;
            CHECK(w.min8(g, 0, 0) == m8);
            CHECK(w.ext8(g, 0, 0) == x8);
            CHECK(w.ext8(g, 0, 1) == 0);  // y and z do not move: no range, no bits
            CHECK(w.ext8(g, 0, 2) == 0);
            CHECK(w.bits(g, 0, 1) == 0);
            CHECK(w.bits(g, 0, 2) == 0);
            const double span = x8 / 255.0 * 63.0 / 64.0;
            auto worst = [&](std::uint32_t b) { return span / double(2u << b); };
            auto lower = [](std::uint32_t b) { return b == 19 ? 16u : b == 16 ? 13u : b - 1; };
            auto higher = [](std::uint32_t b) { return b < 13 ? b + 1 : b == 13 ? 16u : 19u; };
            std::uint32_t safe = 0;
            while (worst(safe) > 0.9 * error) safe = higher(safe);
            const std::uint32_t b = w.bits(g, 0, 0);
            CHECK(b <= safe);
            REQUIRE(b >= 1);
            CHECK(worst(lower(b)) > 0.95 * error - 1e-7);
        }
        const auto r = check_within_bound(set, built, 0, n, o);
        std::printf("measured compact ramp, error %.0e: max %.3g, p99 %.3g, %zu bytes (float keys %zu)\n", error,
                    r.max_error, r.p99_error, report.clips[0].bytes, float_bytes);
        CHECK(report.clips[0].bytes == built.clip_bytes(0));
        CHECK(report.clips[0].bytes > previous);  // 10× tighter: more bits, more bytes
        previous = report.clips[0].bytes;
    }
}

TEST_CASE("compact: a rotation through 180° (w changes sign between samples) decodes within the bound",
          "[anim][compact]") {
    // About z from 170° to 190° over 40 samples: w crosses 0 between samples 19 and 20. As the
    // keys come (a continuous path), and canonicalized to w ≥ 0 (the stored keys jump from q to
    // −q across 180°; slerp takes the short way), the motion is the same 20° turn.
    for (const bool canonical : {false, true}) {
        INFO((canonical ? "w >= 0 keys" : "continuous keys"));
        const AnimationSet set = one_clip_set(half_turn_clip(40, canonical));
        const BuildOptions o = compress();
        BuildReport report;
        const GpuAnimationSet built = build(set, o, &report);
        INFO("note: " << report.clips[0].note);
        REQUIRE(report.clips[0].compact);
        const auto r = check_within_bound(set, built, 0, 40, o);
        // The decoded path turns by the same 20°, not the long way round: the child's vertices
        // stay within the bound of the original at every midpoint (measured above), and the
        // root's decoded rotation at the end is 190° about z.
        const PoseBatch end = sample_one(decode(built).skeletons[0], decode(built).clips[0], set.clips[0].end_time);
        const auto q = axis_angle({0, 0, 1}, 190 * kPi / 180);
        CHECK(angle_between(end.local[0].rotation, glm::quat(q[3], q[0], q[1], q[2])) < 1e-3);
        std::printf("measured compact half turn (%s): max %.3g, p99 %.3g\n", canonical ? "w >= 0 keys" : "continuous keys",
                    r.max_error, r.p99_error);
    }
}

TEST_CASE("compact: values at a segment boundary (samples 15, 16, 17 and between 15 and 16) within the bound",
          "[anim][compact]") {
    // 40 samples: segments [0, 15], [16, 31], [32, 39] with ranges and bits of their own. The
    // interval between samples 15 and 16 interpolates across two segments.
    const AnimationSet set = one_clip_set(smooth_clip(40));
    const BuildOptions o = compress();
    BuildReport report;
    const GpuAnimationSet built = build(set, o, &report);
    INFO("note: " << report.clips[0].note);
    REQUIRE(report.clips[0].compact);
    CHECK(report.clips[0].samples == 40);
    CHECK(words_of(built, 0).segments() == 3);
    const std::vector<float> t = key_times(40);
    const std::vector<float> at{t[15], t[16], t[17], float(0.5 * (double(t[15]) + double(t[16]))),
                                float(0.25 * double(t[15]) + 0.75 * double(t[16]))};
    const VirtualVertexReport b = measure(set, decode(built), 0, at, o.compress.shell);
    INFO("boundary: " << b.summary());
    CHECK(b.max_error <= o.compress.error);
    const auto r = check_within_bound(set, built, 0, 40, o);
    std::printf("measured compact 40-sample clip: max %.3g, p99 %.3g (at the 15/16 boundary max %.3g), %zu bytes "
                "(float keys %zu)\n", r.max_error, r.p99_error, b.max_error, report.clips[0].bytes, build(set).clip_bytes(0));
}

TEST_CASE("compact: a clip shorter than a segment (5 samples) and a single-sample clip", "[anim][compact]") {
    const BuildOptions o = compress();
    {
        // One partial segment.
        const AnimationSet set = one_clip_set(smooth_clip(5));
        BuildReport report;
        const GpuAnimationSet built = build(set, o, &report);
        INFO("note: " << report.clips[0].note);
        REQUIRE(report.clips[0].compact);
        CHECK(report.clips[0].samples == 5);
        CHECK(words_of(built, 0).segments() == 1);
        check_within_bound(set, built, 0, 5, o);
    }
    {
        // One key per track at t = 0.5: duration 0, one sample. Sampled before, at and after it,
        // clamped and looped, the decoded clip holds the same pose.
        std::vector<Track> tracks;
        const auto q0 = axis_angle({1, 2, 3}, 0.7), q2 = axis_angle({0, 1, 0}, -0.3);
        tracks.push_back(make_track(0, TrackPath::rotation, Interpolation::linear, {0.5f}, q0));
        tracks.push_back(make_track(0, TrackPath::translation, Interpolation::step, {0.5f}, {0.1f, 0.2f, 0.3f}));
        tracks.push_back(make_track(2, TrackPath::rotation, Interpolation::linear, {0.5f}, q2));
        tracks.push_back(make_track(2, TrackPath::scale, Interpolation::linear, {0.5f}, {1.5f, 1.0f, 0.5f}));
        const AnimationSet set = one_clip_set(Clip::build("single", std::move(tracks), 3));
        REQUIRE(set.clips[0].duration() == 0.0f);
        BuildReport report;
        const GpuAnimationSet built = build(set, o, &report);
        INFO("note: " << report.clips[0].note);
        REQUIRE(report.clips[0].compact);
        CHECK(report.clips[0].samples == 1);
        CHECK(report.clips[0].animated_tracks == 0);  // one sample: every track a constant
        CHECK(report.clips[0].constant_tracks == 4);
        const AnimationSet decoded = decode(built);
        for (const Track& t : decoded.clips[0].tracks) CHECK(t.times.size() == 1);
        for (const WrapMode wrap : {WrapMode::clamp, WrapMode::loop}) {
            const auto in = instances_at(0, {-1.0f, 0.5f, 0.75f, 3.0f}, wrap);
            const PoseBatch a = sample_cpu(set, in), b = sample_cpu(decoded, in);
            const auto r = VirtualVertexMetric(set.skeletons[0].parents, o.compress.shell).compare(a.local, b.local);
            INFO(r.summary());
            CHECK(r.max_error <= o.compress.error);
        }
    }
}

TEST_CASE("compact: non-uniform, STEP and CUBICSPLINE clips are resampled at the rate, compact within the bound of "
          "the original curve, or float keys with a note",
          "[anim][compact]") {
    struct Case {
        const char* name;
        Clip clip;
        double rate;
        bool expect_compact;  // the resampled curve is the original's (keys on one straight motion)
    };
    std::vector<Case> cases;
    {
        // Keys at 0, 0.1, 0.35, 1.0 on one constant-velocity motion (a turn of 0.5 rad/s about z,
        // a translation of (0.2, −0.1, 0.05)/s): resampling at 24 Hz loses nothing.
        const std::vector<float> times{0.0f, 0.1f, 0.35f, 1.0f};
        std::vector<float> r, t;
        for (const float x : times) {
            const auto q = axis_angle({0, 0, 1}, 0.5 * x);
            r.insert(r.end(), q.begin(), q.end());
            t.insert(t.end(), {0.2f * x, -0.1f * x, 0.05f * x});
        }
        cases.push_back({"non-uniform, straight", Clip::build("nonuniform", {
            make_track(0, TrackPath::rotation, Interpolation::linear, times, r),
            make_track(0, TrackPath::translation, Interpolation::linear, times, t)}, 3), 24, true});
        // The same times with a kink at 0.35 (the turn reverses): whichever happens must hold.
        std::vector<float> k;
        for (const float x : times) {
            const auto q = axis_angle({0, 0, 1}, x <= 0.35f ? 1.5 * x : 1.5 * 0.35 - 1.5 * (x - 0.35));
            k.insert(k.end(), q.begin(), q.end());
        }
        cases.push_back({"non-uniform, kinked", Clip::build("kinked", {
            make_track(1, TrackPath::rotation, Interpolation::linear, times, k)}, 3), 30, false});
    }
    {
        // STEP: a jump of 0.5 rad at 0.5 s (a 30 Hz sample): the resampled linear curve is halfway
        // through the jump at the midpoint before it: probably float keys.
        const auto a = axis_angle({0, 1, 0}, 0.0), b = axis_angle({0, 1, 0}, 0.5), c = axis_angle({0, 1, 0}, 0.4);
        std::vector<float> v;
        for (const auto& q : {a, b, c}) v.insert(v.end(), q.begin(), q.end());
        cases.push_back({"STEP", Clip::build("step", {
            make_track(0, TrackPath::rotation, Interpolation::step, {0.0f, 0.5f, 1.0f}, v)}, 3), 30, false});
    }
    {
        // CUBICSPLINE: glTF's Hermite curve with tangents (in, value, out per key), a gentle
        // translation and rotation over 1 s: the curve between samples is not linear.
        const std::vector<float> times{0.0f, 0.5f, 1.0f};
        const std::vector<float> t{0, 0, 0, 0, 0, 0, 0.2f, 0, 0,
                                   0.1f, 0.1f, 0, 0.05f, 0.02f, 0, 0.1f, 0.1f, 0,
                                   0, 0, 0, 0.1f, 0.0f, 0.02f, 0, 0, 0};
        const auto q0 = axis_angle({0, 0, 1}, 0.0), q1 = axis_angle({0, 0, 1}, 0.2), q2 = axis_angle({0, 0, 1}, 0.3);
        std::vector<float> r;
        const std::vector<float> tangent{0, 0, 0.1f, 0};
        for (const auto* key : {&q0, &q1, &q2}) {
            r.insert(r.end(), tangent.begin(), tangent.end());
            r.insert(r.end(), key->begin(), key->end());
            r.insert(r.end(), tangent.begin(), tangent.end());
        }
        cases.push_back({"CUBICSPLINE", Clip::build("cubic", {
            make_track(0, TrackPath::translation, Interpolation::cubic_spline, times, t),
            make_track(1, TrackPath::rotation, Interpolation::cubic_spline, times, r)}, 3), 30, false});
    }
    for (const Case& cs : cases) {
        INFO(cs.name);
        const AnimationSet set = one_clip_set(cs.clip);
        const BuildOptions o = compress(1e-4, 0.03, cs.rate);
        BuildReport report;
        const GpuAnimationSet built = build(set, o, &report);
        REQUIRE(report.clips.size() == 1);
        const ClipBuildReport& rep = report.clips[0];
        INFO("note: " << rep.note);
        CHECK(rep.resampled);
        const double duration = double(cs.clip.end_time) - double(cs.clip.start_time);
        CHECK(rep.samples == static_cast<std::uint32_t>(std::round(duration * cs.rate)) + 1);
        CHECK(rep.rate == Approx(cs.rate).epsilon(1e-5));
        CHECK(built.clips()[0].compact == rep.compact);
        if (cs.expect_compact) CHECK(rep.compact);
        const std::vector<float> at = samples_and_midpoints(cs.clip.start_time, cs.clip.end_time, rep.samples);
        const AnimationSet decoded = decode(built);
        if (rep.compact) {
            // Measured against the ORIGINAL curve, not the resampled one.
            const auto r = measure(set, decoded, 0, at, o.compress.shell);
            INFO("measured " << r.summary());
            CHECK(r.max_error <= o.compress.error);
            std::printf("measured compact %s (resampled at %g Hz): max %.3g, p99 %.3g\n", cs.name, cs.rate, r.max_error,
                        r.p99_error);
        } else {
            // Kept float: a reason, and the clip samples bit for bit as the float build's.
            CHECK_FALSE(rep.note.empty());
            const auto in = instances_at(0, at);
            check_bitwise_equal(sample_cpu(decoded, in), sample_cpu(decode(build(set)), in));
            std::printf("measured compact %s: kept float (%s)\n", cs.name, rep.note.c_str());
        }
    }
}

TEST_CASE("compact: save and load round trip, corrupted compact words and truncated files are refused",
          "[anim][compact][file]") {
    AnimationSet set = one_clip_set(smooth_clip(40));
    set.clips.push_back(half_turn_clip(20, true));
    const BuildOptions o = compress();
    BuildReport report;
    const GpuAnimationSet built = build(set, o, &report);
    REQUIRE(report.clips.size() == 2);
    REQUIRE(report.clips[0].compact);
    REQUIRE(report.clips[1].compact);
    CHECK(built.features().has_compact);
    TempDir dir("file");
    const auto file = dir.path / "compact.qvk";
    save(built, file);
    const GpuAnimationSet loaded = load(file);
    CHECK(loaded == built);
    check_bitwise_equal(sample_cpu(decode(loaded), instances_at(0, key_times(40))),
                        sample_cpu(decode(built), instances_at(0, key_times(40))));
    CHECK_NOTHROW(detail::check_layout(built, "test"));

    // Header words and the first segment record of clip 1 flipped, one at a time: the set's
    // layout check refuses it, and so does load() of the set saved that way (a valid checksum).
    const std::uint32_t P = detail::arrays(built).clips[2 * 1].w;
    const std::uint32_t R = detail::arrays(built).packed[P + 3];
    for (const std::uint32_t word : {P, P + 1, P + 2, P + 3, P + R, P + R + 1}) {
        INFO("packed word " << word << " (clip 1 from " << P << ")");
        GpuAnimationSet bad = built;
        detail::arrays(bad).packed[word] ^= 0xffffffffu;
        CHECK_THROWS_AS(detail::check_layout(bad, "test"), quatvk::InvalidInput);
        CHECK_THROWS_WITH(detail::check_layout(bad, "test"), Contains("compact"));
        const auto bad_file = dir.path / "bad.qvk";
        save(bad, bad_file);
        CHECK_THROWS_AS(load(bad_file), quatvk::InvalidInput);
        CHECK_THROWS_WITH(load(bad_file), Contains("compact"));
        CHECK_THROWS_AS(decode(bad), quatvk::InvalidInput);
    }
    // The file cut short anywhere: refused.
    std::string bytes;
    {
        std::ifstream in(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    REQUIRE(bytes.size() > 64);
    for (const std::size_t keep : {bytes.size() - 1, bytes.size() - 8, bytes.size() / 2, std::size_t(20)}) {
        INFO("kept " << keep << " of " << bytes.size() << " bytes");
        const auto cut = dir.path / "cut.qvk";
        std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
        CHECK_THROWS_AS(load(cut), quatvk::InvalidInput);
    }
}

TEST_CASE("compact: the generated crowd (seed 7) decodes within the bound of its float clips in a tenth of the bytes",
          "[anim][compact]") {
    // Four looping clips × 64 joints at 30 keys/s (their own uniform keys, not resampled),
    // measured at every key and midpoint of each clip on the CPU.
    const Crowd crowd = generate_crowd(CrowdOptions{});
    const BuildOptions o = compress();
    BuildReport report;
    const GpuAnimationSet built = build(crowd.set, o, &report);
    const GpuAnimationSet floats = build(crowd.set);
    REQUIRE(report.clips.size() == crowd.set.clips.size());
    std::size_t compact_bytes = 0, float_bytes = 0;
    double worst = 0;
    for (std::uint32_t c = 0; c < report.clips.size(); ++c) {
        INFO("clip " << c << ": " << report.clips[c].note);
        REQUIRE(report.clips[c].compact);
        CHECK_FALSE(report.clips[c].resampled);
        const auto r = check_within_bound(crowd.set, built, c, report.clips[c].samples, o);
        worst = std::max(worst, r.max_error);
        compact_bytes += report.clips[c].bytes;
        float_bytes += floats.clip_bytes(c);
    }
    std::printf("measured compact crowd (seed 7, %zu clips x 64 joints): max %.3g (bound %.3g); %zu bytes compact, %zu "
                "float keys\n", crowd.set.clips.size(), worst, o.compress.error, compact_bytes, float_bytes);
    CHECK(compact_bytes * 10 < float_bytes);
}

TEST_CASE("compact: bad compression options are refused, naming what is wrong", "[anim][compact][validation]") {
    const AnimationSet set = one_clip_set(smooth_clip(5));
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (const double e : {-1.0, 0.0, nan, inf}) {
        INFO("error " << e);
        CHECK_THROWS_AS(build(set, compress(e)), quatvk::InvalidInput);
        CHECK_THROWS_WITH(build(set, compress(e)), Contains("error bound"));
    }
    for (const double s : {0.0, -0.03, nan}) {
        INFO("shell " << s);
        CHECK_THROWS_WITH(build(set, compress(1e-4, s)), Contains("shell"));
    }
    for (const double r : {0.0, -30.0, nan, 20000.0}) {
        INFO("rate " << r);
        CHECK_THROWS_WITH(build(set, compress(1e-4, 0.03, r)), Contains("rate"));
    }
}

namespace {

// The GPU cases, one engine variant each (a pipeline build on lavapipe takes about 0.6 s): the
// serial scheme takes the grid path (its default 64-bit texel reads, and 32-bit storage-buffer
// reads), or the general path with the grid fast path off; levels and dispatch-per-level always
// take the general path.
struct Variant {
    HierarchyScheme scheme = HierarchyScheme::serial;
    bool grid = true, int64 = true, texel = true;
};
AnimationEngineOptions engine_options(const Variant& v) {
    AnimationEngineOptions eo;
    eo.scheme = v.scheme;
    eo.grid_fast_path = v.grid;
    eo.int64_access = v.int64;
    eo.texel_reads = v.texel;
    return eo;
}
std::string variant_name(const Variant& v) {
    return std::string(hierarchy_scheme_name(v.scheme)) + (v.grid ? ", grid fast path" : ", general path") +
           (v.int64 ? "" : ", 32-bit") + (v.texel ? "" : ", storage buffers");
}

// The generated crowd (seed 7, 100 instances of 4 clips × 64 joints) built compact, sampled by
// one engine variant: against sample_cpu(decode(built)) within the float-key tolerances, and
// against the float clips within the bound (local poses through the hierarchy, at the instances'
// times: any time, not only samples and midpoints; between LINEAR keys the error stays the keys').
void check_crowd_on_gpu(const Variant& v) {
    CrowdOptions co;
    co.instances = 100;
    co.seed = 7;
    const Crowd crowd = generate_crowd(co);
    const BuildOptions o = compress();
    BuildReport report;
    const GpuAnimationSet built = build(crowd.set, o, &report);
    REQUIRE(report.clips.size() == 4);
    for (std::size_t c = 0; c < report.clips.size(); ++c) {
        INFO("clip " << c << ": " << report.clips[c].note);
        REQUIRE(report.clips[c].compact);
    }
    CHECK(built.features().has_compact);
    const PoseBatch cpu = sample_cpu(decode(built), crowd.instances);
    const PoseBatch original = sample_cpu(crowd.set, crowd.instances);
    const VirtualVertexMetric metric(crowd.set.skeletons[0].parents, o.compress.shell);
    const auto vv = metric.compare(original.local, cpu.local);
    INFO("decoded vs float clips: " << vv.summary());
    CHECK(vv.max_error <= o.compress.error);
    AnimationEngine e(engine_options(v));
    e.upload(built);
    PoseBatch gpu;
    e.sample(crowd.instances, gpu);
    const Diff d = compare(gpu, cpu);
    check_within(d);
    const auto g = metric.compare(original.local, gpu.local);
    INFO("GPU vs float clips: " << g.summary());
    CHECK(g.non_finite == 0);
    CHECK(g.max_error <= o.compress.error);
    std::printf("measured compact GPU vs decoded CPU (crowd seed 7, 100 x 64, %s): rotation %.3g rad, translation %.3g, "
                "model %.3g; GPU vs float clips %s (decoded CPU vs float clips %s)\n",
                variant_name(v).c_str(), d.angle, d.translation, d.model, g.summary().c_str(), vv.summary().c_str());
    check_no_validation_messages();
}

}  // namespace

TEST_CASE("GPU compact crowd (seed 7, 100 instances): serial, grid path", "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_crowd_on_gpu({HierarchyScheme::serial, true, true, true});
}
TEST_CASE("GPU compact crowd (seed 7, 100 instances): serial, grid path, 32-bit storage-buffer reads",
          "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_crowd_on_gpu({HierarchyScheme::serial, true, false, false});
}
TEST_CASE("GPU compact crowd (seed 7, 100 instances): serial, general path", "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_crowd_on_gpu({HierarchyScheme::serial, false, true, true});
}
TEST_CASE("GPU compact crowd (seed 7, 100 instances): levels", "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_crowd_on_gpu({HierarchyScheme::levels, true, true, true});
}
TEST_CASE("GPU compact crowd (seed 7, 100 instances): dispatch per level", "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_crowd_on_gpu({HierarchyScheme::dispatch_per_level, true, true, true});
}

namespace {

// Hand-made compact clips that reach the decoder's edges — a segment boundary (40 samples), a
// clip shorter than a segment (5), one sample (step 0), half turns both ways of storing them —
// each at 97 times from 0.5 s before its start to 0.5 s after its end, clamped and looped, on
// the given engine variants: against sample_cpu(decode(built)) within the float-key tolerances.
void check_edge_clips_on_gpu(std::initializer_list<Variant> variants) {
    AnimationSet set = one_clip_set(smooth_clip(40));
    set.clips.push_back(smooth_clip(5, 2));
    {
        std::vector<Track> tracks;
        tracks.push_back(make_track(0, TrackPath::rotation, Interpolation::linear, {0.5f}, axis_angle({1, 2, 3}, 0.7)));
        tracks.push_back(make_track(2, TrackPath::scale, Interpolation::linear, {0.5f}, {1.5f, 1.0f, 0.5f}));
        set.clips.push_back(Clip::build("single", std::move(tracks), 3));
    }
    set.clips.push_back(half_turn_clip(40, false));
    set.clips.push_back(half_turn_clip(40, true));
    BuildReport report;
    const GpuAnimationSet built = build(set, compress(), &report);
    for (std::size_t c = 0; c < report.clips.size(); ++c) {
        INFO("clip " << c << ": " << report.clips[c].note);
        REQUIRE(report.clips[c].compact);
    }
    std::vector<Instance> in;
    for (std::uint32_t c = 0; c < set.clips.size(); ++c)
        for (const WrapMode wrap : {WrapMode::clamp, WrapMode::loop})
            for (int i = 0; i <= 96; ++i) {
                const double t = double(set.clips[c].start_time) - 0.5 + (double(set.clips[c].duration()) + 1.0) * i / 96.0;
                in.push_back({0, c, float(t), wrap});
            }
    const PoseBatch cpu = sample_cpu(decode(built), in);
    const quatvk::Device device;  // shared by the variants
    for (const Variant& v : variants) {
        INFO(variant_name(v));
        AnimationEngine e(device, engine_options(v));
        e.upload(built);
        PoseBatch gpu;
        e.sample(in, gpu);
        const Diff d = compare(gpu, cpu);
        check_within(d);
        std::printf("measured compact GPU vs decoded CPU (edge clips, %s): rotation %.3g rad, translation %.3g, scale "
                    "%.3g, model %.3g\n", variant_name(v).c_str(), d.angle, d.translation, d.scale, d.model);
    }
    check_no_validation_messages();
}

}  // namespace

TEST_CASE("GPU compact edge clips (segment boundary, 5 samples, one sample, half turns), clamped and looped: serial, "
          "grid and general path",
          "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_edge_clips_on_gpu({{HierarchyScheme::serial, true, true, true}, {HierarchyScheme::serial, false, true, true}});
}
TEST_CASE("GPU compact edge clips (segment boundary, 5 samples, one sample, half turns), clamped and looped: levels "
          "and dispatch per level",
          "[anim][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_edge_clips_on_gpu({{HierarchyScheme::levels, true, true, true}, {HierarchyScheme::dispatch_per_level, true, true, true}});
}
