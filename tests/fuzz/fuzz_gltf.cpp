// libFuzzer harness: the glTF importer on arbitrary .gltf and .glb bytes (a file starting with
// "glTF" is written as .glb, anything else as .gltf), then what a user does with a loaded model:
// build the animation set, sample it on the CPU, and skin and morph every mesh at that pose
// (skin_cpu, LBS and DQS). Every failure must be a quatvk::Error with a
// printable one-line message; anything else (a crash, a sanitizer report, another exception,
// a hang) is a bug.
#include "fuzz_asset.hpp"
#include "fuzz_input.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quatvk;
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    static const std::filesystem::path gltf = fuzz::input_file(".gltf"), glb = fuzz::input_file(".glb");
    const std::filesystem::path& path = binary ? glb : gltf;
    fuzz::write_input(path, data, size);
    try {
        const gltf::Asset asset = gltf::load(path.string());
        fuzz::use_asset(asset);
    } catch (const Error& e) {
        if (std::strchr(e.what(), '\n')) __builtin_trap();  // messages are one line
    }
    return 0;
}
