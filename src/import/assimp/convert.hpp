// Internal to the assimp importer: the conversion of an aiScene into a gltf::Asset, apart from
// reading the file, so that the tests and the fuzz harness can run it on scenes they build.
#pragma once

#include <quatvk/gltf.hpp>

#include <string>

struct aiScene;

namespace quatvk::assimp::detail {

// `scene` as assimp left it, or as a test built it: nothing in it is trusted (null pointers,
// counts, indices, names, numbers are all checked). `path` prefixes every message.
// Throws quatvk::InvalidInput("<path>: <what>").
gltf::Asset convert_scene(const aiScene& scene, const std::string& path);

// The name FBX pivot helpers carry between their joint's name and their part
// ("Knee_$AssimpFbx$_PreRotation" is a helper of "Knee").
inline constexpr const char* kPivotMarker = "_$AssimpFbx$_";

}  // namespace quatvk::assimp::detail
