// The skin cache (quatvk/jobs/skin_mesh_job.hpp SkinMeshJob): resident meshes, the output
// vertices, the job's validation and its dispatches of shaders/anim_skin_mesh.comp.
#include <quatvk/jobs/skin_mesh_job.hpp>
#include <quatvk/vulkan.hpp>  // BufferRange (the caller's output)

#include "anim/engine_impl.hpp"
#include "anim/skin_impl.hpp"
#include "gpu/impl_access.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace quatvk::anim {

static_assert(static_cast<std::uint32_t>(SkinningMethod::lbs) == QUATVK_SKIN_METHOD_LBS &&
              static_cast<std::uint32_t>(SkinningMethod::dqs) == QUATVK_SKIN_METHOD_DQS);
static_assert(kRigidTolerance == float(QUATVK_SKIN_RIGID_TOLERANCE));
static_assert(sizeof(SkinnedVertex) == 48 && offsetof(SkinnedVertex, normal) == 16 && offsetof(SkinnedVertex, tangent) == 32,
              "the shader's Vertex (three vec4)");

using detail::fail;
using detail::MeshBuffers;
using detail::PoseBuffer;
using detail::VertexBuffer;

namespace {

template <class T> auto* buffer_of(const T* x) { return x ? ::quatvk::detail::ImplAccess::pose(*x) : nullptr; }

std::string count_text(std::size_t n) { return std::to_string(n); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// ResidentMesh, SkinnedVertices
// ---------------------------------------------------------------------------------------------
ResidentMesh::ResidentMesh() = default;
ResidentMesh::~ResidentMesh() = default;
ResidentMesh::ResidentMesh(ResidentMesh&&) noexcept = default;
ResidentMesh& ResidentMesh::operator=(ResidentMesh&&) noexcept = default;
const std::string& ResidentMesh::name() const {
    static const std::string none;
    return buffer_ ? buffer_->name : none;
}
std::size_t ResidentMesh::vertex_count() const { return buffer_ ? buffer_->vertices : 0; }
std::size_t ResidentMesh::targets() const { return buffer_ ? buffer_->targets : 0; }
std::size_t ResidentMesh::influences() const { return buffer_ ? buffer_->influences_per_vertex : 0; }
bool ResidentMesh::skinned() const { return influences() != 0; }
std::span<const float> ResidentMesh::default_weights() const {
    return buffer_ ? std::span<const float>(buffer_->default_weights) : std::span<const float>();
}

SkinnedVertices::SkinnedVertices() = default;
SkinnedVertices::~SkinnedVertices() = default;
SkinnedVertices::SkinnedVertices(SkinnedVertices&&) noexcept = default;
SkinnedVertices& SkinnedVertices::operator=(SkinnedVertices&&) noexcept = default;
std::size_t SkinnedVertices::size() const { return buffer_ ? buffer_->vertices : 0; }
std::span<SkinnedVertex> SkinnedVertices::vertices() {
    return buffer_ ? std::span<SkinnedVertex>(buffer_->data.as<SkinnedVertex>(), buffer_->vertices)
                   : std::span<SkinnedVertex>();
}
std::span<const SkinnedVertex> SkinnedVertices::vertices() const {
    return buffer_ ? std::span<const SkinnedVertex>(buffer_->data.as<SkinnedVertex>(), buffer_->vertices)
                   : std::span<const SkinnedVertex>();
}
std::size_t SkinnedVertices::rigid_fallbacks() const { return buffer_ ? *buffer_->counter.as<std::uint32_t>() : 0; }

ResidentMesh AnimationEngine::upload_mesh(const Mesh& mesh) {
    Impl& e = *impl_;
    if (mesh.skinned && !e.set)
        throw InvalidInput("upload_mesh: mesh '" + mesh.name + "' is skinned: upload() or use() a set first (its skeletons)");
    mesh.validate(mesh.skinned ? e.set->max_joints : 0);
    const std::size_t n = mesh.vertex_count();
    const std::size_t binding = e.ctx.limits().maxStorageBufferRange;
    const std::size_t influences = mesh.influences();
    const std::size_t delta_bytes = mesh.targets.size() * n * sizeof(SkinnedVertex);
    if (n == 0) throw InvalidInput("upload_mesh: mesh '" + mesh.name + "' has no vertices");
    if (n * sizeof(SkinnedVertex) > binding || delta_bytes > binding || n >= (std::size_t(1) << 31))
        throw InvalidInput("upload_mesh: mesh '" + mesh.name + "' (" + count_text(n) + " vertices, " +
                           count_text(mesh.targets.size()) + " morph targets) is more than one storage binding of this device covers (" +
                           count_text(binding) + " bytes)");

    ResidentMesh r;
    r.buffer_ = std::make_unique<MeshBuffers>(e);
    MeshBuffers& b = *r.buffer_;
    b.name = mesh.name;
    b.vertices = n;
    b.targets = mesh.targets.size();
    b.influences_per_vertex = influences;
    b.default_weights = mesh.default_weights;
    b.node_joint = mesh.node_joint;

    b.base.resize(n * sizeof(SkinnedVertex));
    auto* base = b.base.as<SkinnedVertex>();
    for (std::size_t v = 0; v < n; ++v) {
        base[v].position = glm::vec4(mesh.positions[v], 1);
        base[v].normal = glm::vec4(mesh.normals.empty() ? glm::vec3(0) : mesh.normals[v], 0);
        base[v].tangent = mesh.tangents.empty() ? glm::vec4(0) : mesh.tangents[v];
    }
    // Influences: (joints, weight bits) per set of four.
    b.influences.resize(std::max<std::size_t>(1, n * influences / 4 * 2) * sizeof(glm::uvec4));
    auto* inf = b.influences.as<glm::uvec4>();
    for (std::size_t v = 0; v < n && influences > 0; ++v)
        for (std::size_t set = 0; set < influences / 4; ++set) {
            const glm::uvec4 j = set ? mesh.joints1[v] : mesh.joints[v];
            const glm::vec4 w = set ? mesh.weights1[v] : mesh.weights[v];
            inf[(influences / 2) * v + 2 * set] = j;
            std::memcpy(&inf[(influences / 2) * v + 2 * set + 1], &w, sizeof w);
            for (int i = 0; i < 4; ++i) b.max_joint = std::max(b.max_joint, j[i]);
        }
    b.deltas.resize(std::max<std::size_t>(delta_bytes, sizeof(SkinnedVertex)));  // a whole texel view without targets
    auto* deltas = b.deltas.as<SkinnedVertex>();
    for (std::size_t k = 0; k < mesh.targets.size(); ++k) {
        const MorphTarget& t = mesh.targets[k];
        for (std::size_t v = 0; v < n; ++v) {
            SkinnedVertex& d = deltas[k * n + v];
            d.position = glm::vec4(t.positions.empty() ? glm::vec3(0) : t.positions[v], 0);
            d.normal = glm::vec4(t.normals.empty() ? glm::vec3(0) : t.normals[v], 0);
            d.tangent = glm::vec4(t.tangents.empty() ? glm::vec3(0) : t.tangents[v], 0);
        }
    }
    // Copied to the device once (staged memory: a discrete GPU; a no-op on unified memory).
    gpu::Commands cmd(e.ctx);
    cmd.begin();
    cmd.upload(b.base);
    cmd.upload(b.influences);
    cmd.upload(b.deltas);
    cmd.run();
    return r;
}

SkinnedVertices AnimationEngine::make_skinned_vertices(std::size_t vertices) {
    Impl& e = *impl_;
    const std::size_t binding = e.ctx.limits().maxStorageBufferRange;
    if (vertices == 0) throw InvalidInput("make_skinned_vertices: 0 vertices (at least one)");
    if (vertices > binding / sizeof(SkinnedVertex))
        throw InvalidInput("make_skinned_vertices: " + count_text(vertices) + " vertices (" +
                           count_text(vertices * sizeof(SkinnedVertex)) +
                           " bytes) are more than one storage binding of this device covers (" + count_text(binding) + ")");
    SkinnedVertices s;
    s.buffer_ = std::make_unique<VertexBuffer>(e);
    s.buffer_->vertices = vertices;
    s.buffer_->data.resize(vertices * sizeof(SkinnedVertex));
    std::memset(s.buffer_->data.data(), 0, vertices * sizeof(SkinnedVertex));
    s.buffer_->counter.resize(16);
    std::memset(s.buffer_->counter.data(), 0, 16);
    return s;
}

// ---------------------------------------------------------------------------------------------
// The job
// ---------------------------------------------------------------------------------------------
JobResult SkinMeshJob::validate() const {
    const std::string job = "SkinMeshJob";
    const MeshBuffers* m = buffer_of(mesh);
    if (!m) return fail(job, "mesh is missing (null, or a ResidentMesh made by default)");
    AnimationEngine::Impl& e = *m->engine;
    if (instances == 0) return fail(job, "instances is 0 (nothing to skin)");
    const PoseBuffer* skin = detail::buffer_of(skinning);
    if (m->influences_per_vertex > 0) {
        if (!skinning)
            return fail(job, "mesh '" + m->name + "' is skinned: give its skinning matrices (a ModelPoses: PoseJob or SkinJob output)");
        if (JobResult r = detail::check_pose(job, "skinning", skin, skin->slots); !r) return r;
        if (skin->engine != m->engine) return fail(job, "skinning and mesh belong to different engines");
        const std::size_t layout = skin->first_joint.size();
        if (first_instance > layout || instances > layout - first_instance)
            return fail(job, "instances [" + count_text(first_instance) + ", " + count_text(first_instance + instances) +
                                 ") are outside the skinning layout's " + count_text(layout));
        for (std::size_t i = first_instance; i < first_instance + instances; ++i) {
            const std::size_t joints = skin->slots ? e.set->max_joints : e.set->skeleton_info[skin->skeletons[i]].joints;
            if (m->max_joint >= joints)
                return fail(job, "mesh '" + m->name + "' names joint " + count_text(m->max_joint) + " but instance " +
                                     count_text(i) + "'s skeleton has " + count_text(joints) + " joints");
        }
    } else if (skinning) {
        return fail(job, "mesh '" + m->name + "' is not skinned (morph only): skinning must be null");
    }
    if (sampled_weights) {
        const PoseBuffer* w = detail::buffer_of(sampled_weights);
        if (!weights.empty()) return fail(job, "both weights and sampled_weights are given: one of them");
        if (!w) return fail(job, "sampled_weights is a MorphWeights made by default");
        if (w->engine != m->engine) return fail(job, "sampled_weights and mesh belong to different engines");
        if (w->set_id != e.set->id) return fail(job, "sampled_weights were made before the engine's last upload() or use()");
        const std::size_t layout = w->skeletons.size();
        if (first_instance > layout || instances > layout - first_instance)
            return fail(job, "instances [" + count_text(first_instance) + ", " + count_text(first_instance + instances) +
                                 ") are outside sampled_weights' " + count_text(layout));
        if (m->targets == 0) return fail(job, "mesh '" + m->name + "' has no morph targets: sampled_weights must be null");
        for (std::size_t i = first_instance; i < first_instance + instances; ++i) {
            std::size_t k = 0;
            const auto& slots = e.set->morph_slots[w->skeletons[i]];
            for (std::size_t s = 0; s < slots.size(); ++s)
                if (static_cast<int>(slots[s].x) == m->node_joint)
                    k = (s + 1 < slots.size() ? slots[s + 1].y : e.set->skeleton_info[w->skeletons[i]].weights) - slots[s].y;
            if (k != m->targets)
                return fail(job, "sampled_weights: instance " + count_text(i) + "'s skeleton has " +
                                     (k ? count_text(k) + " weights" : std::string("no morph slot")) + " for joint " +
                                     std::to_string(m->node_joint) + ", mesh '" + m->name + "' " + count_text(m->targets) +
                                     " targets");
        }
    }
    if (!weights.empty()) {
        if (weights.size() != m->targets * instances)
            return fail(job, count_text(weights.size()) + " morph weights for " + count_text(m->targets) + " targets × " +
                                 count_text(instances) + " instances (or none: the mesh's default weights)");
        for (std::size_t i = 0; i < weights.size(); ++i)
            if (!std::isfinite(weights[i])) return fail(job, "morph weight " + count_text(i) + " is not finite");
    }
    if ((output != nullptr) == (caller_output != nullptr))
        return fail(job, output ? "both output and caller_output are given: one of them"
                                : "output is missing: give output (SkinnedVertices) or caller_output (a VkBuffer range)");
    const std::size_t vertices = m->vertices * instances;
    const std::size_t bytes = vertices * sizeof(SkinnedVertex);
    if (bytes > e.ctx.limits().maxStorageBufferRange)
        return fail(job, count_text(vertices) + " output vertices (" + count_text(bytes) +
                             " bytes) are more than one storage binding covers: fewer instances per job");
    if (output) {
        const VertexBuffer* out = buffer_of(output);
        if (!out) return fail(job, "output is a SkinnedVertices made by default");
        if (out->engine != m->engine) return fail(job, "output and mesh belong to different engines");
        if (out->vertices < vertices)
            return fail(job, "output has " + count_text(out->vertices) + " vertices for " + count_text(instances) + " × " +
                                 count_text(m->vertices));
    } else {
        const vulkan::BufferRange& r = *caller_output;
        if (r.buffer == VK_NULL_HANDLE) return fail(job, "caller_output's buffer is VK_NULL_HANDLE");
        if (r.range < bytes)
            return fail(job, "caller_output's range is " + count_text(r.range) + " bytes for " + count_text(bytes));
        const VkDeviceSize align = e.ctx.limits().minStorageBufferOffsetAlignment;
        if (align > 0 && r.offset % align != 0)
            return fail(job, "caller_output's offset " + count_text(r.offset) +
                                 " is not a multiple of minStorageBufferOffsetAlignment (" + count_text(align) + ")");
    }
    return {};
}

JobResult SkinMeshJob::record(FrameRecorder& f) const {
    if (JobResult r = validate(); !r) return r;
    const SkinMeshJob& job = *this;
    AnimationEngine::Impl& e = f.engine;
    const MeshBuffers& mesh = *buffer_of(job.mesh);
    const PoseBuffer* skin = detail::buffer_of(job.skinning);
    const PoseBuffer* sampled = detail::buffer_of(job.sampled_weights);
    if (JobResult r = f.begin_job("SkinMeshJob", mesh.engine, {skin, sampled}); !r) return r;

    // Morph weights: per instance of the job, its first weight (all at 0 for the defaults).
    const std::size_t k = mesh.targets, n = job.instances;
    const gpu::Buffer* weights = nullptr;
    gpu::Buffer* offsets = nullptr;
    if (k > 0 && sampled) {
        weights = &sampled->data;
        offsets = &f.next_scratch(n * sizeof(std::uint32_t));
        auto* o = offsets->as<std::uint32_t>();
        for (std::size_t i = 0; i < n; ++i)
            o[i] = static_cast<std::uint32_t>(job.sampled_weights->offset_of(job.first_instance + i, mesh.node_joint));
        f.upload_scratch(*offsets);
    } else if (k > 0) {
        const bool defaults = job.weights.empty();
        gpu::Buffer& w = f.next_scratch((defaults ? k : k * n) * sizeof(float));
        std::memcpy(w.data(), defaults ? mesh.default_weights.data() : job.weights.data(), (defaults ? k : k * n) * sizeof(float));
        weights = &w;
        offsets = &f.next_scratch(n * sizeof(std::uint32_t));
        auto* o = offsets->as<std::uint32_t>();
        for (std::size_t i = 0; i < n; ++i) o[i] = defaults ? 0u : static_cast<std::uint32_t>(i * k);
        f.upload_scratch(w);
        f.upload_scratch(*offsets);
    }

    // The output and its counter (zeroed by the first job of the frame that writes it).
    const std::size_t bytes = mesh.vertices * n * sizeof(SkinnedVertex);
    gpu::Buffer::Range out_range{};
    gpu::Buffer* counter = nullptr;
    if (job.output) {
        VertexBuffer& out = *buffer_of(job.output);
        out_range = out.data.range(0, bytes);
        counter = &out.counter;
        if (std::find(f.read_back.begin(), f.read_back.end(), counter) == f.read_back.end()) {
            *counter->as<std::uint32_t>() = 0;
            f.cmd->upload(*counter);
            f.read_back.push_back(counter);
            f.read_back.push_back(&out.data);
        }
    } else {
        gpu::Buffer& caller = f.borrow(job.caller_output->buffer, job.caller_output->offset + bytes);
        out_range = caller.range(job.caller_output->offset, bytes);
        counter = &f.next_scratch(16);  // not reported
        *counter->as<std::uint32_t>() = 0;
        f.upload_scratch(*counter);
    }

    const gpu::Buffer& matrices = skin ? skin->data : e.read_placeholder;
    // Texel reads where the engine takes them (AnimationEngineOptions::texel_reads) and every
    // view stays within maxTexelBufferElements; else storage buffers (same bits).
    const std::size_t max_texels = e.ctx.limits().maxTexelBufferElements;
    const bool texel = e.options.texel_reads && e.ctx.texel_reads() &&
                       std::max({mesh.base.size(), mesh.influences.size(), mesh.deltas.size(), matrices.size()}) / 16 <=
                           max_texels;
    static const gpu::ShaderBuilds builds{QUATVK_SHADER(anim_skin_mesh), {}, QUATVK_SHADER(anim_skin_mesh_texel), {}};
    gpu::ComputePipeline& pipeline =
        e.ctx.pipeline(builds.pick(texel, false),
                       gpu::Specialization{}
                           .set(QUATVK_SKIN_SPEC_METHOD, static_cast<std::uint32_t>(job.method))
                           .set(QUATVK_SKIN_SPEC_INFLUENCES, static_cast<std::uint32_t>(mesh.influences_per_vertex)));
    auto read = [texel](const gpu::Buffer& b) {
        return texel ? b.texels(VK_FORMAT_R32G32B32A32_UINT, 0, b.size()) : b.range();
    };
    const gpu::Buffer::Range read_none = e.read_placeholder.range();
    shader::SkinPush push{};
    push.vertex_count = static_cast<std::uint32_t>(mesh.vertices);
    push.first_record = static_cast<std::uint32_t>(job.first_instance);
    push.targets = static_cast<std::uint32_t>(k);
    // x: vertices, at most 65535 workgroups a dispatch; y: instances, at most 65535 a dispatch.
    const std::size_t vertices_per_dispatch = std::size_t(QUATVK_MAX_GROUPS) * QUATVK_SKIN_LOCAL_SIZE;
    for (std::size_t v0 = 0; v0 < mesh.vertices; v0 += vertices_per_dispatch)
        for (std::size_t i0 = 0; i0 < n; i0 += QUATVK_MAX_GROUPS) {
            push.vertex_base = static_cast<std::uint32_t>(v0);
            push.instance_base = static_cast<std::uint32_t>(i0);
            const std::size_t vn = std::min(vertices_per_dispatch, mesh.vertices - v0);
            const std::size_t in = std::min<std::size_t>(QUATVK_MAX_GROUPS, n - i0);
            gpu::Bindings bindings;
            bindings.set(QUATVK_SKIN_BINDING_BASE, read(mesh.base))
                .set(QUATVK_SKIN_BINDING_INFLUENCES, read(mesh.influences))
                .set(QUATVK_SKIN_BINDING_DELTAS, read(mesh.deltas))
                .set(QUATVK_SKIN_BINDING_WEIGHTS, weights ? weights->range() : read_none)
                .set(QUATVK_SKIN_BINDING_WEIGHT_OFFSETS, offsets ? offsets->range() : read_none)
                .set(QUATVK_SKIN_BINDING_RECORDS, skin ? skin->records.range() : read_none)
                .set(QUATVK_SKIN_BINDING_MATRICES, read(matrices))
                .set(QUATVK_SKIN_BINDING_OUT, out_range)
                .set(QUATVK_SKIN_BINDING_COUNTERS, counter->range(0, 16));
            f.cmd->dispatch(pipeline, bindings, &push, sizeof push, gpu::group_count(vn, QUATVK_SKIN_LOCAL_SIZE),
                            static_cast<std::uint32_t>(in));
        }
    f.end_job();
    return {};
}

}  // namespace quatvk::anim
