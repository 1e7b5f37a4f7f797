// Example: quatvk on the host renderer's own VkDevice (Device::adopt), three frames in flight.
// The crowd's set is uploaded once, one AnimationEngine samples it, and each frame slot has a
// Frame and pose buffers of its own; every frame is recorded into the renderer's command buffer
// (vulkan::begin_frame / end_frame) and submitted by the renderer with the slot's fence. The last
// three frames' model matrices are checked against the CPU reference (sample_cpu).
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device. QUATVK_VALIDATION=1: the validation
// layer on the renderer's instance, and any message it reports fails the example.
#include "check.hpp"
#include "host_device.hpp"

#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/vulkan.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <span>
#include <vector>

using example::HostDevice;

// [readme]
// quatvk on the renderer's device: the set uploaded once, one engine, a Frame per frame in flight.
void animate(HostDevice& host, const quatvk::anim::AnimationSet& animations,
             std::span<const std::vector<quatvk::anim::Instance>> frames) {
    const quatvk::Device device = quatvk::Device::adopt({  // the renderer's own objects: it keeps them
        .instance = host.instance, .physical_device = host.physical, .device = host.device,
        .queue_family = host.family, .queue = host.queue,  // a family with VK_QUEUE_COMPUTE_BIT
        .get_instance_proc_addr = host.get_instance_proc_addr, .shader_int64 = host.shader_int64});
    const quatvk::anim::ResidentSet set(device, animations);  // built and uploaded once
    quatvk::anim::AnimationEngine anim(set);                  // pipelines, once
    struct Slot { quatvk::anim::Frame frame; quatvk::anim::ModelPoses model; };  // one per frame in flight
    std::vector<Slot> slots;
    for (std::size_t i = 0; i < host.frames_in_flight(); ++i)
        slots.push_back({quatvk::anim::Frame(anim), anim.make_model_poses(frames[0])});
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const std::size_t i = k % slots.size();
        Slot& s = slots[i];
        VkCommandBuffer cmd = host.begin(i);  // after the fence of the slot's last frame
        quatvk::vulkan::begin_frame(s.frame, cmd);
        s.frame.add(quatvk::anim::PoseJob{frames[k], &s.model}).throw_if_failed();  // a job that does not validate records nothing
        quatvk::vulkan::end_frame(s.frame);  // recorded, nothing submitted
        quatvk::vulkan::barrier_before_read(device, cmd, VK_PIPELINE_STAGE_TRANSFER_BIT);  // the reader's stage
        host.read_back(i, quatvk::vulkan::buffer(s.model));  // the renderer's pass: here a copy
        host.submit(i);                                       // vkQueueSubmit with the slot's fence
    }
    host.wait_all();  // the GPU is done with quatvk's buffers before they go, and the VkDevice after them
}
// [/readme]

int main() {
    try {
        // The generator's default crowd (1000 characters of 64 joints, 4 clips), a frame every
        // 1/60 s: each frame the same characters at later times.
        const quatvk::anim::Crowd crowd = quatvk::anim::generate_crowd({});
        std::vector<std::vector<quatvk::anim::Instance>> frames(12, crowd.instances);
        for (std::size_t k = 0; k < frames.size(); ++k)
            for (quatvk::anim::Instance& c : frames[k]) c.time += static_cast<float>(k) / 60.0f;
        std::size_t joints = 0;
        for (const quatvk::anim::Instance& c : crowd.instances) joints += crowd.set.skeletons[c.skeleton].joint_count();

        double worst = 0;
        {
            HostDevice host(3, joints * sizeof(quatvk::Mat3x4));
            animate(host, crowd.set, frames);
            // Slot k % 3 holds what the last frame that used it read back: frames 9, 10 and 11.
            for (std::size_t k = frames.size() - 3; k < frames.size(); ++k) {
                const quatvk::anim::PoseBatch want = quatvk::anim::sample_cpu(crowd.set, frames[k]);
                worst = std::max(worst, quatvk::check::relative_matrix_error(host.read<quatvk::Mat3x4>(k % 3, joints), want.model));
            }
        }  // the renderer's device and instance destroyed: what was left on them is reported now
        if (!example::host_validation_clean()) return 1;
        const bool ok = worst <= quatvk::check::pose_bounds.matrix;
        std::printf("%s: %zu frames of %zu characters (%zu joints) in 3 frames in flight on the renderer's device; "
                    "the last 3 frames' model matrices within %.3g of sample_cpu (relative, bound %.3g)\n",
                    ok ? "ok" : "FAIL", frames.size(), crowd.instances.size(), joints, worst, quatvk::check::pose_bounds.matrix);
        return ok ? 0 : 1;
    } catch (const example::NoDevice& e) {
        std::printf("skipped: no Vulkan device (%s)\n", e.what());
        return 0;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
