// Example: a crowd of 1000 characters of 64 joints posed on the GPU in one call
// (quatvk::anim::AnimationEngine::sample), checked against the CPU reference (sample_cpu).
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device.
#include "check.hpp"

#include <quatvk/anim_engine.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

// [readme]
// Poses a crowd on the GPU (skeletons and clips uploaded once, then one call per frame) and
// returns joint `joint` of character `i`; every joint's model matrix is copied into `model`.
// A crowd is an AnimationSet (skeletons, clips) and its instances (clip, time, wrap mode each).
quatvk::Mat3x4 pose_crowd(const quatvk::anim::Crowd& crowd, std::size_t i, std::size_t joint,
                          std::vector<quatvk::Mat3x4>& model) {
    quatvk::anim::AnimationEngine anim;  // picks a device, builds the pipelines (once)
    anim.upload(crowd.set);              // skeletons and clips, resident on the GPU (once)
    const quatvk::anim::PoseView& pose = anim.sample(crowd.instances);  // per frame: only instances travel
    model.assign(pose.model.begin(), pose.model.end());  // the view is valid until the next sample()
    return pose.model[pose.first_joint[i] + joint];      // [R·S | T]: rows[r][3] is the translation
}
// [/readme]

int main() {
    if (example::no_vulkan_device()) return 0;
    try {
        // The generator's default crowd: 1000 characters of one 64-joint skeleton, 4 looping clips,
        // times spread over the clips and beyond (clamped or wrapped).
        const quatvk::anim::Crowd crowd = quatvk::anim::generate_crowd({});
        const std::size_t character = 42, joint = 63;
        std::vector<quatvk::Mat3x4> model;
        const quatvk::Mat3x4 m = pose_crowd(crowd, character, joint, model);
        if (!example::validation_clean()) return 1;

        const quatvk::anim::PoseBatch want = quatvk::anim::sample_cpu(crowd.set, crowd.instances);
        const quatvk::Mat3x4& want_m = want.model[want.first_joint[character] + joint];
        const double worst =
            std::max(quatvk::check::relative_matrix_error(model, want.model), quatvk::check::relative_matrix_error(m, want_m));
        const bool ok = worst <= quatvk::check::pose_bounds.matrix;
        std::printf("%s: %zu characters, %zu joints posed on the GPU; character %zu's joint %zu at (%.4f, %.4f, %.4f); "
                    "worst model-matrix difference from sample_cpu %.3g (relative, bound %.3g)\n",
                    ok ? "ok" : "FAIL", crowd.instances.size(), model.size(), character, joint, m.rows[0][3],
                    m.rows[1][3], m.rows[2][3], worst, quatvk::check::pose_bounds.matrix);
        return ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
