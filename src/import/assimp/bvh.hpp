// Internal to the assimp importer: what quatvk checks and computes itself in a BVH file. assimp
// 5.2.5 accepts a frame line with more values than the CHANNELS declare, and builds rotations in
// float (up to 9.9e-7 rad from the file's angles on the CMU clips); here every line is checked and
// each joint's rotations are computed from the text's angles in double.
#pragma once

#include <quatvk/gltf.hpp>

#include <string>
#include <vector>

namespace quatvk::assimp::detail {

struct BvhJoint {
    std::string name;             // End Sites: "EndSite_<parent>", as assimp names them
    std::vector<int> rotation_axes;  // rotation channels in file order (0 = X, 1 = Y, 2 = Z)
    std::vector<std::size_t> rotation_columns;  // their columns in a frame line
};

struct BvhMotion {
    std::vector<BvhJoint> joints;  // depth-first, as written
    std::size_t channels = 0;      // values a frame line carries
    std::size_t frames = 0;        // declared by "Frames:"
    double frame_time = 0;         // "Frame Time:", seconds
    std::size_t extra_lines = 0;   // well-formed frame lines after the declared ones (ignored, as assimp does)
    std::vector<double> values;    // frames × channels
};

// Reads the HIERARCHY and every frame line. Throws InvalidInput naming the line: a frame line
// with more or fewer values than the CHANNELS declare, a value that is not a finite number, fewer
// frame lines than "Frames:" says, a malformed hierarchy.
BvhMotion read_bvh(const std::string& path);

// Replaces the rotation keys of the asset's clip with the file's angles converted in double
// (intrinsic, in the CHANNELS' order, degrees), and the times of every per-frame track with
// f × Frame Time rounded once (assimp's are f / float(1 / float(Frame Time)): a third of them
// one float step off). Joints are matched by name; the key count must be the frame count.
void apply_bvh_rotations(const BvhMotion& motion, gltf::Asset& asset);

}  // namespace quatvk::assimp::detail
