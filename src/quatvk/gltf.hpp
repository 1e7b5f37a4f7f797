// glTF 2.0 import (through tinygltf): the node hierarchy as a Skeleton, animations as Clips.
#pragma once

#include <quatvk/animation.hpp>

#include <string>
#include <vector>

namespace quatvk::gltf {

// Summary of one animation, for `quatvk info`.
struct AnimationSummary {
    std::string name;
    int rotation_channels = 0, translation_channels = 0, scale_channels = 0;
    int ignored_channels = 0;  // weights (morph targets) channels: not imported
    int step_channels = 0, linear_channels = 0, cubic_spline_channels = 0;
    std::size_t min_keys = 0, max_keys = 0;
    float start_time = 0, end_time = 0;
};

struct Asset {
    std::string path;
    // Every node of the file is a joint, reordered parent-before-child.
    anim::Skeleton skeleton;
    std::vector<int> joint_of_node;  // glTF node index → joint index
    std::vector<int> node_of_joint;  // joint index → glTF node index
    std::vector<anim::Clip> clips;   // one per glTF animation, same order
    std::vector<AnimationSummary> animations;
    std::size_t skin_count = 0;      // glTF skins; their inverse bind matrices are in skeleton
    std::vector<std::string> notes;  // what was ignored, e.g. weights channels
};

// Loads a .gltf (with external .bin) or .glb file. Throws quatvk::InvalidInput whose message
// starts with the file name and says what is wrong (truncated file, bad accessor, index out of
// range, non-increasing key times, NaN, zero rotation key, cycle in the hierarchy, ...).
Asset load(const std::string& path);

}  // namespace quatvk::gltf
