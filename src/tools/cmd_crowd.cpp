// `quatvk crowd`: samples a built-in procedural crowd (the
// generator of quatvk/generator.hpp) with the hierarchy pass on the GPU (or the CPU reference),
// times whole calls, and with --verify compares the GPU poses with the CPU reference.
#include "tools/commands.hpp"
#include "tools/crowd.hpp"
#include "tools/measure.hpp"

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

using namespace crowd;

constexpr long long kMaxJointsPerCall = 1ll << 24;

// --keys: the key formats of the built set.
BuildOptions key_formats(const std::string& keys) {
    if (keys == "float") return {};
    if (keys == "quantized-rotations") return {RotationFormat::smallest_three_48, VectorFormat::float32, {}};
    if (keys == "quantized") return {RotationFormat::smallest_three_48, VectorFormat::range_16, {}};
    throw UsageError("--keys must be float, quantized-rotations or quantized (compact keys: --compress), got '" + keys + "'");
}

// The arguments checked (UsageError naming the first that is wrong), in the order the CLI reports them.
struct CheckedArgs {
    BuildOptions formats;
    HierarchyScheme scheme;
};

CheckedArgs check_args(const CrowdArgs& a) {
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
    return {formats, scheme};
}

CrowdSet make_set(const CrowdArgs& a, const BuildOptions& formats) {
    CrowdOptions co;
    co.instances = static_cast<std::size_t>(a.instances);
    co.character.joints = static_cast<std::size_t>(a.joints);
    co.character.keys_per_second = static_cast<float>(a.keys_per_second);
    co.character.shape = a.shape == "random" ? TreeShape::random : TreeShape::limbs;
    co.character.motion = a.trs ? JointMotion::full_trs : JointMotion::rotations;
    co.seed = a.seed;
    CrowdSet s;
    Crowd& crowd = s.crowd;
    GpuAnimationSet& built = s.built;
    std::size_t& float_bytes = s.float_bytes;
    AnimationSet& authored = s.authored;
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
    return s;
}

// Each instance on the first skeleton that can play its clip (a set may hold several).
void place(Crowd& c, const GpuAnimationSet& built) {
    for (Instance& in : c.instances) {
        in.skeleton = 0;
        while (in.skeleton + 1 < built.skeleton_count() && built.skeletons()[in.skeleton].joints < built.clips()[in.clip].min_joints)
            ++in.skeleton;
    }
}

// Timed calls: each with new random times (outside the timing), after warm-up calls (the
// first dispatches compile the shaders).
Timings time_calls(const CrowdArgs& a, HierarchyScheme scheme, const GpuAnimationSet& built, Crowd& crowd) {
    Timings tm;
    tm.effective = scheme;
    std::vector<double>& seconds = tm.seconds;
    std::unique_ptr<AnimationEngine>& engine = tm.engine;
    std::unique_ptr<BlendedCrowd>& blended = tm.blended;
    std::vector<double>& blended_seconds = tm.blended_seconds;
    double& cpu_time = tm.cpu_time;
    const int warmup = a.device == "gpu" ? 3 : 1;
    if (a.device == "gpu") {
        AnimationEngineOptions eo;
        eo.scheme = scheme;
        eo.write_local = a.local;
        engine = std::make_unique<AnimationEngine>(eo);
        engine->upload(built);
        tm.device_name = engine->device().name;
        tm.effective = engine->effective_scheme();
    }
    // --blend: the blended path timed in the same run, each call right after a plain one.
    if (a.blend) {
        BlendedCrowdOptions bo;
        bo.layers = std::size_t(a.blend);
        bo.additive = a.additive;
        bo.seed = a.seed;
        blended = std::make_unique<BlendedCrowd>(*engine, crowd, bo);
    }
    for (long long c = 0; c < a.calls + warmup; ++c) {
        randomize_times(crowd, static_cast<std::uint32_t>(a.seed + c));
        place(crowd, built);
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
    return tm;
}

// --verify: the last batch on the GPU against the CPU reference (of the blended path with --blend).
Comparison verify_last(const CrowdArgs& a, HierarchyScheme scheme, const GpuAnimationSet& built, const Crowd& crowd,
                       const Timings& tm) {
    Comparison cmp;
    const std::unique_ptr<BlendedCrowd>& blended = tm.blended;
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
    return cmp;
}

int run_crowd(const CrowdArgs& a) {
    const CheckedArgs checked = check_args(a);
    CrowdSet s = make_set(a, checked.formats);
    const GpuAnimationSet& built = s.built;
    Crowd& crowd = s.crowd;
    std::size_t keys = 0;
    for (const Clip& clip : crowd.set.clips)
        for (const Track& t : clip.tracks) keys += t.times.size();
    randomize_times(crowd, a.seed);
    place(crowd, built);
    double total_joints = 0;
    for (const Instance& in : crowd.instances) total_joints += built.skeletons()[in.skeleton].joints;
    if (total_joints > double(kMaxJointsPerCall))
        throw UsageError("--instances × the set's joints must be at most " + std::to_string(kMaxJointsPerCall));

    const Timings tm = time_calls(a, checked.scheme, built, crowd);
    CrowdReport r{s, tm};
    r.bytes = built.key_bytes();  // the bytes of its keys (float and packed arrays)
    r.keys = keys;
    r.total_joints = total_joints;
    r.call = median(tm.seconds);
    r.fastest = *std::min_element(tm.seconds.begin(), tm.seconds.end());
    r.jps = total_joints / r.call;
    if (a.verify) r.cmp = verify_last(a, checked.scheme, built, crowd, tm);

    // Compact keys against the authored float clips, in the field's metric (the last batch).
    const AnimationSet& authored = s.authored;
    r.compact = built.features().has_compact && !authored.clips.empty() && authored.skeletons.size() == 1;
    if (r.compact) {
        const double shell = a.shell ? a.shell : a.unit ? 0.03 / a.unit : 0.03;
        r.vv = VirtualVertexMetric(authored.skeletons[0].parents, shell)
                   .compare(sample_cpu(authored, crowd.instances).local, sample_cpu(crowd.set, crowd.instances).local);
    }

    r.depth = crowd.set.skeletons[0].depth();
    if (a.keys != "float") r.cmp.bounds = check::quantized_bounds(r.depth);
    if (a.json)
        print_json(a, r);
    else
        print_text(a, checked.formats, r);
    return a.verify && !r.cmp.within() ? 1 : 0;
}

}  // namespace

int run_crowd_default() {
    CrowdArgs a;
    a.verify = true;
    return run_crowd(a);
}

void add_crowd_command(CLI::App& app, Action& action) {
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
