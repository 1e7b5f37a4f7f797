// The CPU reference of the skin job (quatvk/mesh.hpp skin_cpu), on the CPU library in float:
// morph, then linear blend or dual-quaternion skinning (Kavan, Collins, Žára, O'Sullivan 2007).
// Written independently of shaders/anim_skin_mesh.comp, which the tests compare against it.
#include <quatvk/mesh.hpp>

#include <glm/glm.hpp>

#include <cmath>
#include <string>

namespace quatvk::anim {

namespace {

glm::vec3 normalized_or_zero(const glm::vec3& v) {
    const float length = glm::length(v);
    return length > 0 ? v / length : glm::vec3(0);
}

// The 3×3 part of a Mat3x4 as glm's column-major matrix, and its translation.
glm::mat3 linear_part(const Mat3x4& m) {
    glm::mat3 r;
    for (int row = 0; row < 3; ++row)
        for (int c = 0; c < 3; ++c) r[c][row] = m.rows[row][c];
    return r;
}
glm::vec3 translation_part(const Mat3x4& m) { return {m.rows[0][3], m.rows[1][3], m.rows[2][3]}; }

// R·Rᵀ − I within kRigidTolerance per element, and det R > 0 (no mirror).
bool is_rigid(const glm::mat3& r) {
    const glm::mat3 e = r * glm::transpose(r) - glm::mat3(1.0f);
    for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row)
            if (!(std::abs(e[c][row]) <= kRigidTolerance)) return false;
    return glm::determinant(r) > 0;
}

// A unit dual quaternion q + ε·d of a rigid transform [R | t]: d = ½ (0, t) ⊗ q.
struct DualQuat {
    glm::quat real{1, 0, 0, 0}, dual{0, 0, 0, 0};
};
DualQuat dual_quat_from_rigid(const glm::mat3& r, const glm::vec3& t) {
    DualQuat dq;
    dq.real = quat_from_matrix(r);  // unit: quat_from_matrix normalizes
    dq.dual = hamilton(make_quat(t.x, t.y, t.z, 0.0f), dq.real) * 0.5f;
    return dq;
}

struct Influence {
    std::uint32_t joint;
    float weight;
};

// The morphed vertex v: base + Σ_k w_k·Δ_k (normal normalized; tangent xyz normalized, w kept).
struct Morphed {
    glm::vec3 position, normal{0}, tangent{0};
    float handedness = 0;
};
Morphed morph(const Mesh& mesh, std::size_t v, std::span<const float> w) {
    Morphed m{mesh.positions[v]};
    if (!mesh.normals.empty()) m.normal = mesh.normals[v];
    if (!mesh.tangents.empty()) {
        m.tangent = glm::vec3(mesh.tangents[v]);
        m.handedness = mesh.tangents[v].w;
    }
    for (std::size_t k = 0; k < mesh.targets.size(); ++k) {
        const MorphTarget& t = mesh.targets[k];
        if (!t.positions.empty()) m.position += w[k] * t.positions[v];
        if (!t.normals.empty()) m.normal += w[k] * t.normals[v];
        if (!t.tangents.empty()) m.tangent += w[k] * t.tangents[v];
    }
    m.normal = normalized_or_zero(m.normal);
    m.tangent = normalized_or_zero(m.tangent);
    return m;
}

void lbs(const Morphed& m, std::span<const Influence> influences, std::span<const Mat3x4> skinning, SkinnedVertex& out) {
    glm::mat3 a(0.0f);
    glm::vec3 t(0.0f);
    for (const Influence& i : influences) {
        a += i.weight * linear_part(skinning[i.joint]);
        t += i.weight * translation_part(skinning[i.joint]);
    }
    // The cofactor matrix det(A)·A⁻ᵀ (no inverse: defined for a singular A too) for the normal.
    const glm::vec3 r0(a[0][0], a[1][0], a[2][0]), r1(a[0][1], a[1][1], a[2][1]), r2(a[0][2], a[1][2], a[2][2]);
    const glm::vec3 n(glm::dot(glm::cross(r1, r2), m.normal), glm::dot(glm::cross(r2, r0), m.normal),
                      glm::dot(glm::cross(r0, r1), m.normal));
    out.position = glm::vec4(a * m.position + t, 1);
    out.normal = glm::vec4(normalized_or_zero(n), 0);
    out.tangent = glm::vec4(normalized_or_zero(a * m.tangent), m.handedness);
}

// Returns false (nothing written) where an influence is not rigid: the caller falls back to LBS.
bool dqs(const Morphed& m, std::span<const Influence> influences, std::span<const Mat3x4> skinning, SkinnedVertex& out) {
    DualQuat dq[8];
    std::size_t pivot = 0;
    for (std::size_t i = 0; i < influences.size(); ++i) {
        const glm::mat3 r = linear_part(skinning[influences[i].joint]);
        if (!is_rigid(r)) return false;
        dq[i] = dual_quat_from_rigid(r, translation_part(skinning[influences[i].joint]));
        if (influences[i].weight > influences[pivot].weight) pivot = i;  // ties: the lowest index
    }
    DualQuat sum;
    sum.real = glm::quat(0, 0, 0, 0);
    for (std::size_t i = 0; i < influences.size(); ++i) {
        const float s = dot(dq[i].real, dq[pivot].real) < 0 ? -influences[i].weight : influences[i].weight;
        sum.real += dq[i].real * s;
        sum.dual += dq[i].dual * s;
    }
    const float length = norm(sum.real);  // ≥ the pivot's weight: the signs are aligned to it
    const glm::quat c0 = sum.real / length, ce = sum.dual / length;
    const glm::quat t = hamilton(ce, conjugate(c0));  // translation: 2·vec(cε ⊗ c̄0)
    out.position = glm::vec4(rotate(c0, m.position) + 2.0f * glm::vec3(t.x, t.y, t.z), 1);
    out.normal = glm::vec4(rotate(c0, m.normal), 0);
    out.tangent = glm::vec4(rotate(c0, m.tangent), m.handedness);
    return true;
}

}  // namespace

SkinStats skin_cpu(const Mesh& mesh, std::span<const Mat3x4> skinning, std::span<const float> morph_weights,
                   SkinningMethod method, std::span<SkinnedVertex> out) {
    const std::size_t n = mesh.vertex_count();
    const std::string where = "skin_cpu: mesh '" + mesh.name + "': ";
    if (out.size() != n)
        throw InvalidInput(where + std::to_string(out.size()) + " output vertices for " + std::to_string(n));
    if (!morph_weights.empty() && morph_weights.size() != mesh.targets.size())
        throw InvalidInput(where + std::to_string(morph_weights.size()) + " morph weights for " +
                           std::to_string(mesh.targets.size()) + " targets");
    for (std::size_t k = 0; k < morph_weights.size(); ++k)
        if (!std::isfinite(morph_weights[k])) throw InvalidInput(where + "morph weight " + std::to_string(k) + " is not finite");
    const std::span<const float> w = morph_weights.empty() ? std::span<const float>(mesh.default_weights) : morph_weights;
    if (w.size() != mesh.targets.size())
        throw InvalidInput(where + std::to_string(w.size()) + " default weights for " + std::to_string(mesh.targets.size()) +
                           " targets");
    auto sized = [&](std::size_t size, bool optional, const char* what) {
        if (size != n && !(optional && size == 0))
            throw InvalidInput(where + what + " has " + std::to_string(size) + " elements for " + std::to_string(n) +
                               " vertices");
    };
    sized(mesh.normals.size(), true, "NORMAL");
    sized(mesh.tangents.size(), true, "TANGENT");
    for (const MorphTarget& t : mesh.targets) {
        sized(t.positions.size(), true, "a target's POSITION");
        sized(t.normals.size(), true, "a target's NORMAL");
        sized(t.tangents.size(), true, "a target's TANGENT");
    }
    const std::size_t influence_count = mesh.influences();
    if (mesh.skinned) {
        sized(mesh.joints.size(), false, "JOINTS_0");
        sized(mesh.weights.size(), false, "WEIGHTS_0");
        if (influence_count == 8) {
            sized(mesh.joints1.size(), false, "JOINTS_1");
            sized(mesh.weights1.size(), false, "WEIGHTS_1");
        }
    }

    SkinStats stats;
    stats.vertices = n;
    for (std::size_t v = 0; v < n; ++v) {
        const Morphed m = morph(mesh, v, w);
        if (!mesh.skinned) {
            out[v] = {glm::vec4(m.position, 1), glm::vec4(m.normal, 0), glm::vec4(m.tangent, m.handedness)};
            continue;
        }
        // The influences with a nonzero weight (a zero-weight joint is not read).
        Influence influences[8];
        std::size_t count = 0;
        for (std::size_t i = 0; i < influence_count; ++i) {
            const std::uint32_t joint = i < 4 ? mesh.joints[v][int(i)] : mesh.joints1[v][int(i - 4)];
            const float weight = i < 4 ? mesh.weights[v][int(i)] : mesh.weights1[v][int(i - 4)];
            if (weight == 0) continue;
            if (joint >= skinning.size())
                throw InvalidInput(where + "vertex " + std::to_string(v) + " names joint " + std::to_string(joint) + " (" +
                                   std::to_string(skinning.size()) + " skinning matrices)");
            influences[count++] = {joint, weight};
        }
        const std::span<const Influence> used(influences, count);
        if (method == SkinningMethod::dqs && count > 0) {
            if (dqs(m, used, skinning, out[v])) continue;
            ++stats.rigid_fallbacks;
        }
        lbs(m, used, skinning, out[v]);
    }
    return stats;
}

}  // namespace quatvk::anim
