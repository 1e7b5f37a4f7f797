// quatvk::assimp::load: the only file that runs assimp's Importer. See include/quatvk/assimp.hpp.
#include <quatvk/assimp.hpp>

#include "import/assimp/bvh.hpp"
#include "import/assimp/convert.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>

namespace quatvk::assimp {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

gltf::Asset load(const std::string& path) {
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe) throw InvalidInput(path + ": cannot open the file");
    }
    std::optional<detail::BvhMotion> bvh;
    if (lower_extension(path) == ".bvh") bvh = detail::read_bvh(path);

    Assimp::Importer importer;
    // Pivots kept as $AssimpFbx$ helper nodes, which convert_scene collapses into their joints.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    // Triangles only (polygons split, points and lines apart), FBX's per-corner vertices shared,
    // and assimp's own consistency check. Not LimitBoneWeights: quatvk keeps 8 influences.
    const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices |
                           aiProcess_ValidateDataStructure;
    const aiScene* scene = importer.ReadFile(path, flags);
    if (!scene) throw InvalidInput(path + ": assimp cannot read it: " + importer.GetErrorString());
    gltf::Asset asset = detail::convert_scene(*scene, path);
    if (bvh) {
        detail::apply_bvh_rotations(*bvh, asset);
        if (bvh->extra_lines)
            asset.notes.push_back(std::to_string(bvh->extra_lines) + " frame line(s) after the " + std::to_string(bvh->frames) +
                                  " that 'Frames:' declares ignored (as assimp does)");
    }
    return asset;
}

}  // namespace quatvk::assimp
