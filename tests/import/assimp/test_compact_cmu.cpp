// Compact clips (anim::CompressOptions) on real motion capture: the CMU BVH clips of Debian's
// assimp-testmodels (01_01.bvh, 01_03.bvh: 120 Hz, 31 joints; Boxing_Toes.bvh: 100 Hz), read
// through quatvk::assimp::load. Each clip is cut to frames 1000–1200 (a slice: the cases stay
// fast), built compact with ACL's defaults in the files' units (CMU's skeleton unit is 0.0564 m:
// error 0.01 cm, shell 3 cm), and measured independently of the builder's report: the virtual-
// vertex error of sample_cpu(slice) against sample_cpu(anim::decode(built)) at every sample and
// halfway between. The "measured ..." lines are what docs quote. On the GPU: the compact set's
// poses against sample_cpu(anim::decode(built)).
// Skipped, with a "skipped: " warning, where the models are absent.
#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/assimp.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/gltf.hpp>

#include "device_skip.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace anim = quatvk::anim;

namespace {

const std::string models_dir = QUATVK_ASSIMP_MODELS;

constexpr double kUnit = 0.0564;          // m per CMU skeleton unit
constexpr double kError = 1e-4 / kUnit;   // 0.01 cm
constexpr double kShell = 0.03 / kUnit;   // 3 cm
constexpr std::size_t kFirstFrame = 1000, kLastFrame = 1200;

// The file's path, or empty (with a "skipped: " warning) where it is absent.
std::string model(const char* relative) {
    const fs::path p = fs::path(models_dir) / relative;
    if (models_dir.empty() || !fs::exists(p)) {
        WARN("skipped: " << relative << " of the assimp test models (Debian package assimp-testmodels) is absent");
        return {};
    }
    return p.string();
}

// The clip's frames [first, last] (index range of each track's keys, times kept). A track with
// one key keeps its value, as one key at the slice's start (so the slice stays uniformly
// sampled: a key outside the window would stretch the clip).
anim::Clip slice(const anim::Clip& clip, std::size_t joints, std::size_t first, std::size_t last) {
    float t0 = 0;
    for (const anim::Track& t : clip.tracks)
        if (t.times.size() > last) {
            t0 = t.times[first];
            break;
        }
    std::vector<anim::Track> tracks;
    for (const anim::Track& t : clip.tracks) {
        REQUIRE(t.interpolation == anim::Interpolation::linear);
        const std::size_t width = t.path == anim::TrackPath::rotation ? 4 : 3;
        anim::Track s = t;
        if (t.times.size() > last) {
            s.times.assign(t.times.begin() + static_cast<std::ptrdiff_t>(first), t.times.begin() + static_cast<std::ptrdiff_t>(last + 1));
            s.values.assign(t.values.begin() + static_cast<std::ptrdiff_t>(width * first),
                            t.values.begin() + static_cast<std::ptrdiff_t>(width * (last + 1)));
        } else {
            REQUIRE(t.times.size() == 1);  // BVH: a channel keyed every frame, or a constant
            s.times = {t0};
        }
        tracks.push_back(std::move(s));
    }
    return anim::Clip::build(clip.name + " [slice]", std::move(tracks), joints);
}

// Every sample and midpoint of an n-sample grid over [start, end], in double.
std::vector<anim::Instance> samples_and_midpoints(float start, float end, std::uint32_t n) {
    std::vector<anim::Instance> at;
    const double step = n > 1 ? (double(end) - double(start)) / double(n - 1) : 0.0;
    for (std::uint32_t k = 0; k < n; ++k) {
        at.push_back({0, 0, float(double(start) + step * k), anim::WrapMode::clamp});
        if (k + 1 < n) at.push_back({0, 0, float(double(start) + step * (k + 0.5)), anim::WrapMode::clamp});
    }
    return at;
}

struct Slice {
    anim::AnimationSet set;
    anim::GpuAnimationSet built;
    anim::ClipBuildReport report;
};

// The file's first clip, sliced and built compact.
Slice build_slice(const std::string& path) {
    const quatvk::gltf::Asset asset = quatvk::assimp::load(path);
    REQUIRE(!asset.clips.empty());
    Slice s;
    s.set.skeletons.push_back(asset.skeleton);
    s.set.clips.push_back(slice(asset.clips[0], asset.skeleton.joint_count(), kFirstFrame, kLastFrame));
    anim::BuildOptions o;
    o.compress.enabled = true;
    o.compress.error = kError;
    o.compress.shell = kShell;
    anim::BuildReport report;
    s.built = anim::build(s.set, o, &report);
    REQUIRE(report.clips.size() == 1);
    s.report = report.clips[0];
    return s;
}

const char* const kFiles[] = {"BVH/01_01.bvh", "BVH/01_03.bvh", "BVH/Boxing_Toes.bvh"};

}  // namespace

TEST_CASE("compact CMU slices (frames 1000-1200): within 0.01 cm of the float clip, under a quarter of its bytes",
          "[assimp][compact]") {
    for (const char* file : kFiles) {
        const std::string path = model(file);
        if (path.empty()) continue;
        INFO(file);
        const Slice s = build_slice(path);
        INFO("note: " << s.report.note);
        REQUIRE(s.report.compact);
        CHECK(s.built.clips()[0].compact);
        CHECK_FALSE(s.report.resampled);  // BVH frames: uniform LINEAR keys, kept as they are
        CHECK(s.report.samples == kLastFrame - kFirstFrame + 1);
        const anim::Clip& clip = s.set.clips[0];
        const auto at = samples_and_midpoints(clip.start_time, clip.end_time, s.report.samples);
        const anim::AnimationSet decoded = anim::decode(s.built);
        const anim::PoseBatch a = anim::sample_cpu(s.set, at), b = anim::sample_cpu(decoded, at);
        const quatvk::VirtualVertexReport r =
            quatvk::VirtualVertexMetric(s.set.skeletons[0].parents, kShell).compare(a.local, b.local);
        INFO("measured " << r.summary());
        CHECK(r.non_finite == 0);
        CHECK(r.max_error <= kError);
        const std::size_t float_bytes = anim::build(s.set).clip_bytes(0);
        std::printf("measured compact %s frames %zu-%zu (%u joints, %u samples at %.6g Hz): max %.3g units (%.3g m), "
                    "p99 %.3g units (%.3g m), bound %.3g units; builder's own max %.3g; %zu bytes compact, %zu float "
                    "(%.1f%%); tracks: %u default, %u constant, %u animated\n",
                    file, kFirstFrame, kLastFrame, s.report.joints, s.report.samples, s.report.rate, r.max_error,
                    r.max_error * kUnit, r.p99_error, r.p99_error * kUnit, kError, s.report.max_error, s.report.bytes,
                    float_bytes, 100.0 * double(s.report.bytes) / double(float_bytes), s.report.default_tracks,
                    s.report.constant_tracks, s.report.animated_tracks);
        CHECK(s.report.bytes * 4 < float_bytes);
    }
}

namespace {

// The slice of `file` built compact, sampled by the GPU engine (grid fast path or the general
// path) at every sample and midpoint, looped and clamped, against sample_cpu(decode(built)).
// test_gpu_sampler.cpp's float-key tolerances: local rotation 1e-6 rad, translation 1e-6
// (relative to its length where over 1: CMU translations are tens of units), model matrices 1e-5
// relative to their largest element.
void check_slice_on_gpu(const char* file, bool grid) {
    const std::string path = model(file);
    if (path.empty()) return;
    INFO(file << (grid ? ", grid fast path" : ", general path"));
    const Slice s = build_slice(path);
    REQUIRE(s.report.compact);
    const anim::Clip& clip = s.set.clips[0];
    auto at = samples_and_midpoints(clip.start_time, clip.end_time, s.report.samples);
    for (std::size_t i = 0; i < at.size(); i += 2) at[i].wrap = anim::WrapMode::loop;  // both wrap modes
    const anim::PoseBatch cpu = anim::sample_cpu(anim::decode(s.built), at);
    anim::AnimationEngineOptions eo;
    eo.grid_fast_path = grid;
    anim::AnimationEngine e(eo);
    e.upload(s.built);
    anim::PoseBatch gpu;
    e.sample(at, gpu);
    REQUIRE(gpu.local.size() == cpu.local.size());
    double angle = 0, translation = 0, model_error = 0;
    for (std::size_t j = 0; j < cpu.local.size(); ++j) {
        angle = std::max(angle, quatvk::angle_between(glm::dquat(gpu.local[j].rotation), glm::dquat(cpu.local[j].rotation)));
        const double size = std::max(1.0, double(glm::length(cpu.local[j].translation)));
        translation = std::max(translation, double(glm::distance(gpu.local[j].translation, cpu.local[j].translation)) / size);
        model_error = std::max(model_error, quatvk::check::relative_matrix_error(gpu.model[j], cpu.model[j]));
    }
    std::printf("measured compact GPU vs decoded CPU (%s slice, %s): rotation %.3g rad, translation %.3g (relative), "
                "model %.3g (relative)\n", file, grid ? "grid fast path" : "general path", angle, translation, model_error);
    const quatvk::check::PoseBounds& bounds = quatvk::check::pose_bounds;  // compact keys: the float bounds
    CHECK(angle <= bounds.angle);
    CHECK(translation <= bounds.translation);
    CHECK(model_error <= bounds.matrix);
    CHECK(quatvk::validation_counts().total() == 0);
}

}  // namespace

TEST_CASE("GPU compact CMU slice 01_01: grid fast path matches the decoded CPU reference", "[assimp][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_slice_on_gpu("BVH/01_01.bvh", true);
}
TEST_CASE("GPU compact CMU slice 01_01: general path matches the decoded CPU reference", "[assimp][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_slice_on_gpu("BVH/01_01.bvh", false);
}
TEST_CASE("GPU compact CMU slice Boxing_Toes: grid fast path matches the decoded CPU reference", "[assimp][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_slice_on_gpu("BVH/Boxing_Toes.bvh", true);
}
TEST_CASE("GPU compact CMU slice Boxing_Toes: general path matches the decoded CPU reference", "[assimp][compact][gpu]") {
    QUATVK_REQUIRE_DEVICE();
    check_slice_on_gpu("BVH/Boxing_Toes.bvh", false);
}
