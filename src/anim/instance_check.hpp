// The checks every sampler makes of an instance, with the same messages, and the time it samples:
// the CPU reference (sample_cpu.cpp) and the GPU sampler (sampling.cpp) call these, so the two
// cannot disagree on what is valid or on which time is sampled. Internal header.
#pragma once

#include <quatvk/animation.hpp>

#include <string>

namespace quatvk::anim::detail {

inline std::string instance_prefix(std::size_t i) { return "instance " + std::to_string(i) + ": "; }

// Skeleton and clip indices in range.
inline void check_instance_indices(std::size_t i, const Instance& x, std::size_t skeletons, std::size_t clips) {
    if (x.skeleton >= skeletons)
        throw InvalidInput(instance_prefix(i) + "skeleton " + std::to_string(x.skeleton) + " out of range (" +
                           std::to_string(skeletons) + " skeletons)");
    if (x.clip >= clips)
        throw InvalidInput(instance_prefix(i) + "clip " + std::to_string(x.clip) + " out of range (" +
                           std::to_string(clips) + " clips)");
}

// The clip animates joints [0, animated_joints); the instance's skeleton has `joints`.
inline void check_instance_joints(std::size_t i, const Instance& x, std::size_t animated_joints, std::size_t joints) {
    if (animated_joints > joints)
        throw InvalidInput(instance_prefix(i) + "clip " + std::to_string(x.clip) + " animates joint " +
                           std::to_string(animated_joints - 1) + " but skeleton " + std::to_string(x.skeleton) +
                           " has " + std::to_string(joints) + " joints");
}

// clip_time() of the instance, its errors (NaN, infinite with loop, unknown wrap) naming it.
inline float instance_time(std::size_t i, const Instance& x, float start, float end) {
    if (x.wrap != WrapMode::clamp && x.wrap != WrapMode::loop) throw InvalidInput(instance_prefix(i) + "unknown wrap mode");
    try {
        return clip_time(start, end, x.time, x.wrap);
    } catch (const InvalidInput& e) {
        throw InvalidInput(instance_prefix(i) + e.what());
    }
}

}  // namespace quatvk::anim::detail
