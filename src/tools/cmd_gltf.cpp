// glTF subcommands of the quatvk CLI:
//   quatvk sample FILE [--animation N] --times T1,T2,... [--device gpu|cpu] [--model-space] --csv OUT
//   quatvk info FILE
// Numbers are printed as the shortest text that reads back as the same float.
#include "tools/commands.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <cstdio>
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

// Writes `text` to OUT ("-": stdout) in one piece, so a failed command leaves no partial file.
void write_output(const std::string& out, const std::string& text) {
    if (out == "-") {
        std::cout << text << std::flush;
        return;
    }
    std::ofstream f(out, std::ios::binary | std::ios::trunc);
    if (!f) throw UsageError("--csv " + out + ": cannot open for writing");
    f << text;
    f.close();
    if (!f) throw UsageError("--csv " + out + ": write failed");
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

int run_sample(const SampleOptions& o) {
    if (o.device != "cpu" && o.device != "gpu")
        throw UsageError("--device: unknown device '" + o.device + "' (expected gpu or cpu)");
    std::vector<float> times = parse_times(o.times);
    gltf::Asset asset = gltf::load(o.file);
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
    write_output(o.csv, text);
    return 0;
}

int run_info(const std::string& file) {
    gltf::Asset asset = gltf::load(file);
    const anim::Skeleton& sk = asset.skeleton;
    std::size_t roots = std::count(sk.parents.begin(), sk.parents.end(), -1);
    std::ostringstream out;
    out << file << "\n";
    out << "joints: " << sk.joint_count() << " (all nodes), roots " << roots << ", depth " << sk.depth()
        << ", skins " << asset.skin_count << (sk.inverse_bind.empty() ? "" : " (inverse bind matrices per joint)")
        << "\n";
    out << "animations: " << asset.animations.size() << "\n";
    for (std::size_t i = 0; i < asset.animations.size(); ++i) {
        const gltf::AnimationSummary& s = asset.animations[i];
        int channels = s.rotation_channels + s.translation_channels + s.scale_channels;
        out << "  " << i << " '" << s.name << "': " << channels << " channels (rotation " << s.rotation_channels
            << ", translation " << s.translation_channels << ", scale " << s.scale_channels << ")";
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
    for (const std::string& n : asset.notes) out << "note: " << n << "\n";
    std::cout << out.str() << std::flush;
    return 0;
}

}  // namespace

void add_gltf_commands(CLI::App& app, Action& action) {
    auto so = std::make_shared<SampleOptions>();
    auto s = app.add_subcommand("sample", "Sample a glTF file's animation at given times and write CSV");
    s->add_option("file", so->file, ".gltf or .glb file")->required();
    s->add_option("--animation", so->animation, "animation index, 0-based (default 0)");
    s->add_option("--times", so->times, "comma-separated times in seconds, e.g. 0,0.5,1 (clamped to the clip)")
        ->required();
    s->add_option("--device", so->device, "gpu (default: the GPU sampler, anim_engine.hpp) or cpu (the reference, sample_cpu)");
    s->add_flag("--model-space", so->model_space,
                "write each node's model-space 3x4 matrix (animation,node,time,m00..m23) instead of rotations");
    s->add_option("--csv", so->csv, "output file, - for stdout")->required();
    s->callback([&action, so] { action = [so] { return run_sample(*so); }; });

    auto file = std::make_shared<std::string>();
    auto i = app.add_subcommand("info", "Print a glTF file's animations, channels, keys, joints and depth");
    i->add_option("file", *file, ".gltf or .glb file")->required();
    i->callback([&action, file] { action = [file] { return run_info(*file); }; });
}

}  // namespace quatvk::tools
