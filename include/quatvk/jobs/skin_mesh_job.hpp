// SkinMeshJob: the skin cache — a resident mesh morphed and skinned (LBS or DQS) for instances of a pose.
// A job of an anim::Frame (quatvk/anim_frame.hpp): validate() checks the whole job and returns
// what is wrong, naming the job and the argument; Frame::add(job) validates and records it.
// Recording: src/anim/skin_mesh_job.cpp; shader: shaders/anim_skin_mesh*.comp.
#pragma once

#include <quatvk/anim_frame.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace quatvk::vulkan {
struct GpuInstances;  // quatvk/vulkan.hpp
struct BufferRange;
}

namespace quatvk::anim {

// skin mesh (the skin cache): instances [first_instance, first_instance + instances) of
// `skinning`'s layout (its skinning matrices: PoseJob's or SkinJob's output) skin `mesh`, morphed
// first, by `method` (quatvk/mesh.hpp states the formulas; skin_cpu is the reference). Instance
// k of the job (0 ≤ k < instances) writes its vertex v at k × mesh.vertex_count() + v of the
// output. An unskinned mesh is only morphed (skinning null, `instances` copies).
// Morph weights: `weights`, targets × instances floats (instance-major); or `sampled_weights`,
// a sample or pose job's MorphWeights over the same instances (its instance first_instance + k,
// the slot of the mesh's node_joint: read on the GPU, written earlier in the frame or by the
// caller); or neither: the mesh's default weights for every instance.
// Output: `output` (quatvk's), or `caller_output`, a range of the caller's VkBuffer with storage
// usage and an offset a multiple of minStorageBufferOffsetAlignment; with it the rigid
// fallbacks are not counted. At most one storage binding (maxStorageBufferRange) of output.
struct SkinMeshJob {
    const ResidentMesh* mesh = nullptr;
    const ModelPoses* skinning = nullptr;
    std::size_t first_instance = 0, instances = 1;
    std::span<const float> weights = {};
    SkinningMethod method = SkinningMethod::lbs;
    SkinnedVertices* output = nullptr;
    const vulkan::BufferRange* caller_output = nullptr;
    const MorphWeights* sampled_weights = nullptr;
    JobResult validate() const;
    JobResult record(FrameRecorder& frame) const;  // what Frame::add calls: validate(), then its dispatches
};

}  // namespace quatvk::anim
