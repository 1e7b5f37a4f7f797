// The buffers the animation jobs read and write, made by an AnimationEngine (anim_engine.hpp) and
// tied to its upload: local poses, model (or skinning) matrices, morph weights, a resident mesh
// and the skin cache's vertices. Each is movable, not copyable; its host view is what the last
// frame that wrote it left (as VkBuffer ranges: quatvk/vulkan.hpp buffer()).
#pragma once

#include <quatvk/anim_engine.hpp>
#include <quatvk/mesh.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace quatvk::anim {

namespace detail {
struct PoseBuffer;  // src/anim/engine_impl.hpp
struct MeshBuffers;  // src/anim/skin_impl.hpp
struct VertexBuffer;
}

// What the pose buffers below share: a layout of instances (the skeleton of each) and the buffer
// behind it. Made by an engine, tied to its upload (a new upload invalidates it); movable, not
// copyable.
class PoseLayout {
public:
    std::size_t instances() const;
    std::span<const std::uint32_t> skeletons() const;  // the layout: skeleton of each instance

protected:
    PoseLayout();
    ~PoseLayout();
    PoseLayout(PoseLayout&&) noexcept;
    PoseLayout& operator=(PoseLayout&&) noexcept;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::PoseBuffer> buffer_;
};

// One local transform (anim::Transform) per joint of each instance of a layout: the instances'
// skeletons fix the joint counts; instance i starts at first_joint()[i].
class LocalPoses : public PoseLayout {
public:
    std::size_t joints() const;
    std::span<const std::uint32_t> first_joint() const;
    // Host view: the results of the last Frame::run() that wrote it; what the caller writes here
    // before run() is what the frame's jobs read (uploaded first on a discrete GPU).
    std::span<Transform> transforms();
    std::span<const Transform> transforms() const;
};

// One 3×4 matrix per joint of each instance of a layout (model or skinning matrices).
class ModelPoses : public PoseLayout {
public:
    std::size_t joints() const;
    std::span<const std::uint32_t> first_joint() const;
    std::span<Mat3x4> matrices();
    std::span<const Mat3x4> matrices() const;
};

// Morph-target weights of each instance of a layout (AnimationEngine::make_morph_weights): its
// skeleton's Skeleton::weight_count() floats from first_weight()[i], slot after slot as the
// skeleton lists its morph slots; the defaults until a sample or pose job writes them.
class MorphWeights : public PoseLayout {
public:
    std::size_t size() const;  // weights of every instance
    std::span<const std::uint32_t> first_weight() const;
    // Index of the first weight of `joint`'s slot for instance i (a mesh's node_joint). Throws
    // InvalidInput for an instance out of range or a joint without a slot in its skeleton.
    std::size_t offset_of(std::size_t instance, int joint) const;
    // Host view: the results of the last Frame::run() that wrote it (as LocalPoses).
    std::span<float> values();
    std::span<const float> values() const;
};

// A mesh resident on the engine's device for the skin cache (AnimationEngine::upload_mesh):
// vertices, influences and morph deltas, uploaded once, read by any number of SkinMeshJobs and
// frames. Movable, not copyable.
class ResidentMesh {
public:
    ResidentMesh();
    ~ResidentMesh();
    ResidentMesh(ResidentMesh&&) noexcept;
    ResidentMesh& operator=(ResidentMesh&&) noexcept;

    const std::string& name() const;
    std::size_t vertex_count() const;
    std::size_t targets() const;      // morph targets
    std::size_t influences() const;   // 0 (not skinned), 4 or 8
    bool skinned() const;
    std::span<const float> default_weights() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::MeshBuffers> buffer_;
};

// The skin cache's output (AnimationEngine::make_skinned_vertices): SkinnedVertex records, a
// storage buffer and a vertex buffer (quatvk/vulkan.hpp buffer()). Movable, not copyable.
class SkinnedVertices {
public:
    SkinnedVertices();
    ~SkinnedVertices();
    SkinnedVertices(SkinnedVertices&&) noexcept;
    SkinnedVertices& operator=(SkinnedVertices&&) noexcept;

    std::size_t size() const;  // vertices
    // Host view: what the last Frame::run() (or wait()) that wrote it left.
    std::span<SkinnedVertex> vertices();
    std::span<const SkinnedVertex> vertices() const;
    // DQS: vertices skinned by LBS instead because an influence was not rigid (mesh.hpp), summed
    // over the jobs of the last frame that wrote this output (read after run() or wait()).
    std::size_t rigid_fallbacks() const;

private:
    friend struct ::quatvk::detail::ImplAccess;
    friend class AnimationEngine;
    std::unique_ptr<detail::VertexBuffer> buffer_;
};

}  // namespace quatvk::anim
