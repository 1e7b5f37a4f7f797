// aiScene → gltf::Asset: the skeleton (pivot helpers collapsed), skins, meshes, clips and the FBX
// root transform. The contract is in include/quatvk/assimp.hpp; each quirk's outcome is listed in
// docs/animation.md. Nothing in the scene is trusted: a test or the fuzz harness builds scenes too.
#include "import/assimp/convert.hpp"

#include "import/geometry.hpp"

#include <quatvk/rotation.hpp>

#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace quatvk::assimp::detail {
namespace {

// Influences a vertex keeps: the skin job reads 8 (two sets of four).
constexpr std::size_t kMaxInfluences = 8;
// Beyond these a scene is refused rather than converted: what a real file reaches is far below.
constexpr std::size_t kMaxJoints = std::size_t(1) << 20;
constexpr std::size_t kMaxVertices = std::size_t(1) << 24;  // as the glTF importer

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InvalidInput(path + ": " + what); }

std::string text(const aiString& s) {
    const std::size_t n = std::min<std::size_t>(s.length, MAXLEN - 1);
    return std::string(s.data, strnlen(s.data, n));
}

std::string quoted(const std::string& name) { return "'" + name + "'"; }

glm::dmat4 to_dmat4(const aiMatrix4x4& m) {  // aiMatrix4x4 is row-major (a1..a4 the first row)
    const double r[4][4] = {{m.a1, m.a2, m.a3, m.a4}, {m.b1, m.b2, m.b3, m.b4}, {m.c1, m.c2, m.c3, m.c4}, {m.d1, m.d2, m.d3, m.d4}};
    glm::dmat4 out;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) out[c][row] = r[row][c];
    return out;
}

bool finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

glm::dmat4 trs_matrix(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s) {
    glm::dmat4 m(glm::mat3_cast(r));
    for (int c = 0; c < 3; ++c) m[c] *= s[c];
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

// One joint of the Asset: a node, or a chain of FBX pivot helpers ending in the node they serve
// (outermost first), whose product is the joint's local transform.
struct Joint {
    std::vector<const aiNode*> chain;
    int parent = -1;
    std::string name() const { return text(chain.back()->mName); }
};

struct Walk {
    std::vector<Joint> joints;
    std::vector<int> joint_of_node;        // DFS node index → joint (helpers: their joint's)
    std::vector<const aiNode*> nodes;      // DFS node index → node
    std::vector<std::string> kept_helpers;  // helpers that could not be collapsed (kept as joints)
};

std::string pivot_owner(const std::string& name) {
    const std::size_t at = name.find(kPivotMarker);
    return at == std::string::npos ? std::string() : name.substr(0, at);
}

// Depth-first from the root node, children in file order. A node reached twice (a cycle, or a
// node shared by two parents: only a built scene can have these) is refused.
Walk walk_nodes(const aiScene& scene, const std::string& path) {
    Walk w;
    if (!scene.mRootNode) fail(path, "the scene has no root node");
    struct Item {
        const aiNode* node;
        int parent;
        std::vector<const aiNode*> helpers;  // pending pivot helpers above `node`
    };
    std::vector<Item> stack{{scene.mRootNode, -1, {}}};
    std::unordered_set<const aiNode*> seen;
    auto add_joint = [&](std::vector<const aiNode*> chain, int parent) {
        if (w.joints.size() >= kMaxJoints) fail(path, "the scene has over " + std::to_string(kMaxJoints) + " nodes");
        w.joints.push_back({std::move(chain), parent});
        return int(w.joints.size() - 1);
    };
    while (!stack.empty()) {
        Item it = std::move(stack.back());
        stack.pop_back();
        const aiNode* n = it.node;
        if (!seen.insert(n).second) fail(path, "node " + quoted(text(n->mName)) + " is reached twice in the node hierarchy (a cycle or two parents)");
        if (n->mNumChildren && !n->mChildren) fail(path, "node " + quoted(text(n->mName)) + " lists " + std::to_string(n->mNumChildren) + " children but holds none");
        for (unsigned c = 0; c < n->mNumChildren; ++c)
            if (!n->mChildren[c]) fail(path, "node " + quoted(text(n->mName)) + " child " + std::to_string(c) + " is missing");
        w.nodes.push_back(n);
        const std::string name = text(n->mName);
        const std::string owner = pivot_owner(name);
        const std::string pending_owner = it.helpers.empty() ? std::string() : pivot_owner(text(it.helpers.front()->mName));
        int joint;
        if (!owner.empty() && n->mNumChildren == 1 && (it.helpers.empty() || owner == pending_owner)) {
            // A helper on the way to its joint: the joint is made when the chain reaches it.
            it.helpers.push_back(n);
            w.joint_of_node.push_back(-1);
            stack.push_back({n->mChildren[0], it.parent, std::move(it.helpers)});
            continue;
        }
        int parent = it.parent;
        if (!it.helpers.empty() && (owner.empty() && name == pending_owner)) {
            it.helpers.push_back(n);
            joint = add_joint(std::move(it.helpers), parent);
        } else {
            // Helpers that do not end in their joint stay joints of their own, in their order.
            for (const aiNode* h : it.helpers) {
                parent = add_joint({h}, parent);
                w.kept_helpers.push_back(text(h->mName));
            }
            if (!owner.empty()) w.kept_helpers.push_back(name);
            joint = add_joint({n}, parent);
        }
        w.joint_of_node.push_back(joint);
        for (unsigned c = n->mNumChildren; c-- > 0;) stack.push_back({n->mChildren[c], joint, {}});
    }
    // Helpers collapsed into a joint take that joint's index.
    std::unordered_map<const aiNode*, int> joint_of;
    for (std::size_t j = 0; j < w.joints.size(); ++j)
        for (const aiNode* n : w.joints[j].chain) joint_of[n] = int(j);
    for (std::size_t i = 0; i < w.nodes.size(); ++i) w.joint_of_node[i] = joint_of.at(w.nodes[i]);
    return w;
}

// Name → (joint, place in its chain). Assimp binds channels and bones by name, to the first node
// of that name depth-first; the same here, with a note when a name is not unique.
struct NameMap {
    std::unordered_map<std::string, std::pair<int, int>> at;
    std::set<std::string> duplicates;
};

NameMap map_names(const Walk& w) {
    NameMap m;
    for (std::size_t j = 0; j < w.joints.size(); ++j)
        for (std::size_t k = 0; k < w.joints[j].chain.size(); ++k) {
            const std::string name = text(w.joints[j].chain[k]->mName);
            if (!m.at.emplace(name, std::pair<int, int>(int(j), int(k))).second) m.duplicates.insert(name);
        }
    return m;
}

anim::Transform decompose_named(const std::string& path, const std::string& who, const glm::dmat4& m) {
    if (!finite(m)) fail(path, who + " is not finite (NaN or infinite)");
    import::Decomposed d = import::decompose_affine(m);
    if (!d.problem.empty()) fail(path, who + " " + d.problem);
    return d.transform;
}

glm::dmat4 chain_matrix(const Joint& j) {
    glm::dmat4 m(1.0);
    for (const aiNode* n : j.chain) m = m * to_dmat4(n->mTransformation);
    return m;
}

// --- Animation ------------------------------------------------------------------------------

struct Channel {
    const aiNodeAnim* anim;
    std::string who;  // "animation 'A' channel 'N'"
};

double key_seconds(const std::string& path, const std::string& who, double ticks, double tps) {
    const double t = ticks / tps;
    if (!std::isfinite(t) || std::abs(t) > 1e30) fail(path, who + " is not a finite time (" + std::to_string(ticks) + " ticks)");
    return t;
}

// The keys of one kind as seconds and values, checked: finite, strictly increasing times.
template <class Key, class Value>
void read_keys(const std::string& path, const std::string& who, const Key* keys, unsigned count, double tps,
               std::vector<double>& times, std::vector<Value>& values, Value (*value)(const Key&)) {
    if (count && !keys) fail(path, who + " lists " + std::to_string(count) + " keys but holds none");
    times.reserve(count);
    values.reserve(count);
    for (unsigned k = 0; k < count; ++k) {
        const std::string kw = who + " key " + std::to_string(k);
        const double t = key_seconds(path, kw, keys[k].mTime, tps);
        if (k && !(t > times.back()))
            fail(path, kw + ": time " + std::to_string(t) + " s is not after key " + std::to_string(k - 1) + "'s (" +
                           std::to_string(times.back()) + " s)");
        times.push_back(t);
        values.push_back(value(keys[k]));
    }
}

glm::dvec3 vector_value(const aiVectorKey& k) { return glm::dvec3(k.mValue.x, k.mValue.y, k.mValue.z); }
glm::dquat quat_value(const aiQuatKey& k) { return glm::dquat(k.mValue.w, k.mValue.x, k.mValue.y, k.mValue.z); }

// One channel's keys, in seconds.
struct Keys {
    std::vector<double> position_times, rotation_times, scale_times;
    std::vector<glm::dvec3> positions, scales;
    std::vector<glm::dquat> rotations;
};

Keys read_channel(const std::string& path, const Channel& ch, double tps) {
    const aiNodeAnim& a = *ch.anim;
    Keys k;
    read_keys(path, ch.who + " position", a.mPositionKeys, a.mNumPositionKeys, tps, k.position_times, k.positions, &vector_value);
    read_keys(path, ch.who + " rotation", a.mRotationKeys, a.mNumRotationKeys, tps, k.rotation_times, k.rotations, &quat_value);
    read_keys(path, ch.who + " scaling", a.mScalingKeys, a.mNumScalingKeys, tps, k.scale_times, k.scales, &vector_value);
    for (std::size_t i = 0; i < k.positions.size(); ++i)
        if (!std::isfinite(k.positions[i].x + k.positions[i].y + k.positions[i].z))
            fail(path, ch.who + " position key " + std::to_string(i) + " is not finite (NaN or infinite)");
    for (std::size_t i = 0; i < k.scales.size(); ++i)
        if (!std::isfinite(k.scales[i].x + k.scales[i].y + k.scales[i].z))
            fail(path, ch.who + " scaling key " + std::to_string(i) + " is not finite (NaN or infinite)");
    for (std::size_t i = 0; i < k.rotations.size(); ++i) {
        const glm::dquat& q = k.rotations[i];
        if (!is_finite(q)) fail(path, ch.who + " rotation key " + std::to_string(i) + " is not finite (NaN or infinite)");
        if (!(glm::dot(q, q) > 1e-12)) fail(path, ch.who + " rotation key " + std::to_string(i) + " has zero length");
    }
    return k;
}

// Assimp's own evaluation of a channel: held before the first and after the last key, lerp /
// slerp between keys.
template <class V, class Mix>
V evaluate(const std::vector<double>& times, const std::vector<V>& values, double t, Mix mix) {
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const std::size_t i = std::size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    const double u = (t - times[i - 1]) / (times[i] - times[i - 1]);
    return mix(values[i - 1], values[i], u);
}

glm::dvec3 lerp3(const glm::dvec3& a, const glm::dvec3& b, double u) { return a + (b - a) * u; }
glm::dquat slerp_q(const glm::dquat& a, const glm::dquat& b, double u) { return quatvk::slerp(a, b, u); }

void push_vec3(std::vector<float>& out, const glm::dvec3& v) {
    for (int c = 0; c < 3; ++c) out.push_back(float(v[c]));
}
void push_quat(std::vector<float>& out, glm::dquat q) {
    q = glm::normalize(q);
    out.insert(out.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
}

anim::Track make_track(int joint, anim::TrackPath path, const std::vector<double>& times, int source) {
    anim::Track t;
    t.joint = joint;
    t.path = path;
    t.interpolation = anim::Interpolation::linear;
    for (double s : times) t.times.push_back(float(s));
    t.source_channel = source;
    return t;
}

// A joint of one node: its channel's keys become tracks as they are.
void direct_tracks(int joint, const Keys& k, int source, std::vector<anim::Track>& out) {
    if (!k.position_times.empty()) {
        out.push_back(make_track(joint, anim::TrackPath::translation, k.position_times, source));
        for (const glm::dvec3& v : k.positions) push_vec3(out.back().values, v);
    }
    if (!k.rotation_times.empty()) {
        out.push_back(make_track(joint, anim::TrackPath::rotation, k.rotation_times, source));
        for (const glm::dquat& q : k.rotations) push_quat(out.back().values, q);
    }
    if (!k.scale_times.empty()) {
        out.push_back(make_track(joint, anim::TrackPath::scale, k.scale_times, source));
        for (const glm::dvec3& v : k.scales) push_vec3(out.back().values, v);
    }
}

// A collapsed pivot chain with channels: the product of its nodes, each evaluated as assimp does,
// at every key time of any of them, decomposed into T, R and S keys. Exact at those times; between
// them it interpolates the product, where assimp interpolates each part (the same wherever only
// one part moves between two keys and the parts after it do not translate).
void resampled_tracks(const std::string& path, int joint, const Joint& j, const std::vector<const Keys*>& keys,
                      int source, std::vector<anim::Track>& out) {
    std::vector<double> times;
    for (const Keys* k : keys) {
        if (!k) continue;
        times.insert(times.end(), k->position_times.begin(), k->position_times.end());
        times.insert(times.end(), k->rotation_times.begin(), k->rotation_times.end());
        times.insert(times.end(), k->scale_times.begin(), k->scale_times.end());
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return float(a) == float(b); }), times.end());
    if (times.empty()) return;
    std::vector<anim::Transform> rest(j.chain.size());
    for (std::size_t n = 0; n < j.chain.size(); ++n)
        if (keys[n])
            rest[n] = decompose_named(path, "node " + quoted(text(j.chain[n]->mName)) + " transform", to_dmat4(j.chain[n]->mTransformation));
    anim::Track tt = make_track(joint, anim::TrackPath::translation, times, source);
    anim::Track rt = make_track(joint, anim::TrackPath::rotation, times, source);
    anim::Track st = make_track(joint, anim::TrackPath::scale, times, source);
    for (double t : times) {
        glm::dmat4 m(1.0);
        for (std::size_t n = 0; n < j.chain.size(); ++n) {
            const Keys* k = keys[n];
            if (!k) {
                m = m * to_dmat4(j.chain[n]->mTransformation);
                continue;
            }
            const anim::Transform& r = rest[n];
            const glm::dvec3 tr = k->positions.empty() ? glm::dvec3(r.translation) : evaluate(k->position_times, k->positions, t, lerp3);
            const glm::dquat q = k->rotations.empty() ? glm::dquat(r.rotation) : evaluate(k->rotation_times, k->rotations, t, slerp_q);
            const glm::dvec3 s = k->scales.empty() ? glm::dvec3(r.scale) : evaluate(k->scale_times, k->scales, t, lerp3);
            m = m * trs_matrix(tr, glm::normalize(q), s);
        }
        const anim::Transform d = decompose_named(path, "joint " + quoted(j.name()) + " (its pivot chain) at " + std::to_string(t) + " s", m);
        push_vec3(tt.values, glm::dvec3(d.translation));
        push_quat(rt.values, glm::dquat(d.rotation));
        push_vec3(st.values, glm::dvec3(d.scale));
    }
    out.push_back(std::move(tt));
    out.push_back(std::move(rt));
    out.push_back(std::move(st));
}

std::string behaviour_name(int b) {
    switch (b) {
        case aiAnimBehaviour_DEFAULT: return "DEFAULT";
        case aiAnimBehaviour_CONSTANT: return "CONSTANT";
        case aiAnimBehaviour_LINEAR: return "LINEAR";
        case aiAnimBehaviour_REPEAT: return "REPEAT";
    }
    return std::to_string(b);
}

void check_behaviour(const std::string& path, const std::string& who, const char* which, int b) {
    if (b == aiAnimBehaviour_DEFAULT || b == aiAnimBehaviour_CONSTANT) return;
    fail(path, who + ": " + which + "-state " + behaviour_name(b) +
                   " is not supported (quatvk holds the first and last keys: DEFAULT and CONSTANT only)");
}

// Morph weights of one mesh's node: K weights a key, each key listing some targets' weights
// (the others 0).
void morph_track(const std::string& path, const std::string& who, const aiMeshMorphAnim& m, int joint, std::size_t targets,
                 double tps, int source, std::vector<anim::WeightTrack>& out) {
    if (m.mNumKeys && !m.mKeys) fail(path, who + " lists " + std::to_string(m.mNumKeys) + " keys but holds none");
    anim::WeightTrack w;
    w.joint = joint;
    w.targets = std::uint32_t(targets);
    w.interpolation = anim::Interpolation::linear;
    w.source_channel = source;
    for (unsigned k = 0; k < m.mNumKeys; ++k) {
        const aiMeshMorphKey& key = m.mKeys[k];
        const std::string kw = who + " key " + std::to_string(k);
        const double t = key_seconds(path, kw, key.mTime, tps);
        if (k && !(float(t) > w.times.back())) fail(path, kw + ": time " + std::to_string(t) + " s is not after the key before");
        w.times.push_back(float(t));
        const std::size_t base = w.values.size();
        w.values.resize(base + targets, 0.0f);
        if (key.mNumValuesAndWeights && (!key.mValues || !key.mWeights)) fail(path, kw + " lists weights but holds none");
        for (unsigned v = 0; v < key.mNumValuesAndWeights; ++v) {
            if (key.mValues[v] >= targets)
                fail(path, kw + " weights target " + std::to_string(key.mValues[v]) + ", but the mesh has " + std::to_string(targets));
            if (!std::isfinite(key.mWeights[v])) fail(path, kw + " weight " + std::to_string(v) + " is not finite");
            w.values[base + key.mValues[v]] = float(key.mWeights[v]);
        }
    }
    if (!w.times.empty()) out.push_back(std::move(w));
}

// --- Meshes ---------------------------------------------------------------------------------

struct Influence {
    std::uint32_t joint;
    float weight;
};

struct MeshTally {
    std::size_t plain = 0, without_triangles = 0, non_triangle_faces = 0, over_eight = 0, unweighted = 0;
};

// Bones → the mesh's joints and weights; inverse bind matrices into `inverse_bind` (first mesh's
// kept where two differ).
void read_bones(const std::string& path, const std::string& who, const aiMesh& mesh, const NameMap& names,
                const Walk& w, std::vector<glm::mat4>& inverse_bind, std::vector<int>& bound_by, int mesh_index,
                std::set<std::string>& conflicts, MeshTally& tally, int node_joint, anim::Mesh& out) {
    const std::size_t count = mesh.mNumVertices;
    if (!mesh.mBones) fail(path, who + " lists " + std::to_string(mesh.mNumBones) + " bones but holds none");
    std::vector<std::vector<Influence>> inf(count);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone* bone = mesh.mBones[b];
        if (!bone) fail(path, who + " bone " + std::to_string(b) + " is missing");
        const std::string bname = text(bone->mName);
        const std::string bw = who + " bone " + quoted(bname);
        const auto found = names.at.find(bname);
        if (found == names.at.end()) fail(path, bw + " names no node of the scene");
        const int joint = found->second.first;
        if (found->second.second != int(w.joints[std::size_t(joint)].chain.size()) - 1)
            fail(path, bw + " is a pivot helper of joint " + quoted(w.joints[std::size_t(joint)].name()) + ", not a joint");
        const glm::dmat4 offset = to_dmat4(bone->mOffsetMatrix);
        if (!finite(offset)) fail(path, bw + " offset matrix is not finite");
        const glm::mat4 ibm(offset);
        int& first = bound_by[std::size_t(joint)];
        if (first == -1) {
            first = mesh_index;
            inverse_bind[std::size_t(joint)] = ibm;
        } else {
            const glm::mat4& old = inverse_bind[std::size_t(joint)];
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (std::abs(old[c][r] - ibm[c][r]) > 1e-6f * std::max(1.0f, std::abs(old[c][r]))) conflicts.insert(bname);
        }
        if (bone->mNumWeights && !bone->mWeights) fail(path, bw + " lists " + std::to_string(bone->mNumWeights) + " weights but holds none");
        for (unsigned k = 0; k < bone->mNumWeights; ++k) {
            const aiVertexWeight& vw = bone->mWeights[k];
            if (vw.mVertexId >= count)
                fail(path, bw + " weight " + std::to_string(k) + " names vertex " + std::to_string(vw.mVertexId) + " (the mesh has " +
                               std::to_string(count) + ")");
            if (!std::isfinite(vw.mWeight) || vw.mWeight < 0)
                fail(path, bw + " weight of vertex " + std::to_string(vw.mVertexId) + " is negative or not finite");
            if (vw.mWeight > 0) inf[vw.mVertexId].push_back({std::uint32_t(joint), vw.mWeight});
        }
    }
    bool eight = false;
    for (auto& v : inf) {
        if (v.empty()) {  // no bone moves it: it follows the mesh's node, rigidly
            v.push_back({std::uint32_t(node_joint), 1.0f});
            ++tally.unweighted;
        }
        if (v.size() > kMaxInfluences) {
            const double sum = std::accumulate(v.begin(), v.end(), 0.0, [](double s, const Influence& i) { return s + i.weight; });
            std::stable_sort(v.begin(), v.end(), [](const Influence& a, const Influence& b) { return a.weight > b.weight; });
            v.resize(kMaxInfluences);
            const double kept = std::accumulate(v.begin(), v.end(), 0.0, [](double s, const Influence& i) { return s + i.weight; });
            for (Influence& i : v) i.weight = float(i.weight * (sum / kept));
            ++tally.over_eight;
        }
        eight = eight || v.size() > 4;
    }
    out.skinned = true;
    out.joints.assign(count, glm::uvec4(0));
    out.weights.assign(count, glm::vec4(0.0f));
    if (eight) {
        out.joints1.assign(count, glm::uvec4(0));
        out.weights1.assign(count, glm::vec4(0.0f));
    }
    for (std::size_t i = 0; i < count; ++i)
        for (std::size_t k = 0; k < inf[i].size(); ++k) {
            (k < 4 ? out.joints[i] : out.joints1[i])[int(k % 4)] = inf[i][k].joint;
            (k < 4 ? out.weights[i] : out.weights1[i])[int(k % 4)] = inf[i][k].weight;
        }
}

std::vector<glm::vec3> read_vec3s(const std::string& path, const std::string& who, const aiVector3D* v, std::size_t count) {
    std::vector<glm::vec3> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (!std::isfinite(v[i].x + v[i].y + v[i].z)) fail(path, who + " of vertex " + std::to_string(i) + " is not finite");
        out.emplace_back(v[i].x, v[i].y, v[i].z);
    }
    return out;
}

// Positions, normals, tangents (with their handedness) and texture coordinates of `count` vertices.
void read_vertices(const std::string& path, const std::string& who, const aiMesh& mesh, std::size_t count, anim::Mesh& out) {
    out.positions = read_vec3s(path, who + " position", mesh.mVertices, count);
    if (mesh.mNormals) {
        out.normals = read_vec3s(path, who + " normal", mesh.mNormals, count);
        out.file_normals = true;
    }
    if (mesh.mTangents && mesh.mBitangents && mesh.mNormals) {
        const auto t = read_vec3s(path, who + " tangent", mesh.mTangents, count);
        const auto b = read_vec3s(path, who + " bitangent", mesh.mBitangents, count);
        for (std::size_t v = 0; v < count; ++v)  // handedness: does n × t point along b?
            out.tangents.emplace_back(t[v], glm::dot(glm::cross(out.normals[v], t[v]), b[v]) < 0 ? -1.0f : 1.0f);
    }
    if (mesh.mTextureCoords[0])  // glTF's v runs down the image, assimp's up
        for (std::size_t v = 0; v < count; ++v)
            out.texcoords.emplace_back(mesh.mTextureCoords[0][v].x, 1.0f - mesh.mTextureCoords[0][v].y);
}

// The triangles' indices, each checked against `count`; points and lines counted and skipped.
void read_faces(const std::string& path, const std::string& who, const aiMesh& mesh, std::size_t count, MeshTally& tally,
                anim::Mesh& out) {
    if (mesh.mNumFaces && !mesh.mFaces) fail(path, who + " lists faces but holds none");
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) {  // points and lines
            ++tally.non_triangle_faces;
            continue;
        }
        if (!face.mIndices) fail(path, who + " face " + std::to_string(f) + " has no indices");
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= count)
                fail(path, who + " face " + std::to_string(f) + " index " + std::to_string(face.mIndices[k]) + " is out of range (" +
                               std::to_string(count) + " vertices)");
            out.indices.push_back(face.mIndices[k]);
        }
    }
}

// The anim meshes as morph targets (deltas from the mesh's attributes) and their default weights.
void read_morph_targets(const std::string& path, const std::string& who, const aiMesh& mesh, std::size_t count, anim::Mesh& out) {
    if (!mesh.mAnimMeshes) fail(path, who + " lists morph targets but holds none");
    for (unsigned k = 0; k < mesh.mNumAnimMeshes; ++k) {
        const aiAnimMesh* am = mesh.mAnimMeshes[k];
        const std::string tw = who + " morph target " + std::to_string(k);
        if (!am) fail(path, tw + " is missing");
        if (am->mNumVertices != count)
            fail(path, tw + " has " + std::to_string(am->mNumVertices) + " vertices, the mesh " + std::to_string(count));
        anim::MorphTarget target;  // assimp keeps whole attributes: the deltas are their differences
        if (am->mVertices) {
            target.positions = read_vec3s(path, tw + " position", am->mVertices, count);
            for (std::size_t v = 0; v < count; ++v) target.positions[v] -= out.positions[v];
        }
        if (am->mNormals && out.file_normals) {
            target.normals = read_vec3s(path, tw + " normal", am->mNormals, count);
            for (std::size_t v = 0; v < count; ++v) target.normals[v] -= out.normals[v];
        }
        if (!std::isfinite(am->mWeight)) fail(path, tw + " weight is not finite");
        out.targets.push_back(std::move(target));
        out.default_weights.push_back(am->mWeight);
    }
}

// --- Root transform -------------------------------------------------------------------------

// FBX's axis and unit metadata as the matrix to glTF's frame (meters, +Y up, +Z front, +X right).
glm::dmat4 fbx_root_transform(const std::string& path, const aiMetadata* meta) {
    glm::dmat4 c(1.0);
    if (!meta) return c;
    double scale = 1.0;
    float unit = 0;
    double unit_d = 0;
    if (meta->Get("UnitScaleFactor", unit)) unit_d = unit;
    else if (!meta->Get("UnitScaleFactor", unit_d)) unit_d = 0;
    if (meta->HasKey("UnitScaleFactor")) {
        if (!std::isfinite(unit_d) || !(unit_d > 0)) fail(path, "metadata UnitScaleFactor " + std::to_string(unit_d) + " is not a positive number");
        scale = unit_d * 0.01;  // FBX units are centimeters times the factor
    }
    std::int32_t axis[3] = {0, 1, 2}, sign[3] = {1, 1, 1};  // right (coord), up, front
    const char* keys[3][2] = {{"CoordAxis", "CoordAxisSign"}, {"UpAxis", "UpAxisSign"}, {"FrontAxis", "FrontAxisSign"}};
    bool any = false, given[3] = {false, false, false};
    for (int i = 0; i < 3; ++i) {
        given[i] = meta->Get(keys[i][0], axis[i]);
        any = given[i] || any;
        meta->Get(keys[i][1], sign[i]);
        if (axis[i] < 0 || axis[i] > 2) fail(path, std::string("metadata ") + keys[i][0] + " " + std::to_string(axis[i]) + " is not 0, 1 or 2");
        if (sign[i] != 1 && sign[i] != -1) fail(path, std::string("metadata ") + keys[i][1] + " " + std::to_string(sign[i]) + " is not 1 or -1");
    }
    // An axis the file leaves out is the one the others leave free (glTF's order where several are).
    for (int i = 0; i < 3; ++i) {
        if (given[i]) continue;
        for (int candidate : {i, 0, 1, 2}) {
            bool taken = false;
            for (int k = 0; k < 3; ++k) taken = taken || (k != i && (given[k] || k < i) && axis[k] == candidate);
            if (!taken) {
                axis[i] = candidate;
                break;
            }
        }
    }
    if (any && (axis[0] == axis[1] || axis[1] == axis[2] || axis[0] == axis[2]))
        fail(path, "metadata CoordAxis, UpAxis and FrontAxis (" + std::to_string(axis[0]) + ", " + std::to_string(axis[1]) + ", " +
                       std::to_string(axis[2]) + ") are not three different axes");
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) c[col][row] = (axis[row] == col ? sign[row] : 0) * scale;
    return c;
}

bool is_identity(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (std::abs(m[c][r] - (c == r ? 1.0 : 0.0)) > 1e-12) return false;
    return true;
}

// C applied above the roots. A rotation with a uniform scale maps each of T, R, S on its own
// (T' = C·T, R' = Rc·R, S' = s·S), so it folds into the roots' rest poses and keys; anything else
// (a mirror) becomes a root joint of its own, "quatvk_root_transform".
void apply_root_transform(const std::string& path, const glm::dmat4& c, gltf::Asset& asset) {
    anim::Skeleton& sk = asset.skeleton;
    const double det = glm::determinant(glm::dmat3(c));
    const double s = std::cbrt(det);
    const glm::dmat3 r = glm::dmat3(c) / s;
    const glm::dmat3 rrt = r * glm::transpose(r);
    bool similarity = det > 0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) similarity = similarity && std::abs(rrt[i][k] - (i == k ? 1.0 : 0.0)) < 1e-9;
    asset.root_transform = glm::mat4(c);
    if (similarity) {
        const glm::dquat rq = glm::normalize(glm::quat_cast(r));
        const auto map_t = [&](const glm::vec3& t) { return glm::vec3(glm::dvec3(c * glm::dvec4(glm::dvec3(t), 1.0))); };
        const auto map_r = [&](const glm::quat& q) { return glm::quat(glm::normalize(rq * glm::dquat(q))); };
        std::vector<bool> root(sk.joint_count());
        for (std::size_t j = 0; j < sk.joint_count(); ++j) root[j] = sk.parents[j] < 0;
        for (std::size_t j = 0; j < sk.joint_count(); ++j) {
            if (!root[j]) continue;
            anim::Transform& t = sk.rest_pose[j];
            t.translation = map_t(t.translation);
            t.rotation = map_r(t.rotation);
            t.scale = glm::vec3(glm::dvec3(t.scale) * s);
        }
        for (anim::Clip& clip : asset.clips)
            for (anim::Track& tr : clip.tracks) {
                if (!root[std::size_t(tr.joint)]) continue;
                for (std::size_t e = 0; e < tr.times.size(); ++e) {
                    float* v = &tr.values[e * (tr.path == anim::TrackPath::rotation ? 4 : 3)];
                    if (tr.path == anim::TrackPath::translation) {
                        const glm::vec3 m = map_t({v[0], v[1], v[2]});
                        v[0] = m.x, v[1] = m.y, v[2] = m.z;
                    } else if (tr.path == anim::TrackPath::rotation) {
                        const glm::quat m = map_r(glm::quat(v[3], v[0], v[1], v[2]));
                        v[0] = m.x, v[1] = m.y, v[2] = m.z, v[3] = m.w;
                    } else {
                        for (int k = 0; k < 3; ++k) v[k] = float(v[k] * s);
                    }
                }
            }
        return;
    }
    // A root joint of its own, first; every joint index moves up by one.
    const anim::Transform t = decompose_named(path, "the root transform of the file's metadata", c);
    sk.parents.insert(sk.parents.begin(), -1);
    for (std::size_t j = 1; j < sk.parents.size(); ++j) sk.parents[j] = sk.parents[j] + 1;  // a root (−1) → 0
    sk.rest_pose.insert(sk.rest_pose.begin(), t);
    if (!sk.joint_names.empty()) sk.joint_names.insert(sk.joint_names.begin(), "quatvk_root_transform");
    if (!sk.inverse_bind.empty()) sk.inverse_bind.insert(sk.inverse_bind.begin(), glm::mat4(1.0f));
    for (auto& m : sk.morph_slots) ++m.joint;
    for (int& j : asset.joint_of_node) ++j;
    asset.node_of_joint.insert(asset.node_of_joint.begin(), -1);
    for (anim::Clip& clip : asset.clips) {
        for (anim::Track& tr : clip.tracks) ++tr.joint;
        for (anim::WeightTrack& wt : clip.weight_tracks) ++wt.joint;
    }
    for (anim::Mesh& m : asset.meshes) {
        ++m.node_joint;
        for (auto& j : m.joints) j += glm::uvec4(1);
        for (auto& j : m.joints1) j += glm::uvec4(1);
    }
    asset.notes.push_back("the root transform (a mirror) is joint 0, 'quatvk_root_transform'");
}

// --- The scene, in convert_scene's order ---------------------------------------------------

// The joints (pivot helpers collapsed) with their rest poses, and the node ↔ joint maps.
void build_skeleton(const std::string& path, const Walk& w, const NameMap& names, gltf::Asset& asset) {
    for (const std::string& d : names.duplicates)
        asset.notes.push_back("several nodes are named " + quoted(d) + ": channels and bones of that name bind to the first (as assimp's)");
    if (!w.kept_helpers.empty())
        asset.notes.push_back(std::to_string(w.kept_helpers.size()) + " FBX pivot helper node(s) not followed by their joint kept as joints, e.g. " +
                              quoted(w.kept_helpers.front()));
    const std::size_t joints = w.joints.size();
    anim::Skeleton& sk = asset.skeleton;
    std::size_t collapsed = 0;
    for (const Joint& j : w.joints) {
        sk.parents.push_back(j.parent);
        sk.joint_names.push_back(j.name());
        sk.rest_pose.push_back(decompose_named(path, "node " + quoted(j.name()) + (j.chain.size() > 1 ? " transform (with its pivot helpers)" : " transform"),
                                               chain_matrix(j)));
        collapsed += j.chain.size() - 1;
    }
    if (collapsed) asset.notes.push_back(std::to_string(collapsed) + " FBX pivot helper node(s) ($AssimpFbx$) collapsed into their joints");
    asset.joint_of_node = w.joint_of_node;
    asset.node_of_joint.assign(joints, -1);
    for (std::size_t i = 0; i < w.nodes.size(); ++i)
        if (w.nodes[i] == w.joints[std::size_t(w.joint_of_node[i])].chain.back()) asset.node_of_joint[std::size_t(w.joint_of_node[i])] = int(i);
}

// What reading the meshes gathers for the skins, and for the animations' morph channels.
struct MeshPass {
    std::vector<glm::mat4> inverse_bind;
    std::vector<int> bound_by;
    std::set<std::string> conflicts;
    std::set<unsigned> skinned_meshes;
    MeshTally tally;
    std::map<int, std::size_t> targets_of_joint;  // a node's morph slot: K
    std::map<int, std::vector<float>> defaults_of_joint;
    std::map<unsigned, int> joint_of_mesh;  // first node instancing each mesh (morph channels name meshes)
};

// One mesh `mi` instanced by `node`: into asset.meshes when it has bones or morph targets and triangles.
void read_mesh(const std::string& path, const aiNode& node, const aiMesh& mesh, unsigned mi, int node_joint, const NameMap& names,
               const Walk& w, MeshPass& pass, gltf::Asset& asset) {
    const std::string who = "mesh " + std::to_string(mi) + " " + quoted(text(mesh.mName));
    pass.joint_of_mesh.emplace(mi, node_joint);
    if (mesh.mNumBones == 0 && mesh.mNumAnimMeshes == 0) {
        ++pass.tally.plain;
        return;
    }
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) && mesh.mNumFaces) {
        ++pass.tally.without_triangles;
        return;
    }
    const std::size_t count = mesh.mNumVertices;
    if (count >= kMaxVertices) fail(path, who + " has over 2^24 vertices");
    if (count && !mesh.mVertices) fail(path, who + " has " + std::to_string(count) + " vertices but no positions");
    anim::Mesh out;
    out.name = text(mesh.mName);
    out.mesh = int(mi);
    out.primitive = 0;
    out.node_joint = node_joint;
    read_vertices(path, who, mesh, count, out);
    read_faces(path, who, mesh, count, pass.tally, out);
    if (mesh.mNumBones) {
        read_bones(path, who, mesh, names, w, pass.inverse_bind, pass.bound_by, int(mi), pass.conflicts, pass.tally, node_joint, out);
        pass.skinned_meshes.insert(mi);
    }
    if (mesh.mNumAnimMeshes) {
        read_morph_targets(path, who, mesh, count, out);
        auto [slot, fresh] = pass.targets_of_joint.emplace(node_joint, out.targets.size());
        if (!fresh && slot->second != out.targets.size())
            fail(path, who + " has " + std::to_string(out.targets.size()) + " morph targets, another mesh of node " +
                           quoted(text(node.mName)) + " " + std::to_string(slot->second));
        if (fresh) pass.defaults_of_joint[node_joint] = out.default_weights;
    }
    if (!out.file_normals) import::set_face_normals(out);
    asset.meshes.push_back(std::move(out));
}

// The skins' inverse binds and the morph slots into the skeleton, notes on what was left out, and
// the skeleton and meshes validated.
void finish_meshes(const std::string& path, std::size_t joints, MeshPass& pass, gltf::Asset& asset) {
    anim::Skeleton& sk = asset.skeleton;
    const MeshTally& tally = pass.tally;
    asset.skin_count = pass.skinned_meshes.size();
    if (!pass.skinned_meshes.empty()) sk.inverse_bind = pass.inverse_bind;
    for (const auto& [joint, k] : pass.targets_of_joint) sk.morph_slots.push_back({joint, pass.defaults_of_joint[joint]});
    if (!pass.conflicts.empty())
        asset.notes.push_back(std::to_string(pass.conflicts.size()) + " bone(s) with different offset matrices in different meshes, e.g. " +
                              quoted(*pass.conflicts.begin()) + ": the first mesh's kept");
    if (tally.plain) asset.notes.push_back(std::to_string(tally.plain) + " mesh(es) without bones or morph targets ignored");
    if (tally.without_triangles) asset.notes.push_back(std::to_string(tally.without_triangles) + " skinned or morphed mesh(es) without triangles ignored");
    if (tally.non_triangle_faces) asset.notes.push_back(std::to_string(tally.non_triangle_faces) + " point or line face(s) of skinned meshes ignored");
    if (tally.over_eight)
        asset.notes.push_back(std::to_string(tally.over_eight) + " vertex(es) with more than 8 influences: the 8 largest kept, rescaled to the same sum");
    if (tally.unweighted)
        asset.notes.push_back(std::to_string(tally.unweighted) + " vertex(es) of skinned meshes without a bone follow their mesh's node");
    try {
        sk.validate();
        for (const anim::Mesh& m : asset.meshes) m.validate(joints);
    } catch (const Error& e) {
        fail(path, e.what());
    }
}

// Meshes and skins, node by node in walk order.
MeshPass read_meshes(const aiScene& scene, const std::string& path, const Walk& w, const NameMap& names, gltf::Asset& asset) {
    if (scene.mNumMeshes && !scene.mMeshes) fail(path, "the scene lists " + std::to_string(scene.mNumMeshes) + " meshes but holds none");
    const std::size_t joints = w.joints.size();
    MeshPass pass;
    pass.inverse_bind.assign(joints, glm::mat4(1.0f));
    pass.bound_by.assign(joints, -1);
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
        const aiNode& node = *w.nodes[i];
        if (node.mNumMeshes && !node.mMeshes) fail(path, "node " + quoted(text(node.mName)) + " lists meshes but holds none");
        const int node_joint = w.joint_of_node[i];
        for (unsigned m = 0; m < node.mNumMeshes; ++m) {
            const unsigned mi = node.mMeshes[m];
            if (mi >= scene.mNumMeshes || !scene.mMeshes[mi])
                fail(path, "node " + quoted(text(node.mName)) + " refers to mesh " + std::to_string(mi) + ", which does not exist (the scene has " +
                               std::to_string(scene.mNumMeshes) + ")");
            read_mesh(path, node, *scene.mMeshes[mi], mi, node_joint, names, w, pass, asset);
        }
    }
    finish_meshes(path, joints, pass, asset);
    return pass;
}

// Channels by joint and place in the joint's chain; the names of those that name no node into `unknown`.
std::map<int, std::vector<std::pair<int, Channel>>> channels_by_joint(const std::string& path, const std::string& awho, const aiAnimation& an,
                                                                      const NameMap& names, std::vector<std::string>& unknown) {
    std::map<int, std::vector<std::pair<int, Channel>>> by_joint;
    std::set<std::pair<int, int>> taken;
    for (unsigned c = 0; c < an.mNumChannels; ++c) {
        const aiNodeAnim* ch = an.mChannels[c];
        if (!ch) fail(path, awho + " channel " + std::to_string(c) + " is missing");
        const std::string cname = text(ch->mNodeName);
        const std::string cwho = awho + " channel " + quoted(cname);
        check_behaviour(path, cwho, "pre", ch->mPreState);
        check_behaviour(path, cwho, "post", ch->mPostState);
        const auto found = names.at.find(cname);
        if (found == names.at.end()) {
            unknown.push_back(cname);
            continue;
        }
        if (!taken.insert(found->second).second) fail(path, cwho + " animates a node that another channel of the animation animates");
        by_joint[found->second.first].push_back({int(c), {ch, cwho}});
    }
    return by_joint;
}

// Each joint's T, R and S tracks: its channel's keys as they are, or a pivot chain's resampled.
std::vector<anim::Track> joint_tracks(const std::string& path, const Walk& w, const NameMap& names,
                                      const std::map<int, std::vector<std::pair<int, Channel>>>& by_joint, double tps) {
    std::vector<anim::Track> tracks;
    for (const auto& [joint, chans] : by_joint) {
        const Joint& j = w.joints[std::size_t(joint)];
        std::vector<Keys> keys;
        keys.reserve(chans.size());
        for (const auto& [c, ch] : chans) keys.push_back(read_channel(path, ch, tps));
        const int source = chans.front().first;
        if (j.chain.size() == 1) {
            direct_tracks(joint, keys.front(), source, tracks);
        } else {
            std::vector<const Keys*> per_node(j.chain.size(), nullptr);
            for (std::size_t i = 0; i < chans.size(); ++i) per_node[std::size_t(names.at.at(text(chans[i].second.anim->mNodeName)).second)] = &keys[i];
            resampled_tracks(path, joint, j, per_node, source, tracks);
        }
    }
    return tracks;
}

// The morph channels as weight tracks of the morph slots they drive, counted in `sum`.
std::vector<anim::WeightTrack> morph_tracks(const aiScene& scene, const std::string& path, const std::string& awho, const aiAnimation& an,
                                            const NameMap& names, const MeshPass& meshes, double tps, gltf::AnimationSummary& sum) {
    std::vector<anim::WeightTrack> weight_tracks;
    if (an.mNumMorphMeshChannels && !an.mMorphMeshChannels) fail(path, awho + " lists morph channels but holds none");
    for (unsigned c = 0; c < an.mNumMorphMeshChannels; ++c) {
        const aiMeshMorphAnim* m = an.mMorphMeshChannels[c];
        if (!m) fail(path, awho + " morph channel " + std::to_string(c) + " is missing");
        const std::string mname = text(m->mName);
        const std::string mwho = awho + " morph channel " + quoted(mname);
        // It names a node (glTF, FBX) or a mesh; the node's morph slot is what it drives.
        int joint = -1;
        if (auto f = names.at.find(mname); f != names.at.end()) joint = f->second.first;
        for (unsigned mi = 0; joint < 0 && mi < scene.mNumMeshes; ++mi)
            if (scene.mMeshes[mi] && text(scene.mMeshes[mi]->mName) == mname && meshes.joint_of_mesh.count(mi)) joint = meshes.joint_of_mesh.at(mi);
        const auto slot = meshes.targets_of_joint.find(joint);
        if (slot == meshes.targets_of_joint.end()) fail(path, mwho + " names no node or mesh with morph targets");
        morph_track(path, mwho, *m, joint, slot->second, tps, int(an.mNumChannels + c), weight_tracks);
        ++sum.weights_channels;
    }
    return weight_tracks;
}

// The tracks' paths, interpolations (all linear) and key counts in `sum`.
void count_tracks(const std::vector<anim::Track>& tracks, gltf::AnimationSummary& sum) {
    for (const anim::Track& t : tracks) {
        switch (t.path) {
            case anim::TrackPath::rotation: ++sum.rotation_channels; break;
            case anim::TrackPath::translation: ++sum.translation_channels; break;
            case anim::TrackPath::scale: ++sum.scale_channels; break;
        }
        ++sum.linear_channels;
    }
    sum.linear_channels += sum.weights_channels;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        sum.min_keys = i == 0 ? tracks[i].times.size() : std::min(sum.min_keys, tracks[i].times.size());
        sum.max_keys = std::max(sum.max_keys, tracks[i].times.size());
    }
}

// Animation `a` as a clip and its summary.
void read_animation(const aiScene& scene, unsigned a, const std::string& path, const Walk& w, const NameMap& names, const MeshPass& meshes,
                    gltf::Asset& asset) {
    const aiAnimation* an = scene.mAnimations[a];
    if (!an) fail(path, "animation " + std::to_string(a) + " is missing");
    const std::string aname = text(an->mName).empty() ? "animation " + std::to_string(a) : text(an->mName);
    const std::string awho = "animation " + quoted(aname);
    double tps = an->mTicksPerSecond;
    if (tps == 0) {
        tps = 25;
        asset.notes.push_back(awho + ": ticks per second 0 (unset), read as 25");
    }
    if (!std::isfinite(tps) || !(tps > 0)) fail(path, awho + ": ticks per second " + std::to_string(tps) + " is not a positive number");
    if (an->mNumChannels && !an->mChannels) fail(path, awho + " lists channels but holds none");
    gltf::AnimationSummary sum;
    sum.name = aname;
    std::vector<std::string> unknown;
    const auto by_joint = channels_by_joint(path, awho, *an, names, unknown);
    sum.ignored_channels = int(unknown.size());
    if (!unknown.empty())
        asset.notes.push_back(awho + ": " + std::to_string(unknown.size()) + " channel(s) naming no node ignored, e.g. " + quoted(unknown.front()));
    std::vector<anim::Track> tracks = joint_tracks(path, w, names, by_joint, tps);
    std::vector<anim::WeightTrack> weight_tracks = morph_tracks(scene, path, awho, *an, names, meshes, tps, sum);
    if (an->mNumMeshChannels)
        asset.notes.push_back(awho + ": " + std::to_string(an->mNumMeshChannels) + " vertex-animation channel(s) ignored");
    count_tracks(tracks, sum);
    try {
        asset.clips.push_back(anim::Clip::build(aname, std::move(tracks), w.joints.size(), std::move(weight_tracks)));
    } catch (const Error& e) {
        fail(path, awho + ": " + e.what());
    }
    sum.start_time = asset.clips.back().start_time;
    sum.end_time = asset.clips.back().end_time;
    asset.animations.push_back(std::move(sum));
}

// FBX units and axes, once, above the roots; the skeleton and clips checked again with them.
void apply_fbx_units_and_axes(const aiScene& scene, const std::string& path, gltf::Asset& asset) {
    const glm::dmat4 c = fbx_root_transform(path, scene.mMetaData);
    if (is_identity(c)) return;
    apply_root_transform(path, c, asset);
    try {
        asset.skeleton.validate();
    } catch (const Error& e) {
        fail(path, e.what());
    }
    // The root joints' keys moved with it: checked again, as built (a huge
    // UnitScaleFactor takes a translation key past float's range).
    for (const anim::Clip& clip : asset.clips) {
        try {
            (void)anim::Clip::build(clip.name, clip.tracks, asset.skeleton.joint_count(), clip.weight_tracks);
        } catch (const Error& e) {
            fail(path, std::string("with the root transform of the file's metadata applied, ") + e.what());
        }
    }
}

}  // namespace

gltf::Asset convert_scene(const aiScene& scene, const std::string& path) {
    gltf::Asset asset;
    asset.path = path;
    asset.format = "assimp";
    aiString format;
    if (scene.mMetaData && scene.mMetaData->Get("SourceAsset_Format", format)) asset.format = text(format);

    const Walk w = walk_nodes(scene, path);
    const NameMap names = map_names(w);
    build_skeleton(path, w, names, asset);
    const MeshPass meshes = read_meshes(scene, path, w, names, asset);

    if (scene.mNumAnimations && !scene.mAnimations) fail(path, "the scene lists animations but holds none");
    for (unsigned a = 0; a < scene.mNumAnimations; ++a) read_animation(scene, a, path, w, names, meshes, asset);

    if (asset.format.find("FBX") != std::string::npos) apply_fbx_units_and_axes(scene, path, asset);
    return asset;
}

}  // namespace quatvk::assimp::detail
