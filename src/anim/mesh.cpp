// anim::Mesh (quatvk/mesh.hpp): the skinning method's names and the mesh's validation.
#include <quatvk/mesh.hpp>

#include <cmath>
#include <string>

namespace quatvk::anim {

std::string_view skinning_method_name(SkinningMethod m) {
    switch (m) {
        case SkinningMethod::lbs: return "lbs";
        case SkinningMethod::dqs: return "dqs";
    }
    return "?";
}

SkinningMethod parse_skinning_method(std::string_view name) {
    for (SkinningMethod m : {SkinningMethod::lbs, SkinningMethod::dqs})
        if (name == skinning_method_name(m)) return m;
    throw InvalidInput("unknown skinning method '" + std::string(name) + "' (known: lbs, dqs)");
}

namespace {

template <int N> bool finite(const glm::vec<N, float>& v) {
    for (int i = 0; i < N; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

}  // namespace

void Mesh::validate(std::size_t joint_count) const {
    const std::string where = "mesh '" + name + "'" + (primitive >= 0 ? " primitive " + std::to_string(primitive) : "");
    auto fail = [&](const std::string& why) { throw InvalidInput(where + ": " + why); };
    const std::size_t n = vertex_count();
    auto count = [&](const char* attribute, std::size_t size, bool optional) {
        if (size != n && !(optional && size == 0))
            fail(std::string(attribute) + " has " + std::to_string(size) + " elements for " + std::to_string(n) +
                 " vertices");
    };
    count("NORMAL", normals.size(), true);
    count("TANGENT", tangents.size(), true);
    count("TEXCOORD_0", texcoords.size(), true);
    for (std::size_t v = 0; v < n; ++v) {
        if (!finite(positions[v])) fail("POSITION of vertex " + std::to_string(v) + " is not finite");
        if (!normals.empty() && !finite(normals[v])) fail("NORMAL of vertex " + std::to_string(v) + " is not finite");
        if (!tangents.empty() && !finite(tangents[v])) fail("TANGENT of vertex " + std::to_string(v) + " is not finite");
    }
    if (skinned) {
        count("JOINTS_0", joints.size(), false);
        count("WEIGHTS_0", weights.size(), false);
        if (joints1.empty() != weights1.empty())
            fail(joints1.empty() ? "WEIGHTS_1 without JOINTS_1" : "JOINTS_1 without WEIGHTS_1");
        count("JOINTS_1", joints1.size(), true);
        count("WEIGHTS_1", weights1.size(), true);
        const bool eight = !joints1.empty();
        for (std::size_t v = 0; v < n; ++v) {
            float sum = 0;
            for (int set = 0; set < (eight ? 2 : 1); ++set) {
                const glm::uvec4& j = set ? joints1[v] : joints[v];
                const glm::vec4& w = set ? weights1[v] : weights[v];
                for (int k = 0; k < 4; ++k) {
                    const std::string attr = set ? "_1" : "_0";
                    if (j[k] >= joint_count)
                        fail("JOINTS" + attr + " of vertex " + std::to_string(v) + " names joint " +
                             std::to_string(j[k]) + " (the skeleton has " + std::to_string(joint_count) + ")");
                    if (!std::isfinite(w[k]) || w[k] < 0)
                        fail("WEIGHTS" + attr + " of vertex " + std::to_string(v) + " has weight " + std::to_string(w[k]) +
                             " (weights are finite and >= 0)");
                    sum += w[k];
                }
            }
            if (!(sum > 0)) fail(std::string(eight ? "WEIGHTS_0 and WEIGHTS_1" : "WEIGHTS_0") + " of vertex " +
                                 std::to_string(v) + " sums to 0");
        }
    }
    if (targets.size() != default_weights.size())
        fail(std::to_string(targets.size()) + " morph targets but " + std::to_string(default_weights.size()) +
             " default weights");
    for (std::size_t k = 0; k < default_weights.size(); ++k)
        if (!std::isfinite(default_weights[k])) fail("default weight " + std::to_string(k) + " is not finite");
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const MorphTarget& t = targets[k];
        const std::string target = "morph target " + std::to_string(k) + " ";
        const struct {
            const char* attribute;
            const std::vector<glm::vec3>& deltas;
        } attributes[] = {{"POSITION", t.positions}, {"NORMAL", t.normals}, {"TANGENT", t.tangents}};
        for (const auto& a : attributes) {
            count((target + a.attribute).c_str(), a.deltas.size(), true);
            for (std::size_t v = 0; v < a.deltas.size(); ++v)
                if (!finite(a.deltas[v]))
                    fail(target + a.attribute + " delta of vertex " + std::to_string(v) + " is not finite");
        }
    }
    if (indices.size() % 3 != 0) fail(std::to_string(indices.size()) + " indices (not a multiple of 3)");
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= n)
            fail("index " + std::to_string(i) + " is " + std::to_string(indices[i]) + " (" + std::to_string(n) +
                 " vertices)");
}

}  // namespace quatvk::anim
