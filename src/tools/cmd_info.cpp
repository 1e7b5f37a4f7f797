// `quatvk info FILE`: a model file's skeleton, meshes, animations and encodings, or what a .qvk
// built set holds.
#include "tools/commands.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace quatvk::tools {

namespace {

int run_info_built(const std::string& file) {
    const anim::GpuAnimationSet set = anim::load(file);
    std::ostringstream out;
    out << file << ": built animation set (format " << anim::gpu_animation_format_version << ")\n";
    out << "skeletons: " << set.skeleton_count() << "\n";
    for (std::size_t s = 0; s < set.skeleton_count(); ++s) {
        out << "  " << s << ": " << set.skeletons()[s].joints << " joints, depth " << set.skeleton_depth(s)
            << (set.skeletons()[s].has_bind ? ", inverse bind matrices" : "");
        if (set.skeletons()[s].weights) out << ", " << set.skeletons()[s].weights << " morph weights";
        out << "\n";
    }
    out << "clips: " << set.clip_count() << "\n";
    for (std::size_t c = 0; c < set.clip_count(); ++c) {
        const auto& summary = set.clips()[c];
        int paths[3] = {0, 0, 0};
        for (std::uint32_t j = 0; j < summary.min_joints; ++j)
            for (int p = 0; p < 3; ++p) paths[p] += set.animates(c, j, anim::TrackPath(p));
        const char* keys = summary.compact ? "compact keys" : set.features().has_quantized ? "float or 48-bit quantized keys" : "float keys";
        out << "  " << c << ": tracks (rotation " << paths[0] << ", translation " << paths[1] << ", scale "
            << paths[2] << ")" << (summary.compact ? ", compact (uniform samples)" : summary.grid ? ", grid (one key-time array)" : "")
            << "; " << format_float(summary.start) << "-" << format_float(summary.end) << " s (duration "
            << format_float(summary.end - summary.start) << " s); " << keys << ", " << set.clip_bytes(c) << " bytes\n";
    }
    out << "slerp series terms: " << set.features().slerp_terms << "\n";
    out << "bytes: " << set.bytes() << " (keys " << set.key_bytes() << ")\n";
    std::cout << out.str() << std::flush;
    return 0;
}

int run_info(const std::string& file) {
    if (anim::is_gpu_animation_file(file)) return run_info_built(file);
    gltf::Asset asset = load_model_file(file);
    const anim::Skeleton& sk = asset.skeleton;
    std::size_t roots = std::count(sk.parents.begin(), sk.parents.end(), -1);
    std::ostringstream out;
    out << file << "\n";
    if (asset.format != "glTF") out << "format: " << asset.format << " (through assimp)\n";
    if (asset.root_transform != glm::mat4(1.0f)) {
        out << "root transform (units to meters, +Y up) applied above the roots: rows";
        for (int r = 0; r < 3; ++r) {
            out << (r ? "; " : " ");
            for (int c = 0; c < 4; ++c) out << (c ? " " : "") << format_float(asset.root_transform[c][r]);
        }
        out << "\n";
    }
    out << "joints: " << sk.joint_count() << " (all nodes), roots " << roots << ", depth " << sk.depth()
        << ", skins " << asset.skin_count << (sk.inverse_bind.empty() ? "" : " (inverse bind matrices per joint)")
        << "\n";
    std::size_t vertices = 0, triangles = 0, skinned = 0, morphed = 0;
    for (const auto& m : asset.meshes) {
        vertices += m.positions.size(), triangles += m.indices.size() / 3;
        skinned += m.skinned;
        morphed += !m.targets.empty();
    }
    if (!asset.meshes.empty())
        out << "meshes: " << asset.meshes.size() << " primitive(s), " << skinned << " skinned, " << morphed
            << " with morph targets (" << vertices << " vertices, " << triangles << " triangles)\n";
    if (!sk.morph_slots.empty()) out << "morph weights: " << sk.weight_count() << " per instance, " << sk.morph_slots.size() << " node(s)\n";
    out << "animations: " << asset.animations.size() << "\n";
    for (std::size_t i = 0; i < asset.animations.size(); ++i) {
        const gltf::AnimationSummary& s = asset.animations[i];
        int channels = s.rotation_channels + s.translation_channels + s.scale_channels + s.weights_channels;
        out << "  " << i << " '" << s.name << "': " << channels << " channels (rotation " << s.rotation_channels
            << ", translation " << s.translation_channels << ", scale " << s.scale_channels;
        if (s.weights_channels) out << ", weights " << s.weights_channels;
        out << ")";
        if (s.ignored_channels) out << " + " << s.ignored_channels << " ignored";
        out << "; ";
        std::string kinds;
        auto kind = [&](const char* name, int n) {
            if (n) kinds += (kinds.empty() ? "" : ", ") + std::string(name) + " " + std::to_string(n);
        };
        kind("LINEAR", s.linear_channels);
        kind("STEP", s.step_channels);
        kind("CUBICSPLINE", s.cubic_spline_channels);
        out << (kinds.empty() ? "no channels" : kinds);
        if (channels) {
            out << "; keys " << s.min_keys;
            if (s.max_keys != s.min_keys) out << "-" << s.max_keys;
        }
        out << "; " << format_float(s.start_time) << "-" << format_float(s.end_time) << " s (duration "
            << format_float(s.end_time - s.start_time) << " s)\n";
    }
    // How the numbers are stored: a quantized or compressed file reads differently from a float one.
    const gltf::EncodingSummary& enc = asset.encodings;
    auto join = [](const std::vector<std::string>& v) {
        std::string t;
        for (const auto& e : v) t += (t.empty() ? "" : ", ") + e;
        return t.empty() ? std::string("none") : t;
    };
    auto counts = [](const std::map<std::string, std::size_t>& m) {
        std::string t;
        for (const auto& [k, n] : m) t += (t.empty() ? "" : ", ") + k + " (" + std::to_string(n) + ")";
        return t.empty() ? std::string("none") : t;
    };
    if (asset.format == "glTF") {  // how a glTF file stores its data; an assimp import has none of it
        out << "extensions: required " << join(enc.extensions_required) << "; used " << join(enc.extensions_used) << "\n";
        out << "encodings: quantized " << counts(enc.quantized) << "; sparse accessors " << enc.sparse_accessors
            << "; meshopt-compressed bufferViews " << counts(enc.meshopt_views) << "\n";
    }
    for (const std::string& n : asset.notes) out << "note: " << n << "\n";
    std::cout << out.str() << std::flush;
    return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Action& action) {
    auto file = std::make_shared<std::string>();
    auto i = app.add_subcommand("info", "Print a glTF file's animations, channels, keys, joints and depth");
    i->add_option("file", *file, ".gltf, .glb, a .qvk built set, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    i->callback([&action, file] { action = [file] { return run_info(*file); }; });
}

}  // namespace quatvk::tools
