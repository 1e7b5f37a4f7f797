// glTF and built-set subcommands of the quatvk CLI:
//   quatvk sample FILE [--animation N] --times T1,T2,... [--device gpu|cpu] [--model-space | --weights] --csv OUT
//   quatvk info FILE
//   quatvk build FILE.gltf -o FILE.qvk
// FILE is a .gltf/.glb, or a .qvk built set (anim_build.hpp), told apart by the .qvk header.
// Numbers are printed as the shortest text that reads back as the same float.
#include "tools/commands.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace quatvk::tools {

namespace {

struct SampleOptions {
    std::string file;
    int animation = 0;
    std::string times;
    std::string device = "gpu";
    bool model_space = false;
    bool weights = false;
    std::string csv;
};

std::vector<float> parse_times(const std::string& text) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : text) {
        if (c == ',') {
            parts.push_back(cur);
            cur.clear();
        } else if (c != ' ') {
            cur += c;
        }
    }
    parts.push_back(cur);
    std::vector<double> numbers;
    try {
        numbers = parse_numbers(parts);
    } catch (const UsageError& e) {
        throw UsageError(std::string("--times: ") + e.what());
    }
    std::vector<float> out;
    for (double v : numbers) out.push_back(static_cast<float>(v));
    return out;
}

anim::PoseBatch sample(const gltf::Asset& asset, int animation, const std::vector<float>& times,
                       const std::string& device) {
    anim::AnimationSet set{{asset.skeleton}, asset.clips};
    std::vector<anim::Instance> instances;
    instances.reserve(times.size());
    for (float t : times) instances.push_back({0, std::uint32_t(animation), t, anim::WrapMode::clamp});
    if (device == "cpu") return anim::sample_cpu(set, instances);
    anim::AnimationEngine gpu;  // key lookup, interpolation and hierarchy in one submission
    gpu.upload(set);
    anim::PoseBatch pose;
    gpu.sample(instances, pose);
    return pose;
}

// A .qvk built set holds what the GPU reads, not the glTF nodes and channels: rows name joints.
// animation,joint,time,x,y,z,w per animated rotation, or animation,joint,time,m00..m23 per joint.
int run_sample_built(const SampleOptions& o, const std::vector<float>& times) {
    if (o.weights)
        throw UsageError(o.file + " is a built set: --weights rows name glTF channels and nodes, which it does not "
                                  "keep; sample the glTF file it was built from");
    const anim::GpuAnimationSet set = anim::load(o.file);
    if (set.clip_count() == 0) throw UsageError(o.file + ": the set has no clips");
    if (set.skeleton_count() != 1)
        throw UsageError(o.file + ": " + std::to_string(set.skeleton_count()) +
                         " skeletons; quatvk sample reads sets of one skeleton");
    if (o.animation < 0 || std::size_t(o.animation) >= set.clip_count())
        throw UsageError("--animation " + std::to_string(o.animation) + ": " + o.file + " has " +
                         std::to_string(set.clip_count()) + " clip(s), 0 to " + std::to_string(set.clip_count() - 1));
    const auto& clip = set.clips()[std::size_t(o.animation)];
    std::vector<anim::Instance> instances;
    for (float t : times) instances.push_back({0, std::uint32_t(o.animation), t, anim::WrapMode::clamp});
    anim::PoseBatch pose;
    if (o.device == "cpu") {  // the CPU reference of what the set holds (anim::decode), as the GPU decodes it
        pose = anim::sample_cpu(anim::decode(set), instances);
    } else {
        anim::AnimationEngine gpu;
        gpu.upload(set);
        gpu.sample(instances, pose);
    }
    const std::uint32_t joints = set.skeletons()[0].joints;
    auto clamped = [&](float t) { return format_float(std::clamp(t, clip.start, clip.end)); };
    std::ostringstream out;
    if (o.model_space) {
        out << "animation,joint,time";
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) out << ",m" << r << c;
        out << '\n';
        for (std::uint32_t j = 0; j < joints; ++j)
            for (std::size_t i = 0; i < times.size(); ++i) {
                const anim::Mat3x4& m = pose.model[pose.first_joint[i] + j];
                out << o.animation << ',' << j << ',' << clamped(times[i]);
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 4; ++c) out << ',' << format_float(m.rows[r][c]);
                out << '\n';
            }
    } else {
        // Animated rotations.
        out << "animation,joint,time,x,y,z,w\n";
        for (std::uint32_t j = 0; j < clip.min_joints; ++j) {
            if (!set.animates(std::size_t(o.animation), j, anim::TrackPath::rotation)) continue;
            for (std::size_t i = 0; i < times.size(); ++i) {
                const glm::quat& q = pose.local[pose.first_joint[i] + j].rotation;
                out << o.animation << ',' << j << ',' << clamped(times[i]) << ',' << format_float(q.x) << ','
                    << format_float(q.y) << ',' << format_float(q.z) << ',' << format_float(q.w) << '\n';
            }
        }
    }
    write_csv(o.csv, out.str());
    return 0;
}

int run_sample(const SampleOptions& o) {
    if (o.device != "cpu" && o.device != "gpu")
        throw UsageError("--device: unknown device '" + o.device + "' (expected gpu or cpu)");
    if (o.weights && o.model_space) throw UsageError("--weights and --model-space: choose one output");
    std::vector<float> times = parse_times(o.times);
    if (anim::is_gpu_animation_file(o.file)) return run_sample_built(o, times);
    gltf::Asset asset = load_model_file(o.file);
    if (asset.clips.empty()) throw UsageError(o.file + ": the file has no animations");
    if (o.animation < 0 || std::size_t(o.animation) >= asset.clips.size())
        throw UsageError("--animation " + std::to_string(o.animation) + ": " + o.file + " has " +
                         std::to_string(asset.clips.size()) + " animation(s), 0 to " +
                         std::to_string(asset.clips.size() - 1));
    const anim::Clip& clip = asset.clips[std::size_t(o.animation)];
    anim::PoseBatch pose = sample(asset, o.animation, times, o.device);

    // (Built with a stream: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.)
    std::ostringstream out;
    if (o.model_space) {
        out << "animation,node,time";
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) out << ",m" << r << c;
        out << '\n';
        for (std::size_t node = 0; node < asset.joint_of_node.size(); ++node) {
            std::size_t j = std::size_t(asset.joint_of_node[node]);
            for (std::size_t i = 0; i < times.size(); ++i) {
                const anim::Mat3x4& m = pose.model[pose.first_joint[i] + j];
                out << o.animation << ',' << node << ','
                    << format_float(anim::clip_time(clip, times[i], anim::WrapMode::clamp));
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 4; ++c) out << ',' << format_float(m.rows[r][c]);
                out << '\n';
            }
        }
    } else if (o.weights) {
        // One row per weights channel (file order) and time: the K weights of its node's slot.
        std::vector<const anim::WeightTrack*> channels;
        for (const auto& t : clip.weight_tracks) channels.push_back(&t);
        std::sort(channels.begin(), channels.end(), [](const anim::WeightTrack* x, const anim::WeightTrack* y) {
            return x->source_channel < y->source_channel;
        });
        std::uint32_t most = 0;
        for (const auto& slot : asset.skeleton.morph_slots) most = std::max(most, std::uint32_t(slot.defaults.size()));
        out << "animation,channel,node,time";
        for (std::uint32_t k = 0; k < most; ++k) out << ",w" << k;
        out << '\n';
        for (const anim::WeightTrack* t : channels) {
            const std::size_t slot = std::size_t(asset.skeleton.weight_offset(t->joint));
            for (std::size_t i = 0; i < times.size(); ++i) {
                out << o.animation << ',' << t->source_channel << ',' << asset.node_of_joint[std::size_t(t->joint)]
                    << ',' << format_float(anim::clip_time(clip, times[i], anim::WrapMode::clamp));
                for (std::uint32_t k = 0; k < t->targets; ++k)
                    out << ',' << format_float(pose.weights[pose.first_weight[i] + slot + k]);
                out << '\n';
            }
        }
    } else {
        std::vector<const anim::Track*> rotations;
        for (const auto& t : clip.tracks)
            if (t.path == anim::TrackPath::rotation) rotations.push_back(&t);
        std::sort(rotations.begin(), rotations.end(),
                  [](const anim::Track* x, const anim::Track* y) { return x->source_channel < y->source_channel; });
        out << "animation,channel,node,time,x,y,z,w\n";
        for (const anim::Track* t : rotations) {
            for (std::size_t i = 0; i < times.size(); ++i) {
                const glm::quat& q = pose.local[pose.first_joint[i] + std::size_t(t->joint)].rotation;
                out << o.animation << ',' << t->source_channel << ',' << asset.node_of_joint[std::size_t(t->joint)]
                    << ',' << format_float(anim::clip_time(clip, times[i], anim::WrapMode::clamp)) << ','
                    << format_float(q.x) << ',' << format_float(q.y) << ',' << format_float(q.z) << ','
                    << format_float(q.w) << '\n';
            }
        }
    }
    const std::string text = out.str();
    write_csv(o.csv, text);
    return 0;
}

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

struct BuildCommand {
    std::string file, output;
    bool compress = false;
    double error = 0, shell = 0, unit = 0, rate = 30;  // 0: not given
};

}  // namespace

// --compress's bound and shell in the asset's units: given, or the defaults (0.01 cm, 3 cm) over
// the file's unit (glTF and FBX are meters after import; other formats need --unit).
anim::CompressOptions compress_options(const gltf::Asset& asset, double error, double shell, double unit, double rate) {
    anim::CompressOptions c;
    c.enabled = true;
    c.rate = rate;
    if (unit < 0 || (unit != 0 && !std::isfinite(unit))) throw UsageError("--unit must be a finite number of meters > 0");
    const bool meters = asset.format == "glTF" || asset.format.find("FBX") != std::string::npos;
    if (unit == 0 && !meters && (error == 0 || shell == 0))
        throw UsageError(asset.path + ": a " + asset.format +
                         " file has no unit; give --unit (meters per unit; CMU BVH: 0.0564) or both --error and --shell");
    const double u = unit != 0 ? unit : 1.0;
    c.error = error != 0 ? error : 1e-4 / u;
    c.shell = shell != 0 ? shell : 0.03 / u;
    if (!(std::isfinite(c.error) && c.error > 0)) throw UsageError("--error must be finite and > 0");
    if (!(std::isfinite(c.shell) && c.shell > 0)) throw UsageError("--shell must be finite and > 0");
    if (!(std::isfinite(c.rate) && c.rate > 0 && c.rate <= 10000)) throw UsageError("--rate must be in (0, 10000] Hz");
    return c;
}

anim::BuildOptions keys_of(const gltf::Asset& asset, bool compress, double error, double shell, double unit, double rate) {
    anim::BuildOptions o;
    if (!compress && (error != 0 || shell != 0 || unit != 0)) throw UsageError("--error, --shell and --unit go with --compress");
    if (compress) o.compress = compress_options(asset, error, shell, unit, rate);
    return o;
}

void add_compress_options(CLI::App* cmd, bool& compress, double& error, double& shell, double& unit, double& rate) {
    // A given value is finite and > 0 (0, the default, then means "not given").
    const CLI::Validator positive(
        [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == 0 && std::isfinite(v) && v > 0 ? std::string()
                                                                                  : "must be a finite number > 0, got '" + text + "'";
        },
        "> 0");
    cmd->add_flag("--compress", compress,
                  "compact keys (anim::CompressOptions): a bit count per track and segment, within a virtual-vertex error");
    cmd->add_option("--error", error, "with --compress: max virtual-vertex error in the file's units (default 0.01 cm)")->check(positive);
    cmd->add_option("--shell", shell, "with --compress: virtual-vertex distance from each joint in the file's units (default 3 cm)")
        ->check(positive);
    cmd->add_option("--unit", unit, "with --compress: meters per unit of the file (BVH, .x, SMD, Collada need it; CMU: 0.0564)")
        ->check(positive);
    cmd->add_option("--rate", rate, "with --compress: resampling rate (Hz) of clips not uniformly sampled (default 30)")->check(positive);
}

namespace {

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

void add_gltf_commands(CLI::App& app, Action& action) {
    auto so = std::make_shared<SampleOptions>();
    auto s = app.add_subcommand("sample", "Sample a glTF file's animation at given times and write CSV");
    s->add_option("file", so->file, ".gltf, .glb, a .qvk built set, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    s->add_option("--animation", so->animation, "animation index, 0-based (default 0)");
    s->add_option("--times", so->times, "comma-separated times in seconds, e.g. 0,0.5,1 (clamped to the clip)")
        ->required();
    s->add_option("--device", so->device, "gpu (default: the GPU sampler, anim_engine.hpp) or cpu (the reference, sample_cpu)");
    s->add_flag("--model-space", so->model_space,
                "write each node's model-space 3x4 matrix (animation,node,time,m00..m23) instead of rotations");
    s->add_flag("--weights", so->weights,
                "write each weights channel's morph-target weights (animation,channel,node,time,w0,w1,...) instead "
                "of rotations");
    s->add_option("--csv", so->csv, "output file, - for stdout")->required();
    s->callback([&action, so] { action = [so] { return run_sample(*so); }; });

    auto file = std::make_shared<std::string>();
    auto i = app.add_subcommand("info", "Print a glTF file's animations, channels, keys, joints and depth");
    i->add_option("file", *file, ".gltf, .glb, a .qvk built set, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    i->callback([&action, file] { action = [file] { return run_info(*file); }; });

    auto bo = std::make_shared<BuildCommand>();
    auto b = app.add_subcommand("build", "Validate and pack a glTF file's skeleton and animations into a .qvk file "
                                         "that the GPU sampler loads without re-checking (anim::build, anim::save)");
    b->add_option("file", bo->file, ".gltf/.glb, or FBX, BVH, Collada, .x, SMD (through assimp)")->required();
    b->add_option("-o,--output", bo->output, "output .qvk file")->required();
    add_compress_options(b, bo->compress, bo->error, bo->shell, bo->unit, bo->rate);
    b->callback([&action, bo] { action = [bo] { return run_build(*bo); }; });
}

}  // namespace quatvk::tools
