// The CLI's model-file dispatch compiled as in a quatvk built without the assimp importer.
#include "tools/commands.hpp"

#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace quatvk;

namespace {
std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "quatvk_test_without_assimp";
    std::filesystem::create_directories(dir);
    return dir / name;
}
}  // namespace

TEST_CASE("without assimp, a non-glTF model file is refused, naming the assimp export conversion", "[tools][assimp]") {
    const auto fbx = scratch("model.fbx");
    std::ofstream(fbx, std::ios::binary) << "Kaydara FBX Binary  \0\x1a\0";
    try {
        (void)tools::load_model_file(fbx.string());
        FAIL("loaded without error");
    } catch (const tools::UsageError& e) {
        const std::string msg = e.what();
        CHECK(msg == fbx.string() + ": not a glTF file, and this quatvk was built without the assimp importer (QUATVK_ASSIMP); "
                                    "convert it first: assimp export " + fbx.string() + " " + scratch("model.glb").string());
        CHECK(msg.find('\n') == std::string::npos);
    }
}

TEST_CASE("without assimp, glTF files still go to the glTF importer", "[tools][assimp]") {
    const auto bad = scratch("broken.gltf");
    std::ofstream(bad) << "{ not json";
    // The glTF importer's own refusal (an InvalidInput naming the file), not the conversion hint.
    CHECK_THROWS_AS(tools::load_model_file(bad.string()), InvalidInput);
    CHECK_THROWS_WITH(tools::load_model_file(bad.string()), Catch::StartsWith(bad.string() + ": "));
    // A glTF file under another extension is told by its first bytes: the glTF importer reads it
    // (and refuses it for what it lacks, not for its extension).
    const auto json = scratch("model.json");
    std::ofstream(json) << "  { \"asset\": {\"version\": \"2.0\"} }";
    CHECK_THROWS_WITH(tools::load_model_file(json.string()), json.string() + ": skeleton has no joints");
}
