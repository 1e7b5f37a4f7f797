// Test helper: what a production pipeline ships, made at test time from the shared models with
// gltfpack (found at configure time as QUATVK_GLTFPACK). Each (model, variant) is made once per
// test process, in the test's temporary folder. Where ../shared or gltfpack is absent, the
// functions say "skipped: …" (ctest then lists the test as skipped) and return an empty path.
#pragma once

#include "import/gltf_writer.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

namespace quatvk::test {

inline const std::filesystem::path& shared_gltf_dir() {
    static const std::filesystem::path dir = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";
    return dir;
}

// The shared model's original file, or "" (with the skip message) where ../shared is absent.
inline std::string shared_model(const std::string& model) {
    const auto path = shared_gltf_dir() / model / (model + ".glb");
    if (!std::filesystem::is_regular_file(path)) {
        WARN("skipped: " << path.string() << " is absent (the glTF sample models are not part of the project)");
        return {};
    }
    return path.string();
}

// The gltfpack options of each variant the tests use.
inline const std::map<std::string, std::string>& gltfpack_variants() {
    static const std::map<std::string, std::string> v = {
        {"default", ""},                               // KHR_mesh_quantization, gltfpack's defaults
        {"kn16", "-kn -ar 16 -at 16 -as 16"},          // named nodes kept, 16-bit animation
        {"c", "-c"},                                   // + EXT_meshopt_compression
        {"cc", "-cc"},                                 // + meshopt filters (OCTAHEDRAL, QUATERNION, EXPONENTIAL)
    };
    return v;
}

// `model` (a folder of ../shared/gltf) through gltfpack with `variant`'s options, as a .glb.
inline std::string gltfpack_file(const std::string& model, const std::string& variant) {
    const std::string source = shared_model(model);
    if (source.empty()) return {};
    const std::string gltfpack = QUATVK_GLTFPACK;
    if (gltfpack.empty() || !std::filesystem::exists(gltfpack)) {
        WARN("skipped: gltfpack is not installed (.ci/install-deps installs it)");
        return {};
    }
    static std::map<std::pair<std::string, std::string>, std::string> made;
    auto it = made.find({model, variant});
    if (it != made.end()) return it->second;
    const auto out = temp_dir() / (model + "." + variant + ".glb");
    const std::string cmd = "'" + gltfpack + "' -i '" + source + "' -o '" + out.string() + "' " +
                            gltfpack_variants().at(variant) + " >/dev/null 2>&1";
    INFO(cmd);
    REQUIRE(std::system(cmd.c_str()) == 0);
    REQUIRE(std::filesystem::is_regular_file(out));
    return made[{model, variant}] = out.string();
}

}  // namespace quatvk::test
