// Example: GPU-driven input. The host renderer's own buffers hold this frame's visible instances
// (anim::Instance records) and their count; quatvk's pose job reads them on the GPU, in the
// renderer's command buffer, into a slot layout (make_model_slots). A renderer would write them
// in a culling pass on the GPU; here the host writes them through mapped memory instead, standing
// in for that pass. The matrices are checked against the CPU reference (sample_cpu).
// Prints "ok: ..." and exits 0 within the documented tolerance, "FAIL: ..." and 1 otherwise;
// "skipped: no Vulkan device (...)" and 0 without a device. QUATVK_VALIDATION=1: the validation
// layer on the renderer's instance, and any message it reports fails the example.
#include "check.hpp"
#include "host_device.hpp"

#include <quatvk/compare.hpp>
#include <quatvk/generator.hpp>
#include <quatvk/vulkan.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <span>
#include <vector>

using example::HostDevice;

// [readme]
// GPU-driven input: `list` holds up to `capacity` anim::Instance records (16 bytes each), `count`
// how many this frame (a uint32), both written on the GPU by the renderer; quatvk reads them there.
void pose_visible(HostDevice& host, const quatvk::Device& device, quatvk::anim::AnimationEngine& anim,
                  VkBuffer list, VkBuffer count, std::size_t capacity) {
    // The output: record i's joints at slot i (from i × the largest skeleton's joint count).
    quatvk::anim::ModelPoses slots = anim.make_model_slots(capacity);
    const quatvk::vulkan::GpuInstances visible{.instances = {list, 0, capacity * sizeof(quatvk::anim::Instance)},
                                               .count = {count, 0, sizeof(std::uint32_t)}, .capacity = capacity};
    quatvk::anim::Frame frame(anim);
    VkCommandBuffer cmd = host.begin(0);
    // ... the renderer's culling pass, recorded here, writes list and count ...
    quatvk::vulkan::begin_frame(frame, cmd);
    const quatvk::JobResult posed = frame.add(quatvk::anim::PoseJob{.model = &slots, .gpu_instances = &visible});
    if (!posed) throw quatvk::Error(posed.message);
    quatvk::vulkan::end_frame(frame);
    quatvk::vulkan::barrier_before_read(device, cmd, VK_PIPELINE_STAGE_TRANSFER_BIT);  // the reader's stage
    host.read_back(0, quatvk::vulkan::buffer(slots));  // the renderer's pass reading the matrices: here a copy
    host.submit(0);
    host.wait_all();  // before the slots and the frame go
}
// [/readme]

int main() {
    try {
        // The generator's default crowd (1000 characters of one 64-joint skeleton); "visible" this
        // frame: every fifth character, 200 of them, in a list of room for 256.
        const quatvk::anim::Crowd crowd = quatvk::anim::generate_crowd({});
        const std::size_t capacity = 256, stride = crowd.set.skeletons[0].joint_count();
        std::vector<quatvk::anim::Instance> visible;
        for (std::size_t i = 0; i < crowd.instances.size(); i += 5) visible.push_back(crowd.instances[i]);
        static_assert(sizeof(quatvk::anim::Instance) == 16);  // the GPU's record (quatvk/vulkan.hpp)

        double worst = 0;
        {
            HostDevice host(1, capacity * stride * sizeof(quatvk::Mat3x4));
            const example::HostBuffer list = host.make_buffer(capacity * sizeof(quatvk::anim::Instance),
                                                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
            const example::HostBuffer count = host.make_buffer(sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
            // Standing in for the renderer's culling pass: the records and their count, written
            // through mapped memory (visible to the GPU at the next vkQueueSubmit).
            std::memcpy(list.mapped, visible.data(), visible.size() * sizeof(quatvk::anim::Instance));
            const auto n = static_cast<std::uint32_t>(visible.size());
            std::memcpy(count.mapped, &n, sizeof n);
            {
                const quatvk::Device device = quatvk::Device::adopt(host.adopt_info());
                quatvk::anim::AnimationEngine anim(device);
                anim.upload(crowd.set);  // resident, once
                pose_visible(host, device, anim, list.buffer, count.buffer, capacity);
            }  // quatvk's objects on the renderer's device are gone before it
            // Slot i holds record i's joints (the slots past the count are not written).
            const quatvk::anim::PoseBatch want = quatvk::anim::sample_cpu(crowd.set, visible);
            const std::span<const quatvk::Mat3x4> got = host.read<quatvk::Mat3x4>(0, capacity * stride);
            for (std::size_t i = 0; i < visible.size(); ++i)
                worst = std::max(worst, quatvk::check::relative_matrix_error(
                                            got.subspan(i * stride, stride), std::span(want.model).subspan(want.first_joint[i], stride)));
        }  // the renderer's device and instance destroyed: what was left on them is reported now
        if (!example::host_validation_clean()) return 1;
        const bool ok = worst <= quatvk::check::pose_bounds.matrix;
        std::printf("%s: %zu GPU-driven instances (list of %zu) posed on the renderer's device; model matrices within "
                    "%.3g of sample_cpu (relative, bound %.3g)\n",
                    ok ? "ok" : "FAIL", visible.size(), capacity, worst, quatvk::check::pose_bounds.matrix);
        return ok ? 0 : 1;
    } catch (const example::NoDevice& e) {
        std::printf("skipped: no Vulkan device (%s)\n", e.what());
        return 0;
    } catch (const std::exception& e) {
        std::printf("FAIL: %s\n", e.what());
        return 1;
    }
}
