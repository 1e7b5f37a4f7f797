// quatvk meshes for the skin cache: a skinned and/or morphed triangle primitive (from glTF or
// generated), the vertex the skin job writes, and the CPU reference of skinning.
//
//   vertex = morph then skin:  p' = base + Σ_k w_k·Δp_k  (normals, tangents likewise)
//     LBS: A = Σ_i a_i·M_i; p = A·p'; n by the cofactor (inverse transpose) of A's 3×3, t by the
//          3×3 itself (a direction in the surface: n·t = 0 stays true under scale and shear),
//          both normalized
//     DQS: each M_i a unit dual quaternion, signs aligned to the largest influence (ties: the
//          lowest index), their a_i-weighted sum divided by the norm of its real part; p rotated
//          and translated, n and t rotated. A vertex with an influence whose 3×3 is not a
//          rotation within kRigidTolerance (scale, shear, mirror) is skinned by LBS and counted.
// M_i are skinning matrices (model · inverse bind: PoseJob's `skinning`), a_i the vertex's
// influence weights (WEIGHTS_0/1), w_k the morph weights (sampled, or the caller's). Influence
// weights are used as given, not renormalized: under LBS weights summing to s scale the vertex
// by s (DQS divides by the real part's norm, so there they act as normalized); an influence of
// weight 0 is skipped (its joint's matrix is not read). Morphed normals and tangents are
// normalized before skinning; a zero vector stays zero. The GPU job: anim_jobs.hpp SkinMeshJob.
#pragma once

#include <quatvk/rotation.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quatvk::anim {

enum class SkinningMethod { lbs, dqs };
std::string_view skinning_method_name(SkinningMethod m);  // "lbs", "dqs"
SkinningMethod parse_skinning_method(std::string_view name);  // throws InvalidInput

// An influence matrix counts as rigid when every element of R·Rᵀ − I is within this.
inline constexpr float kRigidTolerance = 1e-4f;

// Deltas added to the base attributes; each empty (the target does not move it) or one per vertex.
struct MorphTarget {
    std::vector<glm::vec3> positions, normals, tangents;
};

struct Mesh {
    std::string name;
    int mesh = -1, primitive = -1;  // glTF mesh and primitive index (−1: generated)
    int node_joint = -1;            // joint of the node that instances it: its morph weights' slot
    bool skinned = false;           // joints and weights are set (JOINTS_0/WEIGHTS_0 on a skinned node)
    bool file_normals = false;      // normals come from the file (else from the base triangles)
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec4> tangents;  // empty, or one per vertex (w: handedness)
    std::vector<glm::vec2> texcoords;
    // Influences 0–3 and, where the file has JOINTS_1/WEIGHTS_1, 4–7: our joint indices.
    std::vector<glm::uvec4> joints, joints1;
    std::vector<glm::vec4> weights, weights1;
    std::vector<MorphTarget> targets;
    std::vector<float> default_weights;  // one per target: node.weights, else mesh.weights, else 0
    std::vector<std::uint32_t> indices;  // three per triangle

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t influences() const { return !skinned ? 0 : joints1.empty() ? 4 : 8; }
    // Throws InvalidInput naming the attribute and vertex: counts that differ, a joint ≥
    // joint_count, influence weights that are negative, NaN or sum to 0, non-finite deltas,
    // targets of another size than default_weights, an index out of range.
    void validate(std::size_t joint_count) const;
};

// One vertex as the skin cache writes it, what a renderer draws (48 bytes, std430 and vertex
// input alike): position (w = 1), normal (w = 0), tangent (w = handedness; 0 without tangents).
struct SkinnedVertex {
    glm::vec4 position{0, 0, 0, 1};
    glm::vec4 normal{0};
    glm::vec4 tangent{0};
};
static_assert(sizeof(SkinnedVertex) == 48);

struct SkinStats {
    std::size_t vertices = 0;
    std::size_t rigid_fallbacks = 0;  // DQS: vertices with a non-rigid influence, skinned by LBS
};

// The CPU reference of the skin job, on the CPU library (float). `skinning`: the instance's
// skinning matrices indexed by joint (unused for an unskinned mesh: it is only morphed);
// `morph_weights`: empty (the mesh's default weights) or one per target. Writes one vertex per
// mesh vertex into `out`. Throws InvalidInput for sizes that do not match or a joint past
// `skinning`.
SkinStats skin_cpu(const Mesh& mesh, std::span<const Mat3x4> skinning, std::span<const float> morph_weights,
                   SkinningMethod method, std::span<SkinnedVertex> out);

}  // namespace quatvk::anim
