// ozz-animation 0.16 (github.com/guillaumeblanc/ozz-animation) on the clips quatvk plays, side by
// side, judged by quatvk's own error metric. Not part of the build: bench/peers/ozz.sh compiles it
// against an ozz checkout's built libraries and an installed quatvk. Usage: ozz_peer [FILE... [--unit U]]
//
//  - always: the default crowd's clips (anim::generate_crowd(CrowdOptions{}), what `quatvk crowd`
//    plays), their keys given to ozz as they are, optimized with AnimationOptimizer's defaults
//    (0.16: tolerance 1 mm, distance 10 cm);
//  - each FILE (glTF, or BVH/FBX/... through quatvk-assimp, built with -DOZZ_PEER_ASSIMP): every
//    clip sampled by quatvk at its key rate, every sample an ozz key, optimized with quatvk's
//    0.1 mm precision as the tolerance and its 3 cm shell as the distance (in the asset's units).
// Each set is also built by AnimationBuilder alone, without the optimizer ("builder alone").
// ozz's SamplingJob output at every sample time is measured against quatvk's anim::sample_cpu
// with quatvk::VirtualVertexMetric (3 cm shell), so both libraries are judged by the same ruler.
#include <ozz/animation/offline/animation_builder.h>
#include <ozz/animation/offline/animation_optimizer.h>
#include <ozz/animation/offline/raw_animation.h>
#include <ozz/animation/offline/raw_skeleton.h>
#include <ozz/animation/offline/skeleton_builder.h>
#include <ozz/animation/runtime/animation.h>
#include <ozz/animation/runtime/sampling_job.h>
#include <ozz/animation/runtime/skeleton.h>
#include <ozz/base/maths/soa_transform.h>

#include <quatvk/anim_build.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/gltf.hpp>
#ifdef OZZ_PEER_ASSIMP
#include <quatvk/assimp.hpp>
#endif

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

using namespace quatvk;
namespace oo = ozz::animation::offline;
namespace oa = ozz::animation;

namespace {

constexpr double kThresholdMeters = 0.0001, kShellMeters = 0.03;  // quatvk's (and ACL's) defaults
using Clock = std::chrono::steady_clock;

ozz::math::Float3 f3(const glm::vec3& v) { return {v.x, v.y, v.z}; }
ozz::math::Quaternion qt(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// A runtime ozz skeleton and where each quatvk joint went: SkeletonBuilder numbers the joints
// depth-first, children in the order given. Each joint is named by its quatvk index (quatvk's
// names may be empty or repeated), read back from joint_names().
struct OzzSkeleton {
    ozz::unique_ptr<oa::Skeleton> skeleton;
    std::vector<int> ozz_of;  // quatvk joint → ozz joint
};

oo::RawSkeleton::Joint raw_joint(const anim::Skeleton& s, const std::vector<std::vector<int>>& kids, int j) {
    oo::RawSkeleton::Joint out;
    out.name = std::to_string(j).c_str();
    const anim::Transform& r = s.rest_pose[std::size_t(j)];
    out.transform = {f3(r.translation), qt(r.rotation), f3(r.scale)};
    for (int c : kids[std::size_t(j)]) out.children.push_back(raw_joint(s, kids, c));
    return out;
}

OzzSkeleton to_ozz(const anim::Skeleton& s) {
    std::vector<std::vector<int>> kids(s.joint_count());
    oo::RawSkeleton raw;
    for (std::size_t j = 0; j < s.joint_count(); ++j)
        if (s.parents[j] >= 0) kids[std::size_t(s.parents[j])].push_back(int(j));
    for (std::size_t j = 0; j < s.joint_count(); ++j)
        if (s.parents[j] < 0) raw.roots.push_back(raw_joint(s, kids, int(j)));
    OzzSkeleton o{oo::SkeletonBuilder()(raw), std::vector<int>(s.joint_count(), -1)};
    if (!o.skeleton) throw std::runtime_error("ozz's SkeletonBuilder refused the skeleton");
    const auto names = o.skeleton->joint_names();
    for (std::size_t i = 0; i < names.size(); ++i) o.ozz_of[std::size_t(std::stoi(names[i]))] = int(i);
    return o;
}

// Sample times: the clip's key rate when its first track's keys are uniform (within 1e-3 of a
// step), else 30 Hz; n = round(duration · rate) + 1 samples spanning [start, end] exactly.
std::vector<float> sample_times(const anim::Clip& clip) {
    double rate = 30;
    const auto& t = clip.tracks.front().times;
    if (t.size() >= 2) {
        const double dt = (double(t.back()) - t.front()) / double(t.size() - 1);
        bool uniform = dt > 0;
        for (std::size_t k = 0; k < t.size() && uniform; ++k)
            uniform = std::abs(t[k] - (t.front() + dt * double(k))) <= 1e-3 * dt;
        if (uniform) rate = 1.0 / dt;
    }
    const std::size_t n = std::size_t(std::llround(clip.duration() * rate)) + 1;
    std::vector<float> times(n, clip.start_time);
    for (std::size_t i = 1; i < n; ++i)
        times[i] = float(clip.start_time + double(i) * clip.duration() / double(n - 1));
    return times;
}

// The clip's own keys (crowd mode), times from 0; a joint or path without a track: one rest key.
// ozz interpolates linearly (rotations by nlerp): STEP and CUBICSPLINE tracks are read as LINEAR
// through their values (the generator makes LINEAR tracks only).
oo::RawAnimation keys_to_ozz(const anim::Clip& clip, const anim::Skeleton& s, const OzzSkeleton& o) {
    oo::RawAnimation raw;
    raw.duration = clip.duration();
    raw.tracks.resize(s.joint_count());
    for (const anim::Track& t : clip.tracks) {
        auto& jt = raw.tracks[std::size_t(o.ozz_of[std::size_t(t.joint)])];
        const bool cubic = t.interpolation == anim::Interpolation::cubic_spline;
        for (std::size_t k = 0; k < t.times.size(); ++k) {
            const float time = t.times[k] - clip.start_time;
            const float* v = t.values.data() + (cubic ? 3 * k + 1 : k) * (t.path == anim::TrackPath::rotation ? 4 : 3);
            if (t.path == anim::TrackPath::rotation) jt.rotations.push_back({time, {v[0], v[1], v[2], v[3]}});
            else if (t.path == anim::TrackPath::translation) jt.translations.push_back({time, {v[0], v[1], v[2]}});
            else jt.scales.push_back({time, {v[0], v[1], v[2]}});
        }
    }
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
        auto& jt = raw.tracks[std::size_t(o.ozz_of[j])];
        const anim::Transform& r = s.rest_pose[j];
        if (jt.translations.empty()) jt.translations.push_back({0.f, f3(r.translation)});
        if (jt.rotations.empty()) jt.rotations.push_back({0.f, qt(r.rotation)});
        if (jt.scales.empty()) jt.scales.push_back({0.f, f3(r.scale)});
    }
    return raw;
}

// Sampled poses (file mode): every sample a key of every joint's three tracks.
oo::RawAnimation samples_to_ozz(const std::vector<anim::Transform>& poses, const std::vector<float>& times,
                                const anim::Clip& clip, const OzzSkeleton& o) {
    const std::size_t joints = o.ozz_of.size();
    oo::RawAnimation raw;
    raw.duration = clip.duration();
    raw.tracks.resize(joints);
    for (std::size_t i = 0; i < times.size(); ++i)
        for (std::size_t j = 0; j < joints; ++j) {
            const anim::Transform& x = poses[i * joints + j];
            auto& jt = raw.tracks[std::size_t(o.ozz_of[j])];
            const float time = times[i] - clip.start_time;
            jt.translations.push_back({time, f3(x.translation)});
            jt.rotations.push_back({time, qt(x.rotation)});
            jt.scales.push_back({time, f3(x.scale)});
        }
    return raw;
}

// ozz's SamplingJob at each time, its SoA output unpacked into quatvk's joint order, sample-major.
void sample_ozz(const oa::Animation& a, const OzzSkeleton& o, const anim::Clip& clip,
                const std::vector<float>& times, std::vector<anim::Transform>& out) {
    oa::SamplingJob::Context context(a.num_tracks());
    std::vector<ozz::math::SoaTransform> soa(std::size_t(a.num_soa_tracks()));
    std::vector<anim::Transform> pose(std::size_t(a.num_soa_tracks()) * 4);
    oa::SamplingJob job;
    job.animation = &a;
    job.context = &context;
    job.output = ozz::make_span(soa);
    for (float t : times) {
        job.ratio = clip.duration() > 0 ? std::clamp((t - clip.start_time) / clip.duration(), 0.f, 1.f) : 0.f;
        if (!job.Run()) throw std::runtime_error("ozz's SamplingJob failed");
        for (std::size_t i = 0; i < soa.size(); ++i) {
            float c[10][4];  // tx ty tz, rx ry rz rw, sx sy sz: four joints each
            const ozz::math::SimdFloat4 v[10] = {soa[i].translation.x, soa[i].translation.y, soa[i].translation.z,
                                                 soa[i].rotation.x,    soa[i].rotation.y,    soa[i].rotation.z,
                                                 soa[i].rotation.w,    soa[i].scale.x,       soa[i].scale.y,
                                                 soa[i].scale.z};
            for (int k = 0; k < 10; ++k) ozz::math::StorePtrU(v[k], c[k]);
            for (int l = 0; l < 4; ++l)
                pose[4 * i + std::size_t(l)] = anim::Transform(glm::quat(c[6][l], c[3][l], c[4][l], c[5][l]),
                                                               glm::vec3(c[0][l], c[1][l], c[2][l]),
                                                               glm::vec3(c[7][l], c[8][l], c[9][l]));
        }
        for (int q : o.ozz_of) out.push_back(pose[std::size_t(q)]);
    }
}

// One clip set through ozz and quatvk; one line. from_samples: file mode (keys at every sample).
void measure(const std::string& label, const anim::AnimationSet& set, bool from_samples,
             const oo::AnimationOptimizer::Setting& setting, double shell, double unit) {
    std::vector<OzzSkeleton> ozz_skeletons;
    for (const anim::Skeleton& s : set.skeletons) ozz_skeletons.push_back(to_ozz(s));
    const std::size_t ns = set.skeletons.size();
    std::vector<std::vector<anim::Transform>> reference(ns), ozz_poses(ns), unoptimized_poses(ns);
    std::size_t ozz_bytes = 0, unoptimized_bytes = 0, raw_bytes = 0, samples = 0, clips = 0;
    double ozz_seconds = 0;
    for (std::size_t c = 0; c < set.clips.size(); ++c) {
        const anim::Clip& clip = set.clips[c];
        int needed = 0;  // joints the clip animates
        for (const anim::Track& t : clip.tracks) needed = std::max(needed, t.joint + 1);
        std::size_t s = 0;  // the first skeleton with enough joints
        while (s < set.skeletons.size() && set.skeletons[s].joint_count() < std::size_t(needed)) ++s;
        if (clip.tracks.empty() || s == set.skeletons.size() || !(clip.duration() > 0)) {
            std::printf("%s: clip '%s' skipped (no tracks, no skeleton with its joints, or no duration)\n",
                        label.c_str(), clip.name.c_str());
            continue;
        }
        const std::vector<float> times = sample_times(clip);
        std::vector<anim::Instance> instances(times.size());
        for (std::size_t i = 0; i < times.size(); ++i)
            instances[i] = anim::Instance{std::uint32_t(s), std::uint32_t(c), times[i], anim::WrapMode::clamp};
        const std::vector<anim::Transform> ref = anim::sample_cpu(set, instances).local;
        const OzzSkeleton& o = ozz_skeletons[s];
        const oo::RawAnimation raw =
            from_samples ? samples_to_ozz(ref, times, clip, o) : keys_to_ozz(clip, set.skeletons[s], o);
        // Timed: ozz's offline pipeline (optimize, then build the runtime clip).
        const auto t0 = Clock::now();
        oo::AnimationOptimizer optimizer;
        optimizer.setting = setting;
        oo::RawAnimation optimized;
        if (!optimizer(raw, *o.skeleton, &optimized)) throw std::runtime_error("ozz's optimizer refused " + clip.name);
        const ozz::unique_ptr<oa::Animation> animation = oo::AnimationBuilder()(optimized);
        ozz_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        const ozz::unique_ptr<oa::Animation> unoptimized = oo::AnimationBuilder()(raw);  // the builder alone
        if (!animation || !unoptimized) throw std::runtime_error("ozz's AnimationBuilder refused " + clip.name);
        ozz_bytes += animation->size();
        unoptimized_bytes += unoptimized->size();
        raw_bytes += set.skeletons[s].joint_count() * times.size() * 10 * sizeof(float);
        samples += times.size();
        ++clips;
        sample_ozz(*animation, o, clip, times, ozz_poses[s]);
        sample_ozz(*unoptimized, o, clip, times, unoptimized_poses[s]);
        reference[s].insert(reference[s].end(), ref.begin(), ref.end());
    }
    if (clips == 0) return;
    // The error over every joint at every sample of the set (per skeleton; the largest of each).
    std::string worst;
    const auto error_of = [&](const std::vector<std::vector<anim::Transform>>& poses) {
        VirtualVertexReport e;
        for (std::size_t s = 0; s < ns; ++s) {
            if (reference[s].empty()) continue;
            const VirtualVertexMetric metric(set.skeletons[s].parents, shell);
            const VirtualVertexReport r = metric.compare(reference[s], poses[s]);
            const auto& names = set.skeletons[s].joint_names;
            if (r.max_error >= e.max_error && &poses == &ozz_poses)  // name the worst joint of ozz's result
                worst = names.empty() || names[r.worst_joint].empty() ? std::to_string(r.worst_joint)
                                                                       : names[r.worst_joint];
            e.max_error = std::max(e.max_error, r.max_error);
            e.p99_error = std::max(e.p99_error, r.p99_error);
            e.non_finite += r.non_finite;
        }
        return e;
    };
    const VirtualVertexReport error = error_of(ozz_poses), unoptimized_error = error_of(unoptimized_poses);
    const auto t0 = Clock::now();
    const anim::GpuAnimationSet built = anim::build(set);  // quatvk's float keys, as uploaded
    const double quatvk_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("%s: %zu clips, %zu samples; ozz %zu bytes, %.2f:1 of raw %zu (10 floats per bone per sample; "
                "optimizer tolerance %.3g distance %.3g units; builder alone %zu bytes, error max %.3g m), "
                "error max %.3g p99 %.3g m%s (shell %.3g m, worst joint %s), build %.1f ms | "
                "quatvk float %zu bytes (keys %zu), build %.1f ms\n",
                label.c_str(), clips, samples, ozz_bytes, double(raw_bytes) / double(ozz_bytes), raw_bytes,
                double(setting.tolerance), double(setting.distance), unoptimized_bytes,
                unoptimized_error.max_error * unit, error.max_error * unit, error.p99_error * unit,
                error.non_finite ? " (non-finite samples!)" : "", shell * unit, worst.c_str(), ozz_seconds * 1e3,
                built.bytes(), built.key_bytes(), quatvk_seconds * 1e3);
}

gltf::Asset load(const std::string& path) {  // glTF by its extension, anything else through assimp
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (ext == ".gltf" || ext == ".glb") return gltf::load(path);
#ifdef OZZ_PEER_ASSIMP
    return assimp::load(path);
#else
    throw std::runtime_error(path + ": not glTF, and ozz_peer was built without quatvk-assimp");
#endif
}

[[noreturn]] void usage(const std::string& why) {
    std::fprintf(stderr, "ozz_peer: %s (usage: ozz_peer [FILE... [--unit METERS_PER_UNIT]])\n", why.c_str());
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    double unit = 0;  // meters per asset unit (0: not given, 1)
    std::vector<std::string> files;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--unit") {
            if (++a == argc) usage("--unit needs a value");
            char* end = nullptr;
            unit = std::strtod(argv[a], &end);
            if (end == argv[a] || *end != '\0' || !std::isfinite(unit) || unit <= 0)
                usage("--unit must be a positive number");
        } else if (arg.starts_with("-")) {
            usage("unknown option " + arg);
        } else {
            files.push_back(arg);
        }
    }
    if (unit > 0 && files.empty()) usage("--unit applies to FILEs; none given");
    if (unit == 0) unit = 1;

    int status = 0;
    try {
        // The crowd: generator units are meters (bones 0.05–0.3); ozz's default optimizer settings.
        const anim::Crowd crowd = anim::generate_crowd(anim::CrowdOptions{});
        const std::string joints = std::to_string(crowd.set.skeletons[0].joint_count());
        measure("crowd (CrowdOptions{}, " + joints + " joints)", crowd.set, false, {}, kShellMeters, 1);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ozz_peer: crowd: %s\n", e.what());
        status = 1;
    }
    for (const std::string& path : files) {
        try {
            const gltf::Asset asset = load(path);
            const anim::AnimationSet set{{asset.skeleton}, asset.clips};
            const oo::AnimationOptimizer::Setting setting(float(kThresholdMeters / unit), float(kShellMeters / unit));
            measure(path + " (" + asset.format + ", " + std::to_string(asset.skeleton.joint_count()) + " joints)", set,
                    true, setting, kShellMeters / unit, unit);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "ozz_peer: %s\n", e.what());
            status = 1;
        }
    }
    return status;
}
