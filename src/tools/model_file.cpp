// The one way the CLI opens a model file: glTF through gltf::load, anything else through the
// assimp importer where this quatvk has it (QUATVK_ASSIMP), else a UsageError naming the
// conversion that makes a glTF file of it.
#include "tools/commands.hpp"

#include <quatvk/gltf.hpp>
#ifdef QUATVK_HAVE_ASSIMP
#include <quatvk/assimp.hpp>
#endif

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace quatvk::tools {

namespace {

// glTF by its extension, or by its first bytes ("glTF" for .glb, '{' for a .gltf's JSON).
bool is_gltf_file(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".gltf" || ext == ".glb") return true;
    std::ifstream in(path, std::ios::binary);
    char head[4] = {};
    in.read(head, 4);
    if (in.gcount() == 4 && std::memcmp(head, "glTF", 4) == 0) return true;
    std::size_t i = 0;
    while (i < std::size_t(in.gcount()) && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
    return in.gcount() > 0 && i < std::size_t(in.gcount()) && head[i] == '{';
}

}  // namespace

gltf::Asset load_model_file(const std::string& file) {
    if (is_gltf_file(file) || !std::filesystem::exists(file)) return gltf::load(file);
#ifdef QUATVK_HAVE_ASSIMP
    return assimp::load(file);
#else
    const std::string glb = std::filesystem::path(file).replace_extension(".glb").string();
    throw UsageError(file + ": not a glTF file, and this quatvk was built without the assimp importer (QUATVK_ASSIMP); "
                            "convert it first: assimp export " + file + " " + glb);
#endif
}

}  // namespace quatvk::tools
