// glTF 2.0 import (through tinygltf): the node hierarchy as a Skeleton, animations as Clips.
// Threading: load() keeps no state between calls: files may be loaded on several threads at once.

#pragma once

#include <quatvk/animation.hpp>
#include <quatvk/mesh.hpp>

#include <glm/glm.hpp>

#include <map>
#include <string>
#include <vector>

namespace quatvk::gltf {

// Summary of one animation, for `quatvk info`.
struct AnimationSummary {
    std::string name;
    int rotation_channels = 0, translation_channels = 0, scale_channels = 0, weights_channels = 0;
    int ignored_channels = 0;  // channels without a target node (extension targets): not imported
    int step_channels = 0, linear_channels = 0, cubic_spline_channels = 0;
    std::size_t min_keys = 0, max_keys = 0;
    float start_time = 0, end_time = 0;
};

// How the file stores what was read, so that a user can see why a number looks as it does.
struct EncodingSummary {
    std::vector<std::string> extensions_used, extensions_required;
    // Quantized accessors read, e.g. "POSITION UNSIGNED_SHORT" or "rotation output normalized
    // SHORT" → how many. FLOAT and index data (JOINTS, vertex indices) are not counted.
    std::map<std::string, std::size_t> quantized;
    std::size_t sparse_accessors = 0;  // sparse accessors read
    // EXT_meshopt_compression bufferViews by mode and filter ("ATTRIBUTES", "ATTRIBUTES
    // QUATERNION", "TRIANGLES") → how many; all were decoded.
    std::map<std::string, std::size_t> meshopt_views;
};

struct Asset {
    std::string path;
    // What the file was: "glTF", or the assimp importer's name for it (quatvk/assimp.hpp).
    std::string format = "glTF";
    // What the importer applied above the file's roots (FBX units to meters and up axis to +Y,
    // folded into the root joints): identity for glTF and for files without such metadata. A
    // model-space pose of the file as written is inverse(root_transform) times the Asset's.
    glm::mat4 root_transform{1.0f};
    // Every node of the file is a joint, reordered parent-before-child.
    anim::Skeleton skeleton;
    std::vector<int> joint_of_node;  // glTF node index → joint index
    std::vector<int> node_of_joint;  // joint index → glTF node index
    std::vector<anim::Clip> clips;   // one per glTF animation, same order
    std::vector<AnimationSummary> animations;
    std::size_t skin_count = 0;      // glTF skins; their inverse bind matrices are in skeleton
    // Triangle primitives that are skinned (JOINTS_0 and WEIGHTS_0 on a node with a skin) or have
    // morph targets, in node order (a mesh on several nodes appears once per node), in bind space:
    // joints are our joint indices, skinning matrices the skeleton's (model · inverse bind);
    // node_joint is the node's joint, whose Skeleton::MorphSlot holds the weights. As stored
    // (dequantized by normalization only): a quantized file's positions are integers that its
    // inverse bind matrices (or node transforms) scale back, as the spec has them do. Normals from
    // the file, else per face from the base triangles (file_normals false). Other meshes are not
    // kept (a note says so).
    std::vector<anim::Mesh> meshes;
    EncodingSummary encodings;
    std::vector<std::string> notes;  // what was ignored, e.g. weights channels
};

// Loads a .gltf (with external .bin or data-URI buffers) or .glb file; the format is told by the
// file's first bytes. Throws quatvk::InvalidInput whose message starts with the file name and
// says what is wrong (truncated file, bad accessor, index out of range, non-increasing key times,
// NaN, zero rotation key, cycle in the hierarchy, ...).
//
// What it reads (details in src/import/gltf.cpp):
//  - nodes: TRS, or a matrix decomposed into TRS (refused if not affine, sheared or with a
//    zero-length column; a mirror becomes a negative x scale); every node becomes a joint,
//    depth-first from each root in node order (several roots and scenes are fine);
//  - skins: the inverse bind matrix of each joint node (identity for other nodes); if two skins
//    give one node different matrices the first skin's is kept and a note says so;
//  - morph targets: each node with a mesh with targets gets a Skeleton::MorphSlot (defaults:
//    node.weights, else mesh.weights, else 0); a target count that differs between the primitives
//    of a mesh, or from mesh/node weights or a weights channel, is refused, named;
//  - animations: rotation, translation and scale channels become Tracks (source_channel = the
//    channel's index in the file); weights channels become WeightTracks (K = the node's target
//    count); channels without a target node are ignored with a note; rotation outputs may be FLOAT or normalized BYTE/UNSIGNED_BYTE/SHORT/
//    UNSIGNED_SHORT; key times FLOAT; sparse accessors and strided bufferViews are read.
//  - meshes: POSITION, NORMAL, TANGENT, TEXCOORD_0, JOINTS_0/1, WEIGHTS_0/1 and the targets'
//    POSITION/NORMAL/TANGENT deltas, in every attribute encoding of glTF 2.0 and
//    KHR_mesh_quantization (quantized and normalized integers, sparse); refused, naming the
//    accessor: a joint out of the skin, influence weights that are negative, NaN or sum to 0,
//    NaN deltas; EXT_meshopt_compression bufferViews are decoded with
//    libmeshoptimizer (filters included); the fallback buffer is never read.
// Images are never decoded. A required extension other than KHR_mesh_quantization,
// EXT_meshopt_compression and those of textures and materials is refused, named.
Asset load(const std::string& path);

}  // namespace quatvk::gltf
