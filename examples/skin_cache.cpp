// Example: the skin cache — a mesh made resident once, then per frame posed and skinned on the
// GPU into a vertex buffer that every render pass draws. The mesh is the generator's twisted
// cylinder (the candy wrapper), skinned by dual quaternions for 8 characters at different times.
// Checked against the CPU reference (sample_cpu's skinning matrices, skin_cpu).
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device.
#include "check.hpp"

#include <quatvk/anim_jobs.hpp>
#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/mesh.hpp>

#include <cstdio>
#include <exception>
#include <span>
#include <vector>

// [readme]
// Skins `mesh` for every instance (positions, normals, tangents) into `vertices` (resized).
void skin_on_gpu(quatvk::anim::AnimationEngine& anim, const quatvk::anim::Mesh& mesh,
                 std::span<const quatvk::anim::Instance> instances, std::vector<quatvk::anim::SkinnedVertex>& vertices) {
    using namespace quatvk::anim;
    // Once: the mesh resident (vertices, up to 8 influences, morph deltas), and per frame in
    // flight the pose buffers, the morph weights and the skinned vertex buffer.
    const ResidentMesh body = anim.upload_mesh(mesh);
    ModelPoses model = anim.make_model_poses(instances), skinning = anim.make_model_poses(instances);
    MorphWeights weights = anim.make_morph_weights(instances);
    SkinnedVertices cache = anim.make_skinned_vertices(instances.size() * body.vertex_count());
    Frame frame(anim);
    frame.begin();
    for (const JobResult& r :
         {frame.add(PoseJob{instances, &model, &skinning, nullptr, &weights}),  // matrices and morph weights
          frame.add(SkinMeshJob{.mesh = &body, .skinning = &skinning, .instances = instances.size(),
                                .method = SkinningMethod::dqs, .output = &cache,
                                .sampled_weights = body.targets() ? &weights : nullptr})})  // morph first, if any
        if (!r) throw quatvk::Error(r.message);
    frame.run();
    // A renderer binds quatvk::vulkan::buffer(cache) with vkCmdBindVertexBuffers (48 bytes a
    // vertex: position, normal, tangent) after barrier_before_read(..., VERTEX_INPUT), or passes
    // .caller_output = its own VkBuffer range. Here: the host view.
    vertices.assign(cache.vertices().begin(), cache.vertices().end());
}
// [/readme]

int main() {
    if (example::no_vulkan_device()) return 0;
    try {
        const quatvk::anim::TwistCylinder twist = quatvk::anim::generate_twist_cylinder();
        quatvk::anim::AnimationSet set;
        set.skeletons.push_back(twist.skeleton);
        set.clips.push_back(twist.clip);
        std::vector<quatvk::anim::Instance> instances;
        for (int i = 0; i < 8; ++i) instances.push_back({0, 0, 0.25f * static_cast<float>(i), quatvk::anim::WrapMode::clamp});
        std::vector<quatvk::anim::SkinnedVertex> gpu;
        {
            quatvk::anim::AnimationEngine anim;
            anim.upload(set);
            skin_on_gpu(anim, twist.mesh, instances, gpu);
        }
        if (!example::validation_clean()) return 1;

        // The CPU reference: the same skinning matrices from sample_cpu, skinned by skin_cpu.
        const quatvk::anim::PoseBatch pose = quatvk::anim::sample_cpu(set, instances);
        const std::size_t v = twist.mesh.vertex_count(), joints = set.skeletons[0].joint_count();
        std::vector<quatvk::anim::SkinnedVertex> want(gpu.size());
        for (std::size_t i = 0; i < instances.size(); ++i)
            quatvk::anim::skin_cpu(twist.mesh, std::span<const quatvk::Mat3x4>(pose.skinning).subspan(pose.first_joint[i], joints), {},
                                   quatvk::anim::SkinningMethod::dqs, std::span(want).subspan(i * v, v));
        // docs/accuracy.md (skinning): positions within 1e-6 of the mesh's extent (its largest
        // coordinate, here the height 2), normals and tangents within 2e-6 rad: check::skin_bounds.
        const quatvk::check::SkinError e = quatvk::check::compare_skinned(gpu, want);
        const quatvk::check::SkinBounds bound = quatvk::check::skin_bounds;
        const bool ok = e.position <= bound.position && e.direction <= bound.direction && e.w_mismatches == 0;  // NaN: ∞
        std::printf("%s: %zu instances × %zu vertices skinned by DQS on the GPU; worst position difference from skin_cpu "
                    "%.3g of the extent (bound %.3g), normal/tangent %.3g rad (bound %.3g)\n",
                    ok ? "ok" : "FAIL", instances.size(), v, e.position, bound.position, e.direction, bound.direction);
        return ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
