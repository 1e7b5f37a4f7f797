// `quatvk sample FILE [--animation N] --times T1,T2,... [--device gpu|cpu] [--model-space | --weights] --csv OUT`:
// a model's animation sampled at given times, as CSV (tools/csv.hpp). FILE is a .gltf/.glb, a
// model through assimp, or a .qvk built set (anim_build.hpp), told apart by the .qvk header.
// Numbers are printed as the shortest text that reads back as the same float.
#include "tools/commands.hpp"
#include "tools/csv.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <memory>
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

// The rows of a model file's samples (built with a stream: GCC 12 warns falsely (-Wrestrict) on
// "literal" + std::string). Model-space 3x4 matrices per node and time:
void model_rows(std::ostringstream& out, const SampleOptions& o, const gltf::Asset& asset, const anim::Clip& clip,
                const std::vector<float>& times, const anim::PoseBatch& pose) {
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
}

// The K weights of each weights channel's node slot per time, channels in file order:
void weight_rows(std::ostringstream& out, const SampleOptions& o, const gltf::Asset& asset, const anim::Clip& clip,
                 const std::vector<float>& times, const anim::PoseBatch& pose) {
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
}

// The rotation of each rotation channel per time, channels in file order:
void rotation_rows(std::ostringstream& out, const SampleOptions& o, const gltf::Asset& asset, const anim::Clip& clip,
                   const std::vector<float>& times, const anim::PoseBatch& pose) {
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

std::string sample_rows(const SampleOptions& o, const gltf::Asset& asset, const anim::Clip& clip,
                        const std::vector<float>& times, const anim::PoseBatch& pose) {
    std::ostringstream out;
    if (o.model_space)
        model_rows(out, o, asset, clip, times, pose);
    else if (o.weights)
        weight_rows(out, o, asset, clip, times, pose);
    else
        rotation_rows(out, o, asset, clip, times, pose);
    return out.str();
}

int run_sample(const SampleOptions& o) {
    if (o.device != "cpu" && o.device != "gpu")
        throw UsageError("--device: unknown device '" + o.device + "' (expected gpu or cpu)");
    if (o.weights && o.model_space) throw UsageError("--weights and --model-space: choose one output");
    std::vector<float> times = parse_time_list(o.times, "--times");
    if (anim::is_gpu_animation_file(o.file)) return run_sample_built(o, times);
    gltf::Asset asset = load_model_file(o.file);
    if (asset.clips.empty()) throw UsageError(o.file + ": the file has no animations");
    if (o.animation < 0 || std::size_t(o.animation) >= asset.clips.size())
        throw UsageError("--animation " + std::to_string(o.animation) + ": " + o.file + " has " +
                         std::to_string(asset.clips.size()) + " animation(s), 0 to " +
                         std::to_string(asset.clips.size() - 1));
    const anim::Clip& clip = asset.clips[std::size_t(o.animation)];
    anim::PoseBatch pose = sample(asset, o.animation, times, o.device);
    const std::string text = sample_rows(o, asset, clip, times, pose);
    write_csv(o.csv, text);
    return 0;
}

}  // namespace

void add_sample_command(CLI::App& app, Action& action) {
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
}

}  // namespace quatvk::tools
