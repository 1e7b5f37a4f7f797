// Import through libassimp: FBX (binary and ASCII), BVH motion capture, Collada (.dae), DirectX
// .x, SMD and the other formats assimp reads, into the same gltf::Asset that gltf::load returns.
//
// An optional part, not in libquatvk: the library quatvk::assimp (CMake option QUATVK_ASSIMP, on
// when libassimp-dev is found; find_package(quatvk COMPONENTS assimp); pkg-config quatvk-assimp).
// The runtime library never links assimp. What is read from each format, and how assimp's quirks
// are handled: docs/animation.md.
// Threading: load() keeps no state between calls (one Assimp::Importer per call).
#pragma once

#include <quatvk/gltf.hpp>

#include <string>

namespace quatvk::assimp {

// Reads `path` with libassimp (format by content and extension) and converts the scene:
//  - every node a joint, parent before child; FBX pivot helpers (`<joint>_$AssimpFbx$_<part>`)
//    collapsed into their joint, their channels resampled at the union of their key times;
//  - bones: inverse bind matrices and up to 8 influences a vertex (more: the 8 largest kept,
//    rescaled to the same sum, with a note); meshes of triangles that are skinned or have morph
//    targets (anim meshes), as glTF's;
//  - animations: a Clip each, key times in seconds (ticks per second 0 read as 25, with a note);
//    pre/post states DEFAULT and CONSTANT hold the first and last keys, LINEAR and REPEAT are refused;
//  - FBX unit scale and axis metadata: applied once, above the roots, to meters and +Y up
//    (Asset::root_transform); other formats as assimp leaves them.
//  - BVH: every frame line must carry exactly the values the CHANNELS declare, all finite, and
//    rotations are computed from the file's angles in double precision (assimp's are float).
// Throws quatvk::InvalidInput whose message starts with the file name and names the node,
// channel, mesh or bone at fault (or quotes assimp's own error for a file it cannot read).
gltf::Asset load(const std::string& path);

}  // namespace quatvk::assimp
