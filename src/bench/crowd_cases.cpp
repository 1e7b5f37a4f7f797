// Crowd cases: the procedural crowd (instances × joints at 30 keys/s, new random times every run)
// sampled on the GPU with and without the hierarchy pass, blended, and each glTF model given on
// the command line, beside the CPU reference (GLM, one thread) in the same run.
#include "bench/cases.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/anim_engine.hpp>
#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/gltf.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <random>

namespace quatvk::bench {
namespace {

using namespace quatvk::anim;

struct CrowdRow {
    Result result;
    std::function<double()> run;    // returns device seconds; the host clock times the call
    std::function<double()> error;  // of the last run
    std::vector<double> call, dispatch;
};

// Rows interleaved run by run, each run on new random times (set untimed by `retime`).
void measure(std::vector<CrowdRow>& rows, int runs, const std::function<void(int)>& retime, Report& report) {
    for (int r = 0; r < runs + 3; ++r) {
        retime(r);
        for (CrowdRow& row : rows) {
            double dev = 0;
            const double host = time_seconds([&] { dev = row.run(); });
            if (r < 3) continue;  // warm-up: the first dispatches compile the shaders
            row.call.push_back(host);
            if (dev > 0) row.dispatch.push_back(dev);
        }
    }
    for (CrowdRow& row : rows) {
        row.result.call = stats(row.call);
        row.result.dispatch = stats(row.dispatch);
        if (row.error) row.result.error = row.error();
        report.results.push_back(row.result);
    }
}

// Largest model-matrix element difference between the GPU's and the CPU reference's poses.
double model_error(std::span<const Mat3x4> gpu, const PoseBatch& cpu) {
    return compare(gpu, std::span<const Mat3x4>(cpu.model)).max_error;
}

Result crowd_result(const std::string& family, const std::string& device, std::size_t joints, double bytes) {
    Result r;
    r.family = family;
    r.device = device;
    r.n = joints;
    r.unit = "joints";
    r.threads = device.rfind("gpu", 0) == 0 ? 0 : 1;
    r.bytes_per_item = bytes;
    r.error_unit = "component";
    return r;
}

// sample + hierarchy on the GPU (float keys, and, with `quantized`, the keys quantized when the
// set is built) and the CPU reference for `set` and `instances` (times renewed by `retime`), as
// rows of `family`. Bytes per joint: the two keys read of every animated path of a joint (16 bytes
// a float key, 6 a quantized one) and one model matrix written (48).
void sample_rows(const Device& device, const std::string& family, const AnimationSet& set,
                 std::vector<Instance>& instances, const std::function<void(int)>& retime, int runs,
                 bool quantized, int paths, Report& report) {
    std::size_t joints = 0;
    for (const Instance& i : instances) joints += set.skeletons[i.skeleton].joint_count();
    AnimationEngineOptions eo;
    eo.write_local = false;  // model matrices only: what a renderer reads
    struct Variant {
        std::string device;
        BuildOptions build;
        double bytes;
        bool texel_reads = true;
    };
    // The storage-buffer row is the shader before texel reads (AnimationEngineOptions::texel_reads).
    std::vector<Variant> variants = {{"gpu", {}, 2.0 * 16 * paths + 48},
                                     {"gpu storage-buffer reads", {}, 2.0 * 16 * paths + 48, false}};
    if (quantized) {
        variants.push_back({"gpu quantized keys", {RotationFormat::smallest_three_48, VectorFormat::range_16, {}},
                            2.0 * 6 * paths + 48});
        // Compact keys (CompressOptions' defaults: 0.01 cm at 3 cm): bytes per joint read, on
        // average, the set's compact words over its joint-samples, two samples a joint.
        BuildOptions compact;
        compact.compress.enabled = true;
        const GpuAnimationSet c = build(set, compact);
        double joint_samples = 0;
        for (std::size_t k = 0; k < set.clips.size(); ++k) {
            std::size_t keys = 0;
            for (const Track& t : set.clips[k].tracks) keys = std::max(keys, t.times.size());
            joint_samples += double(keys) * double(c.clips()[k].min_joints);
        }
        variants.push_back({"gpu compact keys", compact, 2.0 * double(c.key_bytes()) / std::max(joint_samples, 1.0) + 48});
    }
    std::vector<std::unique_ptr<AnimationEngine>> engines;
    std::vector<const PoseView*> views(variants.size(), nullptr);
    std::vector<CrowdRow> rows(variants.size() + 1);
    for (std::size_t v = 0; v < variants.size(); ++v) {
        AnimationEngineOptions o = eo;
        o.texel_reads = variants[v].texel_reads;
        engines.push_back(std::make_unique<AnimationEngine>(device, o));
        engines[v]->upload(build(set, variants[v].build));
        rows[v].result = crowd_result(family, variants[v].device, joints, variants[v].bytes);
        rows[v].run = [&, v] {
            views[v] = &engines[v]->sample(instances);
            return engines[v]->last_timing().device_seconds;
        };
        rows[v].error = [&, v] { return model_error(views[v]->model, sample_cpu(set, instances)); };
    }
    rows.back().result = crowd_result(family, "cpu reference", joints, variants[0].bytes);
    rows.back().run = [&] {
        const PoseBatch p = sample_cpu(set, instances);
        return 0.0;
    };
    measure(rows, runs, retime, report);
}

}  // namespace

void run_crowd(const Device& device, const Options& options, Report& report) {
    const int runs = options.runs > 0 ? std::max(options.runs, 20) : options.quick ? 30 : 100;
    CrowdOptions co;
    co.instances = options.crowd_instances;
    co.character.joints = options.crowd_joints;
    Crowd crowd = generate_crowd(co);
    const std::size_t n = crowd.instances.size(), joints = n * co.character.joints;
    const std::string size = std::to_string(n) + " x " + std::to_string(co.character.joints);
    auto retime = [&](int r) { randomize_times(crowd, static_cast<std::uint32_t>(r)); };

    if (options.progress) options.progress("crowd " + size + ": sample + hierarchy, float and quantized keys");
    sample_rows(device, "crowd/sample+hierarchy", crowd.set, crowd.instances, retime, runs, true, 1, report);
    {
        // Translation and scale tracks on every joint too (the default crowd animates rotations
        // and the root's translation only).
        CrowdOptions trs = co;
        trs.character.motion = JointMotion::full_trs;
        Crowd full = generate_crowd(trs);
        auto retime_full = [&](int r) { randomize_times(full, static_cast<std::uint32_t>(r)); };
        if (options.progress) options.progress("crowd " + size + ": full TRS on every joint");
        sample_rows(device, "crowd/full TRS sample+hierarchy", full.set, full.instances, retime_full, runs, true, 3,
                    report);
    }

    // The stages (anim_jobs.hpp): sampling alone (local transforms out), and two clips per
    // instance blended 50/50 then the hierarchy — crowd --blend 2.
    if (options.progress) options.progress("crowd " + size + ": stages (sample only, blended)");
    {
        AnimationEngine engine(device);
        engine.upload(crowd.set);
        std::vector<Instance> two(2 * n);
        auto retime_two = [&](int r) {
            retime(r);
            for (std::size_t i = 0; i < n; ++i) {
                two[i] = two[n + i] = crowd.instances[i];
                two[n + i].clip = (two[n + i].clip + 1) % static_cast<std::uint32_t>(crowd.set.clips.size());
            }
        };
        retime_two(0);
        LocalPoses local = engine.make_local_poses(crowd.instances), layers = engine.make_local_poses(two),
                   blended = engine.make_local_poses(crowd.instances);
        ModelPoses model = engine.make_model_poses(crowd.instances);
        std::vector<float> half(n, 0.5f);
        Frame frame(engine);
        std::vector<CrowdRow> rows(3);
        rows[0].result = crowd_result("crowd/sample only", "gpu", joints, 32 + 48);
        rows[0].result.note = "local transforms out (the sample stage)";
        rows[0].run = [&] {
            frame.begin();
            frame.add(SampleJob{crowd.instances, &local}).throw_if_failed();
            frame.run();
            return frame.device_seconds();
        };
        rows[0].error = [&] {
            const PoseBatch cpu = sample_cpu(crowd.set, crowd.instances);
            double worst = 0;
            for (std::size_t j = 0; j < cpu.local.size(); ++j)
                worst = std::max(worst, angle_between(Quat<double>(cpu.local[j].rotation),
                                                      Quat<double>(local.transforms()[j].rotation)));
            return worst;
        };
        rows[0].result.error_unit = "rad";
        rows[1].result = crowd_result("crowd/sample only", "cpu reference", joints, 32 + 48);
        rows[1].run = [&] {
            const PoseBatch p = sample_cpu(crowd.set, crowd.instances);
            return 0.0;
        };
        rows[2].result = crowd_result("crowd/blend 2 clips+hierarchy", "gpu", joints, 2 * 32 + 48);
        rows[2].result.note = "two sample stages, blend 50/50, local-to-model (crowd --blend 2)";
        rows[2].run = [&] {
            frame.begin();
            frame.add(SampleJob{two, &layers}).throw_if_failed();
            frame.add(BlendJob{{{&layers, 0, half, {}}, {&layers, n, half, {}}}, {}, &blended}).throw_if_failed();
            frame.add(LocalToModelJob{&blended, {}, &model}).throw_if_failed();
            frame.run();
            return frame.device_seconds();
        };
        measure(rows, runs, retime_two, report);
    }

    // Models given on the command line: their first animation, `crowd_instances` instances at
    // random times over the clip (fixed seed 3), every other one looping.
    for (const std::string& file : options.gltf_files) {
        const gltf::Asset asset = gltf::load(file);
        if (asset.clips.empty()) continue;
        AnimationSet set{{asset.skeleton}, {asset.clips[0]}};
        std::vector<Instance> instances(options.crowd_instances);
        const Clip& clip = set.clips[0];
        auto retime_model = [&](int r) {
            std::mt19937 rng(3 + static_cast<unsigned>(r));
            std::uniform_real_distribution<float> u(clip.start_time, clip.end_time);
            for (std::size_t i = 0; i < instances.size(); ++i)
                instances[i] = {0, 0, u(rng), i % 2 ? WrapMode::loop : WrapMode::clamp};
        };
        retime_model(0);
        const std::string name = std::filesystem::path(file).filename().string();
        if (options.progress) options.progress("model " + name);
        sample_rows(device, "model/" + name, set, instances, retime_model, runs, false, 1, report);
    }
}

}  // namespace quatvk::bench
