// `quatvk build FILE -o FILE.qvk [--compress ...]`: a model's skeleton and animations validated
// and packed into a .qvk file (anim::build, anim::save), with the compression report.
#include "tools/commands.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace quatvk::tools {

namespace {

struct BuildCommand {
    std::string file, output;
    bool compress = false;
    double error = 0, shell = 0, unit = 0, rate = 30;  // 0: not given
};

int run_build(const BuildCommand& o) {
    const gltf::Asset asset = load_model_file(o.file);
    if (asset.clips.empty()) throw UsageError(o.file + ": the file has no animations");
    if (!o.compress && (o.error != 0 || o.shell != 0 || o.unit != 0))
        throw UsageError("--error, --shell and --unit go with --compress");
    const anim::AnimationSet authored{{asset.skeleton}, asset.clips};
    anim::BuildOptions options;
    anim::BuildReport report;
    if (o.compress) options.compress = compress_options(asset, o.error, o.shell, o.unit, o.rate);
    const auto t0 = std::chrono::steady_clock::now();
    const anim::GpuAnimationSet set = anim::build(authored, options, &report);
    const double build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    try {
        anim::save(set, o.output);
    } catch (const Error& e) {
        throw UsageError(std::string("-o ") + e.what());
    }
    std::cout << "wrote " << o.output << ": " << set.skeleton_count() << " skeleton, " << set.joint_count()
              << " joints, " << set.clip_count() << " clip(s), "
              << std::filesystem::file_size(o.output) << " bytes\n";
    if (!o.compress) return 0;
    const anim::GpuAnimationSet plain = anim::build(authored);
    const anim::CompressOptions& c = options.compress;
    std::printf("compressed: error bound %.4g, shell %.4g (the file's units), resampling %.4g Hz\n", c.error, c.shell, c.rate);
    std::size_t before = 0, after = 0;
    double raw = 0;  // ACL's raw size: 10 floats per bone per sample
    for (const anim::ClipBuildReport& r : report.clips) raw += 40.0 * r.joints * std::max<std::uint32_t>(r.samples, 1);
    for (std::size_t i = 0; i < report.clips.size(); ++i) {
        const anim::ClipBuildReport& r = report.clips[i];
        const std::size_t b0 = plain.clip_bytes(i), b1 = set.clip_bytes(i);
        before += b0;
        after += b1;
        const double bone_samples = double(r.joints) * double(std::max<std::uint32_t>(r.samples, 1));
        std::printf("  clip %zu '%s': %s", i, asset.clips[i].name.c_str(), r.compact ? "compact" : "float keys");
        if (r.compact || r.samples)
            std::printf(", %u samples at %.6g Hz%s", r.samples, r.rate, r.resampled ? " (resampled)" : "");
        std::printf(", %zu -> %zu bytes", b0, b1);
        if (r.compact)
            std::printf(" (%.3g B per bone-sample, %.2f:1 to raw), tracks: %u rest, %u constant, %u animated; error max %.3g p99 %.3g",
                        double(b1) / bone_samples, 40.0 * bone_samples / double(b1), r.default_tracks, r.constant_tracks,
                        r.animated_tracks, r.max_error, r.p99_error);
        if (!r.note.empty()) std::printf("; %s", r.note.c_str());
        std::printf("\n");
    }
    std::printf("clips: %zu -> %zu bytes (%.2fx smaller); built in %.3f s, one thread (%.1f MB/s of raw)\n", before, after,
                after ? double(before) / double(after) : 0.0, build_seconds, raw / build_seconds / 1e6);
    std::fflush(stdout);
    return 0;
}

}  // namespace

void add_build_command(CLI::App& app, Action& action) {
    auto bo = std::make_shared<BuildCommand>();
    auto b = app.add_subcommand("build", "Validate and pack a glTF file's skeleton and animations into a .qvk file "
                                         "that the GPU sampler loads without re-checking (anim::build, anim::save)");
    b->add_option("file", bo->file, ".gltf/.glb, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    b->add_option("-o,--output", bo->output, "output .qvk file")->required();
    add_compress_options(b, bo->compress, bo->error, bo->shell, bo->unit, bo->rate);
    b->callback([&action, bo] { action = [bo] { return run_build(*bo); }; });
}

}  // namespace quatvk::tools
