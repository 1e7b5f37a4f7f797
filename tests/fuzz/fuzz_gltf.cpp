// libFuzzer harness: the glTF importer on arbitrary .gltf and .glb bytes (a file starting with
// "glTF" is written as .glb, anything else as .gltf), then what a user does with a loaded model:
// build the animation set and sample it on the CPU. Every failure must be a quatvk::Error with a
// printable one-line message; anything else (a crash, a sanitizer report, another exception,
// a hang) is a bug.
#include "fuzz_input.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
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
        if (asset.clips.empty() || asset.skeleton.joint_count() == 0) return 0;
        anim::AnimationSet set{{asset.skeleton}, asset.clips};
        (void)anim::build(set);
        std::vector<anim::Instance> instances;
        for (std::uint32_t c = 0; c < set.clips.size() && c < 4; ++c)
            for (float t : {set.clips[c].start_time, 0.5f * (set.clips[c].start_time + set.clips[c].end_time)})
                instances.push_back({0, c, t, anim::WrapMode::loop});
        (void)anim::sample_cpu(set, instances);
    } catch (const Error& e) {
        if (std::strchr(e.what(), '\n')) __builtin_trap();  // messages are one line
    }
    return 0;
}
