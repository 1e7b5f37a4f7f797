// Helpers shared by the animation tests: tiny skeletons and clips, and comparisons.
#pragma once

#include "anim/set_access.hpp"
#include <quatvk/anim_build.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace anim_test {

using namespace quatvk::anim;

// The project's one rotation metric, quatvk::angle_between (the rotation angle, q ≡ −q),
// evaluated in double so that float inputs are compared without float rounding of their own.
inline double angle_between(const glm::quat& a, const glm::quat& b) {
    return quatvk::angle_between(glm::dquat(a), glm::dquat(b));
}

inline glm::quat quat_xyzw(float x, float y, float z, float w) { return glm::quat(w, x, y, z); }

inline Skeleton chain_skeleton(std::size_t joints) {
    Skeleton s;
    for (std::size_t j = 0; j < joints; ++j) {
        s.parents.push_back(static_cast<int>(j) - 1);
        s.rest_pose.push_back({});
    }
    return s;
}

inline Track make_track(int joint, TrackPath path, Interpolation interp, std::vector<float> times,
                        std::vector<float> values) {
    Track t;
    t.joint = joint;
    t.path = path;
    t.interpolation = interp;
    t.times = std::move(times);
    t.values = std::move(values);
    return t;
}

// Samples joint 0..n of a one-instance batch.
inline PoseBatch sample_one(const Skeleton& s, const Clip& c, float time, WrapMode wrap = WrapMode::clamp) {
    AnimationSet set;
    set.skeletons.push_back(s);
    set.clips.push_back(c);
    const Instance in{0, 0, time, wrap};
    return sample_cpu(set, std::span<const Instance>(&in, 1));
}

// GPU poses against a CPU reference of the same keys: quatvk::check, the one pose metric, and
// its stated bounds (check::pose_bounds: local rotation angle 1e-6 rad, local translation and
// scale 1e-6, model/skinning matrix elements 1e-5 relative to the matrix's largest element, at
// least 1).
using quatvk::check::matrix_difference;
using quatvk::check::pose_bounds;
using Diff = quatvk::check::PoseError;

inline Diff compare(const PoseBatch& gpu, const PoseBatch& cpu) { return quatvk::check::compare_poses(gpu, cpu); }

inline void check_within(const Diff& d, const quatvk::check::PoseBounds& bounds = pose_bounds) {
    CHECK(d.angle <= bounds.angle);
    CHECK(d.translation <= bounds.translation);
    CHECK(d.scale <= bounds.translation);
    CHECK(d.model <= bounds.matrix);
    CHECK(d.skinning <= bounds.matrix);
}

// Two poses of the same batch are the same bits (matrices, local rotations, translations, scales).
inline void check_bitwise_equal(const PoseBatch& a, const PoseBatch& b) {
    REQUIRE(a.first_joint == b.first_joint);
    REQUIRE(a.model.size() == b.model.size());
    REQUIRE(a.local.size() == b.local.size());
    for (std::size_t j = 0; j < a.model.size(); ++j) {
        CHECK(matrix_difference(a.model[j], b.model[j]) == 0.0);
        CHECK(matrix_difference(a.skinning[j], b.skinning[j]) == 0.0);
    }
    for (std::size_t j = 0; j < a.local.size(); ++j) {
        CHECK(angle_between(a.local[j].rotation, b.local[j].rotation) == 0.0);
        CHECK(a.local[j].translation == b.local[j].translation);
        CHECK(a.local[j].scale == b.local[j].scale);
    }
}

// The descriptor of (clip, joint, path) in a built set, or null where the joint has no track.
inline const glm::uvec4* descriptor(const GpuAnimationSet& b, std::size_t clip, int joint, TrackPath path) {
    const glm::uvec4 c0 = detail::arrays(b).clips[2 * clip];
    if (static_cast<std::uint32_t>(joint) >= c0.y) return nullptr;
    const glm::uvec4& d = detail::arrays(b).tracks[c0.x + 3u * static_cast<std::uint32_t>(joint) + static_cast<std::uint32_t>(path)];
    return (d.z & 0xffffffu) ? &d : nullptr;
}
// Whether a descriptor's keys are quantized (shaders/shared.h QUATVK_TRACK_QUANTIZED, flags << 24).
inline bool quantized(const glm::uvec4& d) { return ((d.z >> 24) & 8u) != 0; }

}  // namespace anim_test
