// Animation subcommand of the quatvk CLI: `crowd` samples a built-in procedural crowd (the
// generator of quatvk/generator.hpp) with the hierarchy pass on the GPU (or the CPU reference),
// times whole calls, and with --verify compares the GPU poses with the CPU reference.
#include "tools/commands.hpp"
#include "tools/blended_crowd.hpp"
#include "tools/measure.hpp"
#include "tools/tolerances.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/rotation.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace quatvk::tools {

namespace {

using namespace quatvk::anim;

struct CrowdArgs {
    long long instances = 1000;
    long long joints = 64;
    double keys_per_second = 30;
    std::string device = "gpu";
    std::string scheme = "auto";
    std::string shape = "limbs";
    long long calls = 100;
    std::uint32_t seed = 7;
    bool local = false;
    bool verify = false;
    bool json = false;
    long long blend = 0;    // clips blended per instance through the stages (0: the plain path only)
    bool additive = false;  // an additive layer on top
    std::string keys = "float";  // float, quantized-rotations, quantized (anim::BuildOptions)
    bool trs = false;            // JointMotion::full_trs: translation and scale tracks on every joint
    std::string set;             // --set FILE: the user's clips (.qvk, glTF, or through assimp)
    bool compress = false;       // --compress (with --set FILE of a model, or the generated crowd)
    double error = 0, shell = 0, unit = 0, rate = 30;
};

// Tolerances of --verify (tools/tolerances.hpp, docs/accuracy.md): angle between local rotations; distance
// between joint positions (model translation) and local translations, and model matrix elements,
// both relative to the crowd's extent (the largest joint distance from its root, at least 1).
constexpr double kAngleTolerance = kPoseAngleTolerance;
constexpr double kTranslationTolerance = kCrowdTranslationTolerance;  // × extent
constexpr double kMatrixTolerance = kCrowdMatrixTolerance;            // × extent

constexpr long long kMaxJointsPerCall = 1ll << 24;

// --keys: the key formats of the built set.
BuildOptions key_formats(const std::string& keys) {
    if (keys == "float") return {};
    if (keys == "quantized-rotations") return {RotationFormat::smallest_three_48, VectorFormat::float32, {}};
    if (keys == "quantized") return {RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    throw UsageError("--keys must be float, quantized-rotations or quantized (compact keys: --compress), got '" + keys + "'");
}

// With quantized keys --verify measures the error they add to the float reference, within the
// bounds derived in src/anim/quantize.hpp (tools/tolerances.hpp: kQuantizedAngleTolerance,
// quantized_position_tolerance).

glm::dvec3 position(const Mat3x4& m) { return {m.rows[0].w, m.rows[1].w, m.rows[2].w}; }

struct Comparison {
    double angle = 0, translation = 0, matrix = 0, extent = 1;
    // Tolerances: the float path's, plus what quantized keys may add (0 for float keys).
    double added_angle = 0, added_position = 0;  // rad; × extent
    double angle_tolerance() const { return kAngleTolerance + added_angle; }
    double translation_tolerance() const { return (kTranslationTolerance + added_position) * extent; }
    double matrix_tolerance() const { return (kMatrixTolerance + added_position) * extent; }
    bool within() const {
        return angle <= angle_tolerance() && translation <= translation_tolerance() && matrix <= matrix_tolerance();
    }
};

Comparison compare(const PoseBatch& gpu, const PoseBatch& cpu) {
    Comparison c;
    for (std::size_t j = 0; j < cpu.model.size(); ++j) {
        c.angle = std::max(c.angle, quatvk::angle_between(glm::dquat(gpu.local[j].rotation), glm::dquat(cpu.local[j].rotation)));
        c.translation = std::max({c.translation, glm::distance(position(gpu.model[j]), position(cpu.model[j])),
                                  double(glm::distance(gpu.local[j].translation, cpu.local[j].translation))});
        c.extent = std::max(c.extent, glm::length(position(cpu.model[j])));
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 4; ++k)
                c.matrix = std::max(c.matrix, std::abs(double(gpu.model[j].rows[r][k]) - double(cpu.model[j].rows[r][k])));
    }
    return c;
}

int run_crowd(const CrowdArgs& a) {
    if (a.instances < 1) throw UsageError("--instances must be 1 or more, got " + std::to_string(a.instances));
    if (a.joints < 1 || a.joints > 65536)
        throw UsageError("--joints must be between 1 and 65536, got " + std::to_string(a.joints));
    if (a.instances > kMaxJointsPerCall / a.joints)
        throw UsageError("--instances × --joints must be at most " + std::to_string(kMaxJointsPerCall) + ", got " +
                         std::to_string(a.instances) + " × " + std::to_string(a.joints));
    if (!std::isfinite(a.keys_per_second) || a.keys_per_second <= 0 || a.keys_per_second > 10000)
        throw UsageError("--keys-per-second must be a number in (0, 10000]");
    if (a.device != "gpu" && a.device != "cpu")
        throw UsageError("--device must be gpu or cpu, got '" + a.device + "'");
    if (a.calls < 1 || a.calls > 100000) throw UsageError("--calls must be between 1 and 100000");
    if (a.shape != "limbs" && a.shape != "random")
        throw UsageError("--shape must be limbs or random, got '" + a.shape + "'");
    if (a.blend < 0 || a.blend > 8)
        throw UsageError("--blend must be between 1 and 8 clips per instance, got " + std::to_string(a.blend));
    if (a.additive && a.blend == 0) throw UsageError("--additive needs --blend K (the layers it is added to)");
    if ((a.blend || a.additive) && a.device != "gpu") throw UsageError("--blend runs on the GPU stages: --device gpu");
    if (a.blend && a.instances * (a.blend + (a.additive ? 1 : 0)) > kMaxJointsPerCall / a.joints)
        throw UsageError("--instances × --joints × layers must be at most " + std::to_string(kMaxJointsPerCall));
    const BuildOptions formats = key_formats(a.keys);
    if (a.keys != "float" && a.device != "gpu") throw UsageError("--keys " + a.keys + " is a GPU key format: --device gpu");
    HierarchyScheme scheme;
    try {
        scheme = parse_hierarchy_scheme(a.scheme);
    } catch (const InvalidInput& e) {
        throw UsageError(std::string("--scheme: ") + e.what());
    }

    if (!a.set.empty() && (a.blend || a.trs || a.keys != "float"))
        throw UsageError("--set FILE samples the file's clips: --blend, --trs and --keys go with the generated crowd");
    if (!a.compress && (a.error != 0 || a.shell != 0 || a.unit != 0)) throw UsageError("--error, --shell and --unit go with --compress");
    if (a.compress && a.keys != "float") throw UsageError("--compress is a key format of its own: no --keys");
    if (a.compress && a.device != "gpu") throw UsageError("--compress is a GPU key format: --device gpu");

    CrowdOptions co;
    co.instances = static_cast<std::size_t>(a.instances);
    co.character.joints = static_cast<std::size_t>(a.joints);
    co.character.keys_per_second = static_cast<float>(a.keys_per_second);
    co.character.shape = a.shape == "random" ? TreeShape::random : TreeShape::limbs;
    co.character.motion = a.trs ? JointMotion::full_trs : JointMotion::rotations;
    co.seed = a.seed;
    Crowd crowd;
    GpuAnimationSet built;
    std::size_t float_bytes = 0;
    // The CPU reference: the authored clips, or what a compact or loaded set holds (anim::decode).
    AnimationSet authored;
    if (!a.set.empty()) {
        if (anim::is_gpu_animation_file(a.set)) {
            if (a.compress) throw UsageError("--set " + a.set + " is built already: no --compress");
            built = anim::load(a.set);
            float_bytes = built.key_bytes();
        } else {
            const gltf::Asset asset = load_model_file(a.set);
            if (asset.clips.empty()) throw UsageError(a.set + ": the file has no animations");
            authored = AnimationSet{{asset.skeleton}, asset.clips};
            BuildOptions bo;
            if (a.compress) bo.compress = compress_options(asset, a.error, a.shell, a.unit, a.rate);
            built = build(authored, bo);
            float_bytes = a.compress ? build(authored).key_bytes() : built.key_bytes();
        }
        if (built.clip_count() == 0) throw UsageError("--set " + a.set + ": no clips");
        crowd.set = anim::decode(built);
        crowd.instances.resize(static_cast<std::size_t>(a.instances));
    } else {
        crowd = generate_crowd(co);
        authored = crowd.set;
        BuildOptions bo = formats;
        if (a.compress) {
            bo.compress.enabled = true;  // the generator's units are meters
            if (a.error) bo.compress.error = a.error;
            if (a.shell) bo.compress.shell = a.shell;
        }
        built = build(crowd.set, bo);
        float_bytes = a.keys == "float" && !a.compress ? built.key_bytes() : build(crowd.set).key_bytes();
        if (a.compress) crowd.set = anim::decode(built);
    }
    // The bytes of its keys (float and packed arrays).
    const std::size_t bytes = built.key_bytes();
    // Each instance on the first skeleton that can play its clip (a set may hold several).
    auto place = [&](Crowd& c) {
        for (Instance& in : c.instances) {
            in.skeleton = 0;
            while (in.skeleton + 1 < built.skeleton_count() && built.skeletons()[in.skeleton].joints < built.clips()[in.clip].min_joints)
                ++in.skeleton;
        }
    };
    std::size_t keys = 0;
    for (const Clip& clip : crowd.set.clips)
        for (const Track& t : clip.tracks) keys += t.times.size();
    randomize_times(crowd, a.seed);
    place(crowd);
    double total_joints = 0;
    for (const Instance& in : crowd.instances) total_joints += built.skeletons()[in.skeleton].joints;
    if (total_joints > double(kMaxJointsPerCall))
        throw UsageError("--instances × the set's joints must be at most " + std::to_string(kMaxJointsPerCall));

    // Timed calls: each with new random times (outside the timing), after warm-up calls (the
    // first dispatches compile the shaders).
    std::vector<double> seconds;
    std::unique_ptr<AnimationEngine> engine;
    std::string device_name = "CPU reference (GLM, one thread)";
    HierarchyScheme effective = scheme;
    const int warmup = a.device == "gpu" ? 3 : 1;
    if (a.device == "gpu") {
        AnimationEngineOptions eo;
        eo.scheme = scheme;
        eo.write_local = a.local;
        engine = std::make_unique<AnimationEngine>(eo);
        engine->upload(built);
        device_name = engine->device().name;
        effective = engine->effective_scheme();
    }
    // --blend: the blended path timed in the same run, each call right after a plain one.
    std::unique_ptr<BlendedCrowd> blended;
    if (a.blend) {
        BlendedCrowdOptions bo;
        bo.layers = std::size_t(a.blend);
        bo.additive = a.additive;
        bo.seed = a.seed;
        blended = std::make_unique<BlendedCrowd>(*engine, crowd, bo);
    }
    std::vector<double> blended_seconds;
    double cpu_time = 0;
    for (long long c = 0; c < a.calls + warmup; ++c) {
        randomize_times(crowd, static_cast<std::uint32_t>(a.seed + c));
        place(crowd);
        if (blended) {
            const auto t0 = std::chrono::steady_clock::now();
            blended->run(crowd);
            if (c >= warmup)
                blended_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        const double cpu0 = cpu_seconds();
        double s;
        if (engine) {
            engine->sample(crowd.instances);
            s = engine->last_timing().call_seconds;
        } else {
            const auto t0 = std::chrono::steady_clock::now();
            const PoseBatch p = sample_cpu(crowd.set, crowd.instances);
            s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        if (c >= warmup) {
            seconds.push_back(s);
            cpu_time += cpu_seconds() - cpu0;
        }
    }
    cpu_time /= static_cast<double>(a.calls);
    const double call = median(seconds);
    const double fastest = *std::min_element(seconds.begin(), seconds.end());
    const double jps = total_joints / call;

    Comparison cmp;
    if (a.verify && blended) {
        cmp = compare(blended->gpu_result(), blended->cpu_reference(crowd));  // the last batch of the blended path
    } else if (a.verify) {
        // The last batch again, with local transforms, on both paths.
        AnimationEngineOptions eo;
        eo.scheme = scheme;
        eo.write_local = true;
        AnimationEngine verifier(eo);
        verifier.upload(built);
        PoseBatch gpu;
        verifier.sample(crowd.instances, gpu);
        cmp = compare(gpu, sample_cpu(crowd.set, crowd.instances));
    }

    // Compact keys against the authored float clips, in the field's metric (the last batch).
    VirtualVertexReport vv;
    const bool compact = built.features().has_compact && !authored.clips.empty() && authored.skeletons.size() == 1;
    if (compact) {
        const double shell = a.shell ? a.shell : a.unit ? 0.03 / a.unit : 0.03;
        vv = VirtualVertexMetric(authored.skeletons[0].parents, shell)
                 .compare(sample_cpu(authored, crowd.instances).local, sample_cpu(crowd.set, crowd.instances).local);
    }

    const int depth = crowd.set.skeletons[0].depth();
    if (a.keys != "float") {
        cmp.added_angle = kQuantizedAngleTolerance;
        cmp.added_position = quantized_position_tolerance(depth);
    }
    if (a.json) {
        nlohmann::json j = {{"instances", a.instances},
                            {"joints", a.joints},
                            {"depth", depth},
                            {"keys_per_second", a.keys_per_second},
                            {"device", a.device},
                            {"device_name", device_name},
                            {"calls", a.calls},
                            {"call_seconds_median", call},
                            {"call_seconds_fastest", fastest},
                            {"cpu_seconds_per_call", cpu_time},
                            {"joints_per_second", jps},
                            {"keys", a.keys},
                            {"trs", a.trs},
                            {"key_count", keys},
                            {"key_bytes", bytes},
                            {"key_bytes_float", float_bytes},
                            {"set", a.set},
                            {"compact", built.features().has_compact}};
        if (compact) j["virtual_vertex_vs_float"] = {{"max", vv.max_error}, {"p99", vv.p99_error}};
        if (engine) {
            j["scheme"] = std::string(hierarchy_scheme_name(effective));
            j["local_output"] = a.local;
        }
        if (blended) {
            j["blend"] = a.blend;
            j["additive"] = a.additive;
            j["blended_call_seconds_median"] = median(blended_seconds);
            j["blended_joints_per_second"] = total_joints / median(blended_seconds);
        }
        if (a.verify) {
            j["max_angle_vs_cpu"] = cmp.angle;
            j["max_translation_vs_cpu"] = cmp.translation;
            j["max_matrix_vs_cpu"] = cmp.matrix;
            j["extent"] = cmp.extent;
            j["tolerance"] = {{"angle", cmp.angle_tolerance()},
                              {"translation", cmp.translation_tolerance()},
                              {"matrix", cmp.matrix_tolerance()}};
            j["within_tolerance"] = cmp.within();
        }
        std::cout << j.dump() << "\n";
    } else {
        if (!a.set.empty())
            std::printf("crowd: %lld instances over %s (%zu clip(s), %zu skeleton(s), depth %d), %.0f joints a call, random times\n",
                        a.instances, a.set.c_str(), built.clip_count(), built.skeleton_count(), depth, total_joints);
        else
            std::printf("crowd: %lld instances x %lld joints (%s skeleton, depth %d), %g keys/s, %zu clips, %s, random times\n",
                        a.instances, a.joints, a.shape.c_str(), depth, a.keys_per_second, crowd.set.clips.size(),
                        a.trs ? "rotation, translation and scale tracks on every joint" : "rotation tracks (+ root translation)");
        if (built.features().has_compact)
            std::printf("keys: compact (per track and segment bits, anim::CompressOptions): %zu bytes as built (float keys: %zu bytes)\n",
                        bytes, float_bytes);
        else
            std::printf("keys: %s (a rotation key %d bytes, a translation or scale key %d), %zu keys: %zu bytes as built "
                        "(tracks and grid blocks; float keys: %zu bytes)\n",
                        a.keys.c_str(), formats.rotations == RotationFormat::float32 ? 16 : 6,
                        formats.translations_scales == VectorFormat::float32 ? 16 : 6, keys, bytes, float_bytes);
        if (compact)
            std::printf("compact keys vs the float clips (the last batch): virtual-vertex error max %.3g, p99 %.3g\n",
                        vv.max_error, vv.p99_error);
        if (engine)
            std::printf("device: gpu, %s; hierarchy scheme %s; outputs: model matrices%s\n", device_name.c_str(),
                        std::string(hierarchy_scheme_name(effective)).c_str(), a.local ? " + local transforms" : "");
        else
            std::printf("device: cpu, %s\n", device_name.c_str());
        std::printf("whole call (validation, upload of instances, sampling, hierarchy, wait): median %.3f ms, "
                    "fastest %.3f ms over %lld calls\n",
                    call * 1e3, fastest * 1e3, a.calls);
        std::printf("joints per second: %.1f M (median call), %.1f M (fastest)\n", jps / 1e6,
                    total_joints / fastest / 1e6);
        double load[1] = {0};
        const bool has_load = getloadavg(load, 1) == 1;
        std::printf("CPU time per call, all threads: %.3f ms", cpu_time * 1e3);
        if (has_load) std::printf(" (machine load average %.2f over %u cores)", load[0], std::thread::hardware_concurrency());
        std::printf("\n");
        if (blended)
            std::printf("blended (stages: sample %lld clip(s)%s per instance, blend, local-to-model), same run: "
                        "median %.3f ms, %.1f M joints per second (plain path above: %.1f M)\n",
                        a.blend, a.additive ? " + 1 additive" : "", median(blended_seconds) * 1e3,
                        total_joints / median(blended_seconds) / 1e6, jps / 1e6);
        if (a.verify)
            std::printf("%sGPU vs CPU reference: max rotation angle %.3g rad (tolerance %.3g), max translation %.3g "
                        "(tolerance %.3g), max matrix element %.3g (tolerance %.3g): %s\n",
                        blended ? "blended: " : "", cmp.angle, cmp.angle_tolerance(), cmp.translation, cmp.translation_tolerance(),
                        cmp.matrix, cmp.matrix_tolerance(), cmp.within() ? "within tolerance" : "OVER TOLERANCE");
    }
    return a.verify && !cmp.within() ? 1 : 0;
}

}  // namespace

int run_crowd_default() {
    CrowdArgs a;
    a.verify = true;
    return run_crowd(a);
}

void add_anim_commands(CLI::App& app, Action& action) {
    auto args = std::make_shared<CrowdArgs>();
    auto c = app.add_subcommand("crowd", "Sample a built-in procedural crowd with the hierarchy pass, timed, "
                                         "optionally verified against the CPU reference");
    c->add_option("--instances", args->instances, "characters (default 1000)");
    c->add_option("--joints", args->joints, "joints per character (default 64)");
    c->add_option("--keys-per-second", args->keys_per_second, "key rate of every track (default 30)");
    c->add_option("--device", args->device, "gpu (default) or cpu (the CPU reference, one thread)");
    c->add_flag("--verify", args->verify,
                "compare the GPU poses with the CPU reference; exit 1 when over the tolerance");
    c->add_flag("--json", args->json, "print one JSON object");
    c->add_option("--calls", args->calls, "timed calls, each with new random times (default 100)");
    c->add_option("--scheme", args->scheme, "hierarchy scheme: auto (default), serial, levels, dispatch-per-level");
    c->add_option("--shape", args->shape, "skeleton shape: limbs (default, chains like a rig) or random");
    c->add_option("--seed", args->seed, "seed of the clips' choice and the times (default 7)");
    c->add_flag("--local", args->local, "also write the local transforms in the timed calls");
    c->add_option("--blend", args->blend,
                  "also time the stages blending K clips per instance (random weights; 1-8) in the same run; "
                  "--verify then checks the blended poses");
    c->add_flag("--additive", args->additive, "with --blend: one more clip as an additive layer");
    c->add_option("--keys", args->keys,
                  "key formats: float (default), quantized-rotations (48-bit smallest three), quantized (and "
                  "16-bit translations and scales); --verify then checks the error they add to the float reference");
    c->add_flag("--trs", args->trs, "rotation, translation and scale tracks on every joint (default: rotations)");
    c->add_option("--set", args->set,
                  "sample this file's clips instead of the generated crowd: a .qvk built set, .gltf/.glb, or FBX, BVH, "
                  "Collada, .x, SMD (random clips and times; --verify against the CPU reference of what the set holds)");
    add_compress_options(c, args->compress, args->error, args->shell, args->unit, args->rate);
    c->callback([&action, args] { action = [args] { return run_crowd(*args); }; });
}

}  // namespace quatvk::tools
