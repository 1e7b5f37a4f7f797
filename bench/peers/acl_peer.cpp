// ACL 2.1 (github.com/nfrechette/acl) on the clips quatvk compresses, side by side, with quatvk's
// own error metric. Not part of the build: bench/peers/acl.sh compiles it against an ACL and an
// RTM checkout and an installed quatvk. Usage: acl_peer FILE... [--unit U]
//
// Each clip is resampled as quatvk's compressor does (uniform keys: the clip's own rate, else
// 30 Hz), the samples go to ACL with its default settings and quatvk's precision and shell (0.1 mm
// and 3 cm, in the asset's units), and ACL's decompressed samples are measured against the
// reference with quatvk::VirtualVertexMetric, so both libraries are judged by the same ruler.
#include <acl/compression/compress.h>
#include <acl/compression/track_error.h>
#include <acl/compression/track_array.h>
#include <acl/compression/transform_error_metrics.h>
#include <acl/core/ansi_allocator.h>
#include <acl/decompression/decompress.h>
#include <acl/version.h>

#include <quatvk/assimp.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/gltf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace quatvk;

namespace {

// Meters: ACL's recommended 0.01 cm precision and 3 cm shell (its docs/error_metrics.md), which
// quatvk's compressor uses too.
constexpr double kThresholdMeters = 0.0001, kShellMeters = 0.03;

struct Resampling {
    double rate = 30;  // Hz
    std::size_t samples = 1;
    std::vector<float> times;
};

// The first track's keys decide (build.cpp's uniformity test: every key within 1e-3 of a step
// of its grid); n = round(duration · rate) + 1 samples spanning [start, end] exactly.
Resampling resample(const anim::Clip& clip) {
    Resampling r;
    const auto& t = clip.tracks.front().times;
    if (t.size() >= 2) {
        const double dt = (double(t.back()) - t.front()) / double(t.size() - 1);
        bool uniform = dt > 0;
        for (std::size_t k = 0; k < t.size() && uniform; ++k)
            uniform = std::abs(t[k] - (t.front() + dt * double(k))) <= 1e-3 * dt;
        if (uniform) r.rate = 1.0 / dt;
    }
    const double duration = clip.duration();
    r.samples = static_cast<std::size_t>(std::llround(duration * r.rate)) + 1;
    for (std::size_t i = 0; i < r.samples; ++i)
        r.times.push_back(r.samples == 1 ? clip.start_time
                                         : static_cast<float>(clip.start_time + double(i) * duration / double(r.samples - 1)));
    return r;
}

// ACL hands decompressed values to a writer; this one fills one quatvk pose.
struct PoseWriter final : acl::track_writer {
    anim::Transform* pose = nullptr;
    void RTM_SIMD_CALL write_rotation(uint32_t j, rtm::quatf_arg0 q) {
        pose[j].rotation = glm::quat(rtm::quat_get_w(q), rtm::quat_get_x(q), rtm::quat_get_y(q), rtm::quat_get_z(q));
    }
    void RTM_SIMD_CALL write_translation(uint32_t j, rtm::vector4f_arg0 v) {
        pose[j].translation = glm::vec3(rtm::vector_get_x(v), rtm::vector_get_y(v), rtm::vector_get_z(v));
    }
    void RTM_SIMD_CALL write_scale(uint32_t j, rtm::vector4f_arg0 v) {
        pose[j].scale = glm::vec3(rtm::vector_get_x(v), rtm::vector_get_y(v), rtm::vector_get_z(v));
    }
};

bool ends_with(const std::string& s, const char* suffix) {
    std::string l = s;
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const std::string x = suffix;
    return l.size() >= x.size() && l.compare(l.size() - x.size(), x.size(), x) == 0;
}

void measure_clip(const anim::Skeleton& skeleton, const anim::Clip& clip, double unit) {
    const std::size_t joints = skeleton.joint_count();
    int animated = -1;
    for (const auto& t : clip.tracks) animated = std::max(animated, t.joint);
    if (clip.tracks.empty() || std::size_t(animated) >= joints) {
        std::printf("clip %s: %s, skipped\n", clip.name.c_str(),
                    clip.tracks.empty() ? "no joint tracks" : "animates joints the skeleton lacks");
        return;
    }
    const Resampling rs = resample(clip);
    const std::size_t n = rs.samples;

    // The reference: quatvk's CPU sampler, one instance per sample time, poses sample-major.
    anim::AnimationSet set{{skeleton}, {clip}};
    std::vector<anim::Instance> instances(n);
    for (std::size_t i = 0; i < n; ++i) instances[i].time = rs.times[i];
    const std::vector<anim::Transform> reference = anim::sample_cpu(set, instances).local;

    const double threshold = kThresholdMeters / unit, shell = kShellMeters / unit;
    // ACL places sample i at i / rate: the rate that spans the clip's duration with n samples.
    const float acl_rate = n > 1 ? float(double(n - 1) / clip.duration()) : float(rs.rate);
    acl::ansi_allocator allocator;
    acl::track_array_qvvf raw(allocator, uint32_t(joints));
    for (std::size_t j = 0; j < joints; ++j) {
        acl::track_desc_transformf desc;
        desc.output_index = uint32_t(j);
        desc.parent_index = skeleton.parents[j] < 0 ? acl::k_invalid_track_index : uint32_t(skeleton.parents[j]);
        desc.precision = float(threshold);
        desc.shell_distance = float(shell);
        auto track = acl::track_qvvf::make_reserve(desc, allocator, uint32_t(n), acl_rate);
        for (std::size_t i = 0; i < n; ++i) {
            const anim::Transform& x = reference[i * joints + j];
            track[uint32_t(i)] = rtm::qvv_set(rtm::quat_set(x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w),
                                              rtm::vector_set(x.translation.x, x.translation.y, x.translation.z),
                                              rtm::vector_set(x.scale.x, x.scale.y, x.scale.z));
        }
        raw[uint32_t(j)] = std::move(track);
    }

    acl::qvvf_transform_error_metric metric;
    acl::compression_settings settings = acl::get_default_compression_settings();
    settings.error_metric = &metric;
    // ACL compresses on the calling thread; the median of three runs steadies the timing.
    acl::compressed_tracks* compressed = nullptr;
    std::vector<double> seconds;
    for (int run = 0; run < 3; ++run) {
        if (compressed) allocator.deallocate(compressed, compressed->get_size());
        compressed = nullptr;
        acl::output_stats stats;
        const auto t0 = std::chrono::steady_clock::now();
        const acl::error_result err = acl::compress_track_list(allocator, raw, settings, compressed, stats);
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        if (err.any()) {
            std::printf("clip %s: ACL failed: %s\n", clip.name.c_str(), err.c_str());
            return;
        }
    }
    std::sort(seconds.begin(), seconds.end());

    // Every sample back, exactly (nearest: no interpolation between ACL's samples).
    std::vector<anim::Transform> decoded(n * joints);
    acl::decompression_context<acl::default_transform_decompression_settings> context;
    context.initialize(*compressed);
    PoseWriter writer;
    for (std::size_t i = 0; i < n; ++i) {
        context.seek(float(double(i) / acl_rate), acl::sample_rounding_policy::nearest);
        writer.pose = decoded.data() + i * joints;
        context.decompress_tracks(writer);
    }
    const VirtualVertexReport error = VirtualVertexMetric(skeleton.parents, shell).compare(reference, decoded);
    // ACL's own measure of the same thing (its qvvf metric, at every sample): a check that the two
    // rulers agree, so a difference between the libraries is not one of measurement.
    acl::decompression_context<acl::debug_transform_decompression_settings> check;
    check.initialize(*compressed);
    const float acl_error = acl::calculate_compression_error(allocator, raw, check, metric).error;

    const std::size_t bytes = compressed->get_size(), bone_samples = joints * n, raw_bytes = bone_samples * 10 * sizeof(float);
    std::printf("clip %s: joints %zu, samples %zu at %.6g Hz, raw %zu bytes (10 floats per bone per sample), "
                "acl %zu bytes (%.2f:1, %.3f B per bone-sample), error max %.3g p99 %.3g units%s (ACL's metric: max %.3g), "
                "compress %.3f s\n",
                clip.name.c_str(), joints, n, rs.rate, raw_bytes, bytes, double(raw_bytes) / double(bytes),
                double(bytes) / double(bone_samples), error.max_error, error.p99_error,
                error.non_finite ? " (non-finite samples!)" : "", double(acl_error), seconds[1]);
    allocator.deallocate(compressed, compressed->get_size());
}

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr, "acl_peer: %s (usage: acl_peer FILE... [--unit METERS_PER_UNIT])\n", why);
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    double unit = 1;  // meters per asset unit
    std::vector<std::string> files;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--unit") {
            if (++a == argc) usage("--unit needs a value");
            char* end = nullptr;
            unit = std::strtod(argv[a], &end);
            if (end == argv[a] || *end != '\0' || !std::isfinite(unit) || unit <= 0)
                usage("--unit must be a positive number");
        } else if (arg.starts_with("--")) {
            usage(("unknown option " + arg).c_str());
        } else {
            files.push_back(arg);
        }
    }
    if (files.empty()) usage("no input file");

    std::printf("ACL %d.%d.%d (headers), threshold %.6g shell %.6g units (unit %.6g m)\n", ACL_VERSION_MAJOR,
                ACL_VERSION_MINOR, ACL_VERSION_PATCH, kThresholdMeters / unit, kShellMeters / unit, unit);
    int status = 0;
    for (const std::string& path : files) {
        try {
            const bool gltf = ends_with(path, ".gltf") || ends_with(path, ".glb");
            const gltf::Asset asset = gltf ? gltf::load(path) : assimp::load(path);
            std::printf("file %s (%s): %zu joints, %zu clips\n", path.c_str(), asset.format.c_str(),
                        asset.skeleton.joint_count(), asset.clips.size());
            for (const anim::Clip& clip : asset.clips) measure_clip(asset.skeleton, clip, unit);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "acl_peer: %s\n", e.what());
            status = 1;
        }
    }
    return status;
}
