// The skin cache's internals (skin_job.cpp), shared with quatvk/vulkan.hpp's implementation
// (src/vulkan/interop.cpp). Internal header.
#pragma once

#include <quatvk/anim_jobs.hpp>

#include "anim/engine_impl.hpp"

#include <string>
#include <vector>

namespace quatvk::anim::detail {

// A ResidentMesh's buffers: base vertices (SkinnedVertex layout), influences (uvec4 joints and
// weight bits, one or two pairs per vertex), morph deltas (SkinnedVertex layout, target-major).
struct MeshBuffers {
    AnimationEngine::Impl* engine = nullptr;
    gpu::Buffer base, influences, deltas;
    std::string name;
    std::size_t vertices = 0, targets = 0, influences_per_vertex = 0;
    std::uint32_t max_joint = 0;  // the largest joint index of any influence
    int node_joint = -1;          // Mesh::node_joint: the slot of sampled morph weights
    std::vector<float> default_weights;
    explicit MeshBuffers(AnimationEngine::Impl& e) : engine(&e), base(e.ctx), influences(e.ctx), deltas(e.ctx) {}
};

// SkinnedVertices' buffers: the vertices (a vertex buffer too) and the rigid-fallback counter.
struct VertexBuffer {
    AnimationEngine::Impl* engine = nullptr;
    gpu::Buffer data, counter;
    std::size_t vertices = 0;
    explicit VertexBuffer(AnimationEngine::Impl& e)
        : engine(&e), data(e.ctx, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT), counter(e.ctx) {}
};

}  // namespace quatvk::anim::detail
