// Example: the stages — every character plays two clips at once, blended with weights of its
// own, then posed by the hierarchy: three jobs recorded into one Frame, one submission a frame.
// Checked against the CPU reference (sample_cpu, blend_cpu, the hierarchy with multiply()).
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device.
#include "check.hpp"

#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>

#include <cstdio>
#include <exception>
#include <span>
#include <vector>

// [readme]
// two_clips: clip A of every character, then clip B of every character (n = weight_a.size()).
// Returns the blended poses' model matrices; a game would run the frame loop once a frame.
quatvk::anim::ModelPoses blend_and_pose(quatvk::anim::AnimationEngine& anim,
                                        std::span<const quatvk::anim::Instance> two_clips,
                                        std::span<const float> weight_a, std::span<const float> weight_b) {
    using namespace quatvk::anim;
    const std::size_t n = weight_a.size();
    // Made once, reused every frame: nothing is allocated per frame.
    LocalPoses layers = anim.make_local_poses(two_clips), blended = anim.make_local_poses(two_clips.first(n));
    ModelPoses model = anim.make_model_poses(two_clips.first(n));
    Frame frame(anim);
    frame.begin();  // waits for this frame's previous submission only
    for (const JobResult& r : {frame.add(SampleJob{two_clips, &layers}),
                               frame.add(BlendJob{{{&layers, 0, weight_a, {}}, {&layers, n, weight_b, {}}}, {}, &blended}),
                               frame.add(LocalToModelJob{&blended, {}, &model})})
        if (!r) throw quatvk::Error(r.message);  // a job that does not validate records nothing
    frame.run();  // one submission, a barrier between the jobs; or submit() now and wait() later
    return model;  // model.matrices(): the host view; quatvk::vulkan::buffer(model) on the GPU
}
// [/readme]

int main() {
    if (example::no_vulkan_device()) return 0;
    try {
        // The generator's crowd (one 64-joint skeleton, 4 clips), 200 characters; each plays its
        // own clip and the next one, weighted 0.3 … 0.9 against the rest.
        quatvk::anim::CrowdOptions options;
        options.instances = 200;
        const quatvk::anim::Crowd crowd = quatvk::anim::generate_crowd(options);
        const std::size_t n = crowd.instances.size();
        const std::size_t clips = crowd.set.clips.size();
        std::vector<quatvk::anim::Instance> two_clips(crowd.instances);
        std::vector<float> weight_a(n), weight_b(n);
        for (std::size_t i = 0; i < n; ++i) {
            quatvk::anim::Instance b = crowd.instances[i];
            b.clip = static_cast<std::uint32_t>((b.clip + 1) % clips);
            two_clips.push_back(b);
            weight_a[i] = 0.3f + 0.6f * static_cast<float>(i % 7) / 6.0f;
            weight_b[i] = 1.0f - weight_a[i];
        }
        std::vector<quatvk::Mat3x4> gpu;
        std::vector<std::uint32_t> first_joint;
        {
            quatvk::anim::AnimationEngine anim;
            anim.upload(crowd.set);
            const quatvk::anim::ModelPoses model = blend_and_pose(anim, two_clips, weight_a, weight_b);
            gpu.assign(model.matrices().begin(), model.matrices().end());
            first_joint.assign(model.first_joint().begin(), model.first_joint().end());
        }
        if (!example::validation_clean()) return 1;

        // The CPU reference: both clips sampled, blended, then parent · local down each skeleton.
        const quatvk::anim::PoseBatch layers = quatvk::anim::sample_cpu(crowd.set, two_clips);
        const std::span<const std::uint32_t> layer_first(layers.first_joint);
        const quatvk::anim::BlendLayerCpu cpu_layers[2] = {{layers.local, layer_first.first(n), weight_a, {}},
                                                           {layers.local, layer_first.subspan(n, n), weight_b, {}}};
        std::vector<std::uint32_t> skeletons(n);
        for (std::size_t i = 0; i < n; ++i) skeletons[i] = crowd.instances[i].skeleton;
        std::vector<quatvk::anim::Transform> local(gpu.size());
        quatvk::anim::blend_cpu(crowd.set, skeletons, first_joint, cpu_layers, {}, quatvk::anim::BlendJob{}.threshold, local);
        std::vector<quatvk::Mat3x4> want(local.size());
        for (std::size_t i = 0; i < n; ++i) {
            const quatvk::anim::Skeleton& sk = crowd.set.skeletons[skeletons[i]];
            const std::size_t f = first_joint[i];
            for (std::size_t j = 0; j < sk.joint_count(); ++j) {
                const quatvk::Mat3x4 m = quatvk::anim::to_mat3x4(local[f + j]);
                const int p = sk.parents[j];
                want[f + j] = p < 0 ? m : quatvk::anim::multiply(want[f + std::size_t(p)], m);
            }
        }
        const double worst = quatvk::check::relative_matrix_error(gpu, want);
        const bool ok = worst <= quatvk::check::pose_bounds.matrix;
        std::printf("%s: %zu characters, two clips each blended and posed on the GPU (%zu joints); worst model-matrix "
                    "difference from sample_cpu + blend_cpu + the hierarchy %.3g (relative, bound %.3g)\n",
                    ok ? "ok" : "FAIL", n, gpu.size(), worst, quatvk::check::pose_bounds.matrix);
        return ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
