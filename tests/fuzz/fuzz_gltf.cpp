// libFuzzer harness: the glTF importer on arbitrary .gltf and .glb bytes (a file starting with
// "glTF" is written as .glb, anything else as .gltf), then what a user does with a loaded model:
// build the animation set, sample it on the CPU, and skin and morph every mesh at that pose
// (skin_cpu, LBS and DQS). Every failure must be a quatvk::Error with a
// printable one-line message; anything else (a crash, a sanitizer report, another exception,
// a hang) is a bug.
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
        if (asset.clips.empty() || asset.skeleton.joint_count() == 0) return 0;
        anim::AnimationSet set{{asset.skeleton}, asset.clips};
        (void)anim::build(set);
        std::vector<anim::Instance> instances;
        for (std::uint32_t c = 0; c < set.clips.size() && c < 4; ++c)
            for (float t : {set.clips[c].start_time, 0.5f * (set.clips[c].start_time + set.clips[c].end_time)})
                instances.push_back({0, c, t, anim::WrapMode::loop});
        const anim::PoseBatch pose = anim::sample_cpu(set, instances);
        for (const anim::Mesh& mesh : asset.meshes) {
            mesh.validate(asset.skeleton.joint_count());
            std::vector<anim::SkinnedVertex> out(mesh.vertex_count());
            const std::ptrdiff_t slot = asset.skeleton.weight_offset(mesh.node_joint);
            std::span<const float> weights;
            if (!mesh.targets.empty() && slot >= 0)
                weights = std::span<const float>(pose.weights).subspan(pose.first_weight[0] + std::size_t(slot), mesh.targets.size());
            const std::span<const anim::Mat3x4> skinning(pose.skinning.data() + pose.first_joint[0], asset.skeleton.joint_count());
            for (anim::SkinningMethod m : {anim::SkinningMethod::lbs, anim::SkinningMethod::dqs})
                (void)anim::skin_cpu(mesh, skinning, weights, m, out);
        }
    } catch (const Error& e) {
        if (std::strchr(e.what(), '\n')) __builtin_trap();  // messages are one line
    }
    return 0;
}
