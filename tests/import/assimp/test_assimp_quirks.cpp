// GCC 12 at -O3 reports a false -Wrestrict in `"literal" + std::string&&` (GCC bug 105329),
// which assimp_files.hpp's collada_text and this file have (`"Joint" + std::to_string(j)`). The
// warning is located in libstdc++'s char_traits.h, so it is silenced before any header is read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

// The assimp importer's stated outcomes for assimp's quirks (include/quatvk/assimp.hpp), each
// asserted against a value worked out independently of the importer (by hand from the file's
// numbers, in double precision with GLM):
//  1. files written by assimp_files.hpp through quatvk::assimp::load: the ASCII FBX leg (pivot
//     helpers collapsed, Z-up centimetres to Y-up metres), a Collada vertex with 10 influences,
//     an animated SMD;
//  2. aiScenes built here by hand through detail::convert_scene: ticks per second 0, pre/post
//     states, an animated node outside the skin, more than 8 influences, pivot chains, bad input,
//     FBX unit and axis metadata;
//  3. malformed files through quatvk::assimp::load: one-line InvalidInput messages that start
//     with the path and name the problem.
#include <quatvk/animation.hpp>
#include <quatvk/assimp.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include "import/assimp/assimp_files.hpp"
#include "import/assimp/convert.hpp"

#include <assimp/scene.h>  // with metadata.h (not self-contained)

#include <catch2/catch.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
namespace anim = quatvk::anim;
namespace gltf = quatvk::gltf;
namespace files = quatvk::test::assimp_files;
using quatvk::InvalidInput;

namespace {

const std::string models_dir = QUATVK_ASSIMP_MODELS;
constexpr double kDegree = std::numbers::pi / 180.0;

// A folder of this test's own (per test and process: tests may run in parallel), removed after.
struct Scratch {
    fs::path dir;
    explicit Scratch(const std::string& name)
        : dir(fs::temp_directory_path() / ("quatvk_assimp_quirks_" + std::to_string(::getpid())) / name) {
        fs::create_directories(dir);
    }
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir, ec);
        fs::remove(dir.parent_path(), ec);  // only once empty
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
};

// --- References in double ------------------------------------------------------------------

glm::dmat4 T(double x, double y, double z) { return glm::translate(glm::dmat4(1.0), glm::dvec3(x, y, z)); }
glm::dmat4 Rx(double degrees) { return glm::rotate(glm::dmat4(1.0), degrees * kDegree, glm::dvec3(1, 0, 0)); }
glm::dmat4 Ry(double degrees) { return glm::rotate(glm::dmat4(1.0), degrees * kDegree, glm::dvec3(0, 1, 0)); }
glm::dmat4 Rz(double degrees) { return glm::rotate(glm::dmat4(1.0), degrees * kDegree, glm::dvec3(0, 0, 1)); }
glm::dmat4 S(double x, double y, double z) { return glm::scale(glm::dmat4(1.0), glm::dvec3(x, y, z)); }

// Rows of a 3×3 (and no translation) as a 4×4.
glm::dmat4 rows3(glm::dvec3 r0, glm::dvec3 r1, glm::dvec3 r2) {
    glm::dmat4 m(1.0);
    for (int c = 0; c < 3; ++c) m[c][0] = r0[c], m[c][1] = r1[c], m[c][2] = r2[c];
    return m;
}

glm::dmat4 to_dmat4(const quatvk::Mat3x4& m) {
    glm::dmat4 out(1.0);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) out[c][r] = m.rows[r][c];
    return out;
}

glm::dmat4 to_dmat4(const anim::Transform& t) {
    return T(t.translation.x, t.translation.y, t.translation.z) * glm::dmat4(glm::mat3_cast(glm::dquat(t.rotation))) *
           S(t.scale.x, t.scale.y, t.scale.z);
}

// Largest difference over the first three rows (affine matrices).
double max_diff(const glm::dmat4& a, const glm::dmat4& b) {
    double d = 0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
    return d;
}

double max_diff4(const glm::dmat4& a, const glm::dmat4& b) {
    double d = 0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
    return d;
}

std::string str(const glm::dmat4& m) {
    std::string s;
    for (int r = 0; r < 3; ++r) {
        s += r ? " | " : "[";
        for (int c = 0; c < 4; ++c) s += (c ? " " : "") + std::to_string(m[c][r]);
    }
    return s + "]";
}

// --- The importer's results ----------------------------------------------------------------

anim::PoseBatch pose_at(const gltf::Asset& a, std::size_t clip, float t) {
    anim::AnimationSet set;
    set.skeletons.push_back(a.skeleton);
    set.clips = a.clips;
    anim::Instance inst;
    inst.clip = std::uint32_t(clip);
    inst.time = t;
    return anim::sample_cpu(set, std::span<const anim::Instance>(&inst, 1));
}

int joint_named(const gltf::Asset& a, const std::string& name) {
    const auto& n = a.skeleton.joint_names;
    const auto it = std::find(n.begin(), n.end(), name);
    return it == n.end() ? -1 : int(it - n.begin());
}

bool has_note(const gltf::Asset& a, const std::string& note) {
    return std::find(a.notes.begin(), a.notes.end(), note) != a.notes.end();
}

std::string all_notes(const gltf::Asset& a) {
    std::string s;
    for (const std::string& n : a.notes) s += "\n  " + n;
    return s;
}

// A vertex's influences as joint name → weight (weights of 0 are empty slots).
std::map<std::string, double> influences_of(const gltf::Asset& a, const anim::Mesh& m, std::size_t v) {
    std::map<std::string, double> out;
    for (int k = 0; k < 8; ++k) {
        if (k >= 4 && m.joints1.empty()) break;
        const float w = k < 4 ? m.weights[v][k] : m.weights1[v][k - 4];
        const unsigned j = k < 4 ? m.joints[v][k] : m.joints1[v][k - 4];
        if (w != 0) out[a.skeleton.joint_names.at(j)] += w;
    }
    return out;
}

// The message of the InvalidInput `f` throws ("" with a failed check when it throws none).
template <class F>
std::string refusal(F&& f) {
    try {
        f();
    } catch (const InvalidInput& e) {
        return e.what();
    }
    FAIL_CHECK("no InvalidInput thrown");
    return "";
}

// --- aiScenes built by hand (owned by aiScene, allocated with new / new[] as assimp does) -----

const std::string kScenePath = "built-scene";

aiMatrix4x4 to_ai(const glm::dmat4& m) {
    aiMatrix4x4 out;
    for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c) out[r][c] = float(m[int(c)][int(r)]);
    return out;
}

aiNode* node(const std::string& name, const glm::dmat4& transform = glm::dmat4(1.0), std::initializer_list<aiNode*> children = {}) {
    aiNode* n = new aiNode(name);
    n->mTransformation = to_ai(transform);
    if (children.size()) {
        n->mNumChildren = unsigned(children.size());
        n->mChildren = new aiNode*[children.size()];
        std::copy(children.begin(), children.end(), n->mChildren);
        for (aiNode* c : children)
            if (c) c->mParent = n;
    }
    return n;
}

void give_mesh(aiNode* n, unsigned mesh) {
    n->mNumMeshes = 1;
    n->mMeshes = new unsigned[1]{mesh};
}

using VecKeys = std::vector<std::pair<double, glm::dvec3>>;
using QuatKeys = std::vector<std::pair<double, glm::dquat>>;  // glm::dquat(w, x, y, z)

aiNodeAnim* channel(const std::string& node_name, const VecKeys& p, const QuatKeys& r = {}, const VecKeys& s = {}) {
    aiNodeAnim* c = new aiNodeAnim;
    c->mNodeName.Set(node_name);
    auto vec = [](const VecKeys& keys, aiVectorKey*& out, unsigned& count) {
        count = unsigned(keys.size());
        if (keys.empty()) return;
        out = new aiVectorKey[keys.size()];
        for (std::size_t k = 0; k < keys.size(); ++k)
            out[k] = aiVectorKey(keys[k].first, aiVector3D(float(keys[k].second.x), float(keys[k].second.y), float(keys[k].second.z)));
    };
    vec(p, c->mPositionKeys, c->mNumPositionKeys);
    vec(s, c->mScalingKeys, c->mNumScalingKeys);
    c->mNumRotationKeys = unsigned(r.size());
    if (!r.empty()) {
        c->mRotationKeys = new aiQuatKey[r.size()];
        for (std::size_t k = 0; k < r.size(); ++k) {
            const glm::dquat& q = r[k].second;
            c->mRotationKeys[k] = aiQuatKey(r[k].first, aiQuaternion(float(q.w), float(q.x), float(q.y), float(q.z)));
        }
    }
    return c;
}

aiAnimation* animation(const std::string& name, double ticks_per_second, double duration, std::initializer_list<aiNodeAnim*> channels) {
    aiAnimation* a = new aiAnimation;
    a->mName.Set(name);
    a->mTicksPerSecond = ticks_per_second;
    a->mDuration = duration;
    a->mNumChannels = unsigned(channels.size());
    a->mChannels = new aiNodeAnim*[channels.size()];
    std::copy(channels.begin(), channels.end(), a->mChannels);
    return a;
}

void set_animation(aiScene& s, aiAnimation* a) {
    s.mNumAnimations = 1;
    s.mAnimations = new aiAnimation*[1]{a};
}

// A mesh of one triangle per three vertices, weights per bone: {bone name, {vertex, weight}...}.
using BoneWeights = std::vector<std::pair<std::string, std::vector<std::pair<unsigned, float>>>>;

aiMesh* mesh(const std::string& name, const std::vector<glm::dvec3>& positions, const BoneWeights& bones) {
    aiMesh* m = new aiMesh;
    m->mName.Set(name);
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = unsigned(positions.size());
    m->mVertices = new aiVector3D[positions.size()];
    for (std::size_t v = 0; v < positions.size(); ++v)
        m->mVertices[v] = aiVector3D(float(positions[v].x), float(positions[v].y), float(positions[v].z));
    m->mNumFaces = unsigned(positions.size() / 3);
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        m->mFaces[f].mNumIndices = 3;
        m->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
    }
    if (!bones.empty()) {
        m->mNumBones = unsigned(bones.size());
        m->mBones = new aiBone*[bones.size()];
        for (std::size_t b = 0; b < bones.size(); ++b) {
            aiBone* bone = new aiBone;
            bone->mName.Set(bones[b].first);
            bone->mNumWeights = unsigned(bones[b].second.size());
            bone->mWeights = new aiVertexWeight[bones[b].second.size()];
            for (std::size_t k = 0; k < bones[b].second.size(); ++k)
                bone->mWeights[k] = aiVertexWeight(bones[b].second[k].first, bones[b].second[k].second);
            m->mBones[b] = bone;  // mOffsetMatrix: identity (aiBone's default)
        }
    }
    return m;
}

void set_meshes(aiScene& s, std::initializer_list<aiMesh*> meshes) {
    s.mNumMeshes = unsigned(meshes.size());
    s.mMeshes = new aiMesh*[meshes.size()];
    std::copy(meshes.begin(), meshes.end(), s.mMeshes);
}

// The rig most scenes start from (metres, Y up):
//   Root (identity) > Hip T(0,1,0) > Knee T(0,-0.5,0);  Root > Body (mesh 0);  Root > Prop T(1,0,0)
// mesh 0 "Skin": one triangle, bones Hip (vertices 0, 1) and Knee (vertices 1, 2).
std::unique_ptr<aiScene> rig() {
    auto s = std::make_unique<aiScene>();
    aiNode* body = node("Body");
    give_mesh(body, 0);
    s->mRootNode = node("Root", glm::dmat4(1.0), {node("Hip", T(0, 1, 0), {node("Knee", T(0, -0.5, 0))}), body, node("Prop", T(1, 0, 0))});
    set_meshes(*s, {mesh("Skin", {{0, 1, 0}, {0, 0.5, 0}, {0, 0, 0}}, {{"Hip", {{0, 1.0f}, {1, 0.5f}}}, {"Knee", {{1, 0.5f}, {2, 1.0f}}}})});
    return s;
}

// Metadata as assimp's FBX importer leaves it: the format's name (so that convert_scene treats
// the scene as FBX), then the given entries.
aiMetadata* fbx_metadata() {
    aiMetadata* m = new aiMetadata;
    m->Add("SourceAsset_Format", aiString(std::string("Autodesk FBX Importer")));
    return m;
}

}  // namespace

// =============================================================================================
// 1. Written files through quatvk::assimp::load
// =============================================================================================

TEST_CASE("assimp quirks: ASCII FBX pivots collapsed, Z-up centimetres to Y-up metres", "[assimp][quirks]") {
    const Scratch dir("fbx");
    const fs::path file = files::ascii_fbx_skinned(dir.dir);
    const gltf::Asset a = quatvk::assimp::load(file.string());
    INFO("notes:" << all_notes(a));
    CHECK(a.format == "Autodesk FBX Importer");

    // Pivot helpers: Knee's five (_Translation, _RotationPivot, _PreRotation, _Rotation,
    // _RotationPivotInverse: assimp_files.hpp lists them) folded into Knee.
    CHECK(a.skeleton.joint_names == std::vector<std::string>{"RootNode", "Hip", "Knee", "Ankle", "Leg"});
    CHECK(a.skeleton.parents == std::vector<int>{-1, 0, 1, 2, 0});
    for (const std::string& n : a.skeleton.joint_names) CHECK(n.find("$AssimpFbx$") == std::string::npos);
    CHECK(has_note(a, "5 FBX pivot helper node(s) ($AssimpFbx$) collapsed into their joints"));

    // The root transform: the file's axes (CoordAxis 0 +1, UpAxis 2 +1, FrontAxis 1 −1) as the
    // rows of the map to (right, up, front) = (x, z, −y), times 0.01 (UnitScaleFactor 1: cm).
    const glm::dmat4 C = rows3({0.01, 0, 0}, {0, 0, 0.01}, {0, -0.01, 0});
    // 0.01 as a float differs from 0.01 by 2.2e-10: the only error of a float copy of C.
    CHECK(max_diff4(glm::dmat4(a.root_transform), C) < 1e-9);

    // Knee's model-space pose in the file, by FBX's transform formula (no offsets or scaling
    // pivots here): World = Hip(t) · T(Lcl Translation) · T(RotationPivot) · PreRotation ·
    // Rotation(t) · T(RotationPivot)⁻¹, with PreRotation = Rz(30°) and the animated rotation in
    // FBX's eEulerXYZ order: X first, then Y, then Z about the parent's axes, R = Rz·Ry·Rx on
    // column vectors. Hip(t) = T(0, y(t), 100) from its Lcl Translation curves. The Asset's
    // pose is C times that.
    const int knee = joint_named(a, "Knee"), ankle = joint_named(a, "Ankle");
    REQUIRE(knee >= 0);
    REQUIRE(ankle >= 0);
    REQUIRE(a.clips.size() == 1);
    CHECK(a.clips[0].name == "Walk");
    CHECK(a.clips[0].start_time == 0.0f);
    CHECK(a.clips[0].end_time == 2.0f);
    const double rot_x[3] = {0, 30, 60}, rot_y[3] = {0, 10, 0}, hip_y[3] = {0, 10, 0};
    struct World {
        glm::dmat4 hip, knee, ankle;
    };
    auto world_at = [&](int k) {  // keys at 0, 1, 2 s (46186158000 FBX ticks a second)
        World w;
        w.hip = T(0, hip_y[k], 100);
        w.knee = w.hip * T(0, 0, -50) * T(0, 0, 5) * Rz(30) * (Rz(0) * Ry(rot_y[k]) * Rx(rot_x[k])) * T(0, 0, -5);
        w.ankle = w.knee * T(0, 0, -50);
        return w;
    };
    for (int k = 0; k < 3; ++k) {
        const World w = world_at(k);
        const anim::PoseBatch p = pose_at(a, 0, float(k));
        INFO("t = " << k << " s: Knee " << str(to_dmat4(p.model[std::size_t(knee)])) << " expected " << str(C * w.knee));
        // Float32 arithmetic along RootNode > Hip > Knee > Ankle: entries up to 1 (rotation) and
        // 1.5 m (translation, 150 cm × 0.01), a few dozen roundings of 6e-8 relative each:
        // within 1e-5 (measured: under 2e-7).
        CHECK(max_diff(to_dmat4(p.model[std::size_t(knee)]), C * w.knee) < 1e-5);
        CHECK(max_diff(to_dmat4(p.model[std::size_t(ankle)]), C * w.ankle) < 1e-5);
    }

    // The mesh: its vertices are the file's control points with the clusters' weights.
    REQUIRE(a.meshes.size() == 1);
    const anim::Mesh& m = a.meshes[0];
    CHECK(m.name == "Leg");
    CHECK(m.skinned);
    // The 12 control points of the file's Vertices (assimp joins the 40 polygon corners back),
    // rings of 4 at z = 100, 50, 0 cm: weights Hip 1; Hip .25, Knee .5, Ankle .25; Knee .4, Ankle .6.
    std::vector<glm::dvec3> control;
    for (double z : {100.0, 50.0, 0.0})
        for (glm::dvec2 xy : {glm::dvec2(-5, -5), glm::dvec2(5, -5), glm::dvec2(5, 5), glm::dvec2(-5, 5)}) control.emplace_back(xy, z);
    auto weights_at = [](double z) {
        return z == 100 ? std::map<std::string, double>{{"Hip", 1}}
               : z == 50 ? std::map<std::string, double>{{"Hip", 0.25}, {"Knee", 0.5}, {"Ankle", 0.25}}
                         : std::map<std::string, double>{{"Knee", 0.4}, {"Ankle", 0.6}};
    };
    REQUIRE(m.vertex_count() == control.size());
    std::vector<bool> seen(control.size(), false);
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        const glm::dvec3 pos(m.positions[v]);
        INFO("vertex " << v << " at (" << pos.x << ", " << pos.y << ", " << pos.z << ")");
        const auto at = std::find(control.begin(), control.end(), pos);
        REQUIRE(at != control.end());
        seen[std::size_t(at - control.begin())] = true;
        const auto got = influences_of(a, m, v), expected = weights_at(pos.z);
        REQUIRE(got.size() == expected.size());
        for (const auto& [joint, weight] : expected) {
            INFO(joint);
            REQUIRE(got.count(joint));
            CHECK(std::abs(got.at(joint) - weight) < 1e-7);  // float copies of .4 and .6: 2.4e-8 off
        }
    }
    CHECK(std::count(seen.begin(), seen.end(), true) == 12);

    // Skinned at t = 0 (the bind pose: Knee's rotation 0, Hip at 100 cm) the vertices are the
    // control points mapped through C; at 1 and 2 s, Σ weight · C · world(t) · world(bind)⁻¹ · p
    // with the clusters' TransformLink as the bind worlds (Hip T(0,0,100), Knee T(0,0,50)·Rz(30°),
    // Ankle Rz(30°)).
    const World bind{T(0, 0, 100), T(0, 0, 50) * Rz(30), Rz(30)};
    for (int k = 0; k < 3; ++k) {
        const World w = world_at(k);
        const std::map<std::string, glm::dmat4> skin{{"Hip", C * w.hip * glm::inverse(bind.hip)},
                                                     {"Knee", C * w.knee * glm::inverse(bind.knee)},
                                                     {"Ankle", C * w.ankle * glm::inverse(bind.ankle)}};
        const anim::PoseBatch p = pose_at(a, 0, float(k));
        std::vector<anim::SkinnedVertex> out(m.vertex_count());
        anim::skin_cpu(m, p.skinning, {}, anim::SkinningMethod::lbs, out);
        for (std::size_t v = 0; v < m.vertex_count(); ++v) {
            const glm::dvec3 pos(m.positions[v]);
            glm::dvec3 expected(0.0);
            for (const auto& [joint, weight] : weights_at(pos.z)) expected += weight * glm::dvec3(skin.at(joint) * glm::dvec4(pos, 1.0));
            if (k == 0) CHECK(glm::length(expected - glm::dvec3(C * glm::dvec4(pos, 1.0))) < 1e-12);  // the reference itself
            const glm::dvec3 got(out[v].position);
            INFO("t = " << k << " s, vertex " << v);
            // Skinning matrices are model · inverse bind in float, the weights sum to 1 in float:
            // within 1e-5 of positions up to 1 m (measured: 2.1e-7).
            CHECK(glm::length(got - expected) < 1e-5);
        }
    }
}

TEST_CASE("assimp quirks: Collada vertex with 10 influences keeps the 8 largest", "[assimp][quirks]") {
    const Scratch scratch("collada");
    const fs::path& dir = scratch.dir;
    for (int influences : {10, 8}) {
        INFO(influences << " influences on vertex 0");
        const gltf::Asset a = quatvk::assimp::load(files::collada_skinned(dir, influences).string());
        INFO("notes:" << all_notes(a));
        REQUIRE(a.meshes.size() == 1);
        const anim::Mesh& m = a.meshes[0];
        CHECK(m.influences() == 8);
        const int n = std::max(3, influences);  // joints Joint0..Joint{n-1}
        // The file's weights (assimp_files.hpp): vertex 0 (x = −0.5, level 0) Joint j has
        // (j+1)/S, S = 1 + … + m; level 0 and level n one joint, weight 1; level k Joint{k} .7
        // and Joint{k−1} .3.
        const double sum = influences * (influences + 1) / 2.0;
        std::size_t first_vertices = 0;
        for (std::size_t v = 0; v < m.vertex_count(); ++v) {
            const glm::dvec3 pos(m.positions[v]);
            const int level = int(std::lround(pos.y));
            std::map<std::string, double> expected;
            if (level == 0 && pos.x < 0) {
                ++first_vertices;
                if (influences <= 8) {
                    for (int j = 0; j < influences; ++j) expected["Joint" + std::to_string(j)] = (j + 1) / sum;
                } else {
                    // The 8 largest: Joint{m−8}..Joint{m−1}, rescaled to the original sum 1:
                    // (j+1)/S · S/(S − 1 − … − (m−8)).
                    const double dropped = (influences - 8) * (influences - 7) / 2.0;
                    for (int j = influences - 8; j < influences; ++j) expected["Joint" + std::to_string(j)] = (j + 1) / (sum - dropped);
                }
            } else if (level == 0 || level == n) {
                expected["Joint" + std::to_string(std::min(level, n - 1))] = 1.0;
            } else {
                expected["Joint" + std::to_string(level)] = 0.7;
                expected["Joint" + std::to_string(level - 1)] = 0.3;
            }
            const auto got = influences_of(a, m, v);
            INFO("vertex " << v << " at (" << pos.x << ", " << pos.y << ")");
            REQUIRE(got.size() == expected.size());
            for (const auto& [name, w] : expected) {
                INFO(name << " expected " << w);
                REQUIRE(got.count(name));
                // Weights parsed as float (9 significant digits written) and rescaled in double,
                // stored as float: within 1e-6 of values up to 0.7 (measured: 1.2e-8).
                CHECK(std::abs(got.at(name) - w) < 1e-6);
            }
        }
        CHECK(first_vertices == 1);
        const std::string note = "1 vertex(es) with more than 8 influences: the 8 largest kept, rescaled to the same sum";
        CHECK(has_note(a, note) == (influences > 8));
    }
}

TEST_CASE("assimp quirks: SMD skeleton frames as a clip", "[assimp][quirks]") {
    const Scratch dir("smd");
    const gltf::Asset a = quatvk::assimp::load(files::smd_animated(dir.dir).string());
    INFO("notes:" << all_notes(a));
    CHECK(a.format == "Valve SMD Importer");
    CHECK(a.skeleton.joint_names == std::vector<std::string>{"<SMD_root>", "root", "upper", "lower"});
    CHECK(a.skeleton.parents == std::vector<int>{-1, 0, 1, 2});
    REQUIRE(a.clips.size() == 1);
    const anim::Clip& clip = a.clips[0];
    // The file's frames are "time 0" .. "time 4"; assimp reads SMD at 25 ticks (frames) a second.
    CHECK(clip.start_time == 0.0f);
    CHECK(clip.end_time == Approx(4 / 25.0).margin(1e-7));
    for (const anim::Track& t : clip.tracks) {
        if (t.path == anim::TrackPath::scale) continue;
        REQUIRE(t.times.size() == 5);
        for (int k = 0; k < 5; ++k) CHECK(t.times[std::size_t(k)] == Approx(k / 25.0).margin(1e-7));
    }
    const int upper = joint_named(a, "upper"), lower = joint_named(a, "lower");
    REQUIRE(upper >= 0);
    REQUIRE(lower >= 0);
    for (int k = 0; k < 5; ++k) {
        // The file's skeleton lines at time k: "1 0 10 0 <0.2k> 0 0", "2 0 10 0 0 0 <−0.15k>":
        // position x y z and rotation x y z in radians (SMD's Euler XYZ, R = Rz·Ry·Rx; one axis
        // a joint here, so the order does not matter).
        const glm::dmat4 upper_local = T(0, 10, 0) * Rx(0.2 * k / kDegree);
        const glm::dmat4 lower_local = T(0, 10, 0) * Rz(-0.15 * k / kDegree);
        const anim::PoseBatch p = pose_at(a, 0, float(k / 25.0));
        INFO("frame " << k);
        // Float32 (assimp's quaternions from float sin/cos): within 1e-5 of entries up to 20
        // (measured: 1.1e-6).
        CHECK(max_diff(to_dmat4(p.local[std::size_t(upper)]), upper_local) < 1e-5);
        CHECK(max_diff(to_dmat4(p.model[std::size_t(upper)]), upper_local) < 1e-5);
        CHECK(max_diff(to_dmat4(p.model[std::size_t(lower)]), upper_local * lower_local) < 1e-5);
    }
}

TEST_CASE("assimp quirks: SMD rotations are Euler XYZ radians, R = Rz·Ry·Rx", "[assimp][quirks]") {
    // smd_animated turns each joint about one axis only; here one bone turns about all three:
    // "bone px py pz rx ry rz" at times 0 and 1 (assimp: frames at 25 a second).
    const Scratch dir("smd_xyz");
    const fs::path file = dir.dir / "xyz.smd";
    {
        std::ofstream out(file);
        out << "version 1\nnodes\n0 \"bone\" -1\nend\nskeleton\n"
            << "time 0\n0 1 2 3 0.3 -0.4 0.5\ntime 1\n0 1 2 3 -0.2 0.7 1.1\nend\n"
            << "triangles\nskin.bmp\n0 0 0 0 0 0 1 0 0\n0 1 0 0 0 0 1 1 0\n0 0 1 0 0 0 1 0 1\nend\n";
    }
    const gltf::Asset a = quatvk::assimp::load(file.string());
    const int bone = joint_named(a, "bone");
    REQUIRE(bone >= 0);
    REQUIRE(a.clips.size() == 1);
    const double angles[2][3] = {{0.3, -0.4, 0.5}, {-0.2, 0.7, 1.1}};
    for (int k = 0; k < 2; ++k) {
        const double* r = angles[k];
        const glm::dmat4 local = T(1, 2, 3) * Rz(r[2] / kDegree) * Ry(r[1] / kDegree) * Rx(r[0] / kDegree);
        const anim::PoseBatch p = pose_at(a, 0, float(k / 25.0));
        INFO("frame " << k << ": " << str(to_dmat4(p.local[std::size_t(bone)])) << " expected " << str(local));
        // Float32 quaternions from assimp's float sin/cos: within 1e-5 of entries up to 3 (measured:
        // 9.2e-8).
        CHECK(max_diff(to_dmat4(p.local[std::size_t(bone)]), local) < 1e-5);
    }
}

// =============================================================================================
// 2. aiScenes built by hand through detail::convert_scene
// =============================================================================================

TEST_CASE("assimp quirks: ticks per second 0 read as 25", "[assimp][quirks]") {
    auto s = rig();
    set_animation(*s, animation("Swing", 0, 50, {channel("Hip", {{0, {0, 1, 0}}, {25, {0, 2, 0}}, {50, {0, 4, 0}}})}));
    const gltf::Asset a = quatvk::assimp::detail::convert_scene(*s, kScenePath);
    INFO("notes:" << all_notes(a));
    CHECK(has_note(a, "animation 'Swing': ticks per second 0 (unset), read as 25"));
    REQUIRE(a.clips.size() == 1);
    REQUIRE(a.clips[0].tracks.size() == 1);
    CHECK(a.clips[0].tracks[0].times == std::vector<float>{0.0f, 1.0f, 2.0f});  // 0, 25, 50 ticks / 25
    const int hip = joint_named(a, "Hip");
    const double y[3] = {1, 2, 4};
    for (int k = 0; k < 3; ++k) {
        const anim::PoseBatch p = pose_at(a, 0, float(k));
        CHECK(max_diff(to_dmat4(p.model[std::size_t(hip)]), T(0, y[k], 0)) < 1e-6);  // exact values, float copies
    }
}

TEST_CASE("assimp quirks: pre/post states DEFAULT and CONSTANT hold the end keys, LINEAR and REPEAT refused", "[assimp][quirks]") {
    const glm::dquat q0 = glm::angleAxis(0.0, glm::dvec3(1, 0, 0)), q1 = glm::angleAxis(40 * kDegree, glm::dvec3(1, 0, 0)),
                     q2 = glm::angleAxis(80 * kDegree, glm::dvec3(1, 0, 0));
    // Hip keys over 0..2 s, Knee's over 1..1.5 s: the clip runs 0..2 s, so Knee is sampled before
    // its first and after its last key inside the clip.
    auto scene = [&](aiAnimBehaviour pre, aiAnimBehaviour post) {
        auto s = rig();
        aiNodeAnim* knee = channel("Knee", {}, {{10, q1}, {15, q2}});
        knee->mPreState = pre;
        knee->mPostState = post;
        set_animation(*s, animation("Bend", 10, 20, {channel("Hip", {{0, {0, 1, 0}}, {20, {0, 1, 0}}}, {{0, q0}, {20, q0}}), knee}));
        return s;
    };
    for (auto [pre, post] : {std::pair{aiAnimBehaviour_DEFAULT, aiAnimBehaviour_DEFAULT}, {aiAnimBehaviour_CONSTANT, aiAnimBehaviour_CONSTANT},
                             {aiAnimBehaviour_DEFAULT, aiAnimBehaviour_CONSTANT}, {aiAnimBehaviour_CONSTANT, aiAnimBehaviour_DEFAULT}}) {
        INFO("pre " << pre << " post " << post);
        const gltf::Asset a = quatvk::assimp::detail::convert_scene(*scene(pre, post), kScenePath);
        const int knee = joint_named(a, "Knee");
        const glm::dmat4 rest = T(0, -0.5, 0);
        for (auto [t, q] : {std::pair{0.0, q1}, {0.5, q1}, {1.0, q1}, {1.5, q2}, {1.8, q2}, {2.0, q2}}) {
            INFO("t = " << t << " s");
            const anim::PoseBatch p = pose_at(a, 0, float(t));
            // Held keys: float copies of cos/sin of 20° and 40°, within 1e-6.
            CHECK(max_diff(to_dmat4(p.local[std::size_t(knee)]), rest * glm::dmat4(glm::mat3_cast(q))) < 1e-6);
        }
        // Before the clip's start: clamped, the first keys again.
        const anim::PoseBatch early = pose_at(a, 0, -3.0f);
        CHECK(max_diff(to_dmat4(early.local[std::size_t(knee)]), rest * glm::dmat4(glm::mat3_cast(q1))) < 1e-6);
    }
    for (auto [pre, post, which, name] : {std::tuple{aiAnimBehaviour_LINEAR, aiAnimBehaviour_DEFAULT, "pre", "LINEAR"},
                                          {aiAnimBehaviour_REPEAT, aiAnimBehaviour_DEFAULT, "pre", "REPEAT"},
                                          {aiAnimBehaviour_DEFAULT, aiAnimBehaviour_LINEAR, "post", "LINEAR"},
                                          {aiAnimBehaviour_CONSTANT, aiAnimBehaviour_REPEAT, "post", "REPEAT"}}) {
        auto s = scene(pre, post);
        const std::string msg = refusal([&] { quatvk::assimp::detail::convert_scene(*s, kScenePath); });
        CHECK(msg == kScenePath + ": animation 'Bend' channel 'Knee': " + which + "-state " + name +
                         " is not supported (quatvk holds the first and last keys: DEFAULT and CONSTANT only)");
    }
}

TEST_CASE("assimp quirks: a channel on a node outside every skin animates that joint", "[assimp][quirks]") {
    auto s = rig();
    set_animation(*s, animation("Slide", 1, 2, {channel("Prop", {{0, {1, 0, 0}}, {1, {2, 0, 0}}, {2, {2, 0, 3}}})}));
    const gltf::Asset a = quatvk::assimp::detail::convert_scene(*s, kScenePath);
    const int prop = joint_named(a, "Prop");
    REQUIRE(prop >= 0);
    CHECK(a.skeleton.parents[std::size_t(prop)] == joint_named(a, "Root"));
    REQUIRE(a.skeleton.inverse_bind.size() == a.skeleton.joint_count());
    CHECK(a.skeleton.inverse_bind[std::size_t(prop)] == glm::mat4(1.0f));  // not a bone
    REQUIRE(a.meshes.size() == 1);
    for (std::size_t v = 0; v < a.meshes[0].vertex_count(); ++v) CHECK(influences_of(a, a.meshes[0], v).count("Prop") == 0);
    REQUIRE(a.clips.size() == 1);
    REQUIRE(a.clips[0].tracks.size() == 1);
    CHECK(a.clips[0].tracks[0].joint == prop);
    const glm::dvec3 keys[3] = {{1, 0, 0}, {2, 0, 0}, {2, 0, 3}};
    for (int k = 0; k < 3; ++k) {
        const anim::PoseBatch p = pose_at(a, 0, float(k));
        CHECK(max_diff(to_dmat4(p.model[std::size_t(prop)]), T(keys[k].x, keys[k].y, keys[k].z)) < 1e-6);
    }
    // Between keys 1 and 2 (t = 1.5 s): halfway, (2, 0, 1.5).
    CHECK(max_diff(to_dmat4(pose_at(a, 0, 1.5f).model[std::size_t(prop)]), T(2, 0, 1.5)) < 1e-6);
}

TEST_CASE("assimp quirks: more than 8 influences through aiBone weights", "[assimp][quirks]") {
    // Bones B0..B9 under the root; vertex 0 weighted by all ten (not normalized: sum 0.55),
    // vertex 1 by three, vertex 2 by one.
    const float w0[10] = {0.05f, 0.10f, 0.01f, 0.09f, 0.02f, 0.08f, 0.03f, 0.07f, 0.04f, 0.06f};
    auto s = std::make_unique<aiScene>();
    aiNode* body = node("Body");
    give_mesh(body, 0);
    s->mRootNode = node("Root");
    s->mRootNode->mNumChildren = 11;
    s->mRootNode->mChildren = new aiNode*[11];
    BoneWeights bones;
    for (int b = 0; b < 10; ++b) {
        const std::string name = "B" + std::to_string(b);
        s->mRootNode->mChildren[b] = node(name, T(b, 0, 0));
        std::vector<std::pair<unsigned, float>> w{{0u, w0[b]}};
        if (b >= 3 && b <= 5) w.push_back({1u, 0.1f * float(b - 2)});  // vertex 1: B3 .1, B4 .2, B5 .3
        if (b == 9) w.push_back({2u, 0.75f});
        bones.push_back({name, w});
    }
    s->mRootNode->mChildren[10] = body;
    set_meshes(*s, {mesh("Many", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, bones)});
    const gltf::Asset a = quatvk::assimp::detail::convert_scene(*s, kScenePath);
    INFO("notes:" << all_notes(a));
    CHECK(has_note(a, "1 vertex(es) with more than 8 influences: the 8 largest kept, rescaled to the same sum"));
    REQUIRE(a.meshes.size() == 1);
    const anim::Mesh& m = a.meshes[0];
    CHECK(m.influences() == 8);
    // Vertex 0: B2 (.01) and B4 (.02) dropped; the others × 0.55 / 0.52 (sum of all / sum kept,
    // in double from the float weights).
    double all = 0, kept = 0;
    for (int b = 0; b < 10; ++b) all += w0[b], kept += (b == 2 || b == 4) ? 0 : w0[b];
    std::map<std::string, double> expected0;
    for (int b = 0; b < 10; ++b)
        if (b != 2 && b != 4) expected0["B" + std::to_string(b)] = w0[b] * (all / kept);
    const auto got0 = influences_of(a, m, 0);
    REQUIRE(got0.size() == 8);
    double got_sum = 0;
    for (const auto& [name, w] : expected0) {
        INFO(name);
        REQUIRE(got0.count(name));
        CHECK(std::abs(got0.at(name) - w) < 1e-7);  // one float rounding of values ≤ 0.11: 7.5e-9
        got_sum += got0.at(name);
    }
    CHECK(std::abs(got_sum - 0.55) < 1e-6);  // the original sum, as the header states
    // Vertices 1 and 2: as given.
    CHECK(influences_of(a, m, 1) == std::map<std::string, double>{{"B3", 0.1f}, {"B4", 0.2f}, {"B5", 0.3f}});
    CHECK(influences_of(a, m, 2) == std::map<std::string, double>{{"B9", 0.75f}});
}

TEST_CASE("assimp quirks: a pivot chain built by hand collapses into its joint", "[assimp][quirks]") {
    // Root > J_$AssimpFbx$_Translation T(0,2,0) > J_$AssimpFbx$_PreRotation Rz(90°) >
    //   J_$AssimpFbx$_Rotation (identity) > J T(0,0,0.5)·S(2,2,2) > Child T(0,1,0)
    // channels (10 ticks/s) on the Translation helper (positions at 0, 1, 2 s) and the Rotation
    // helper (rotations at 0, 0.5, 2 s): J's local transform at each key time of either is
    // Translation(t) · Rz(90°) · Rotation(t) · J's own transform.
    auto s = std::make_unique<aiScene>();
    const glm::dmat4 j_rest = T(0, 0, 0.5) * S(2, 2, 2);
    s->mRootNode = node("Root", glm::dmat4(1.0),
                        {node("J_$AssimpFbx$_Translation", T(0, 2, 0),
                              {node("J_$AssimpFbx$_PreRotation", Rz(90),
                                    {node("J_$AssimpFbx$_Rotation", glm::dmat4(1.0), {node("J", j_rest, {node("Child", T(0, 1, 0))})})})}),
                         node("K_$AssimpFbx$_Translation", T(3, 0, 0), {node("Other", T(0, 0, 1))})});
    const VecKeys positions{{0, {0, 2, 0}}, {10, {1, 2, 0}}, {20, {1, 3, -1}}};
    const QuatKeys rotations{{0, glm::angleAxis(0.0, glm::dvec3(1, 0, 0))},
                             {5, glm::angleAxis(50 * kDegree, glm::dvec3(1, 0, 0))},
                             {20, glm::angleAxis(120 * kDegree, glm::normalize(glm::dvec3(0, 1, 1)))}};
    set_animation(*s, animation("Pivot", 10, 20,
                                {channel("J_$AssimpFbx$_Translation", positions), channel("J_$AssimpFbx$_Rotation", {}, rotations),
                                 channel("K_$AssimpFbx$_Translation", {{0, {3, 0, 0}}, {20, {3, 1, 0}}})}));
    const gltf::Asset a = quatvk::assimp::detail::convert_scene(*s, kScenePath);
    INFO("notes:" << all_notes(a));
    CHECK(a.skeleton.joint_names == std::vector<std::string>{"Root", "J", "Child", "K_$AssimpFbx$_Translation", "Other"});
    CHECK(a.skeleton.parents == std::vector<int>{-1, 0, 1, 0, 3});
    CHECK(has_note(a, "3 FBX pivot helper node(s) ($AssimpFbx$) collapsed into their joints"));
    // K's helper is followed by "Other", not by K: kept as a joint, animated as itself.
    CHECK(has_note(a, "1 FBX pivot helper node(s) not followed by their joint kept as joints, e.g. 'K_$AssimpFbx$_Translation'"));

    // The reference: each helper's keys evaluated as assimp does (lerp, slerp, held outside), in
    // double (float copies of the keys, as the scene holds them).
    auto position = [&](double t) {
        std::vector<std::pair<double, glm::dvec3>> k;
        for (const auto& [tick, v] : positions) k.push_back({tick / 10, glm::dvec3(glm::vec3(v))});
        if (t <= k.front().first) return k.front().second;
        if (t >= k.back().first) return k.back().second;
        std::size_t i = 1;
        while (k[i].first < t) ++i;
        const double u = (t - k[i - 1].first) / (k[i].first - k[i - 1].first);
        return glm::mix(k[i - 1].second, k[i].second, u);
    };
    auto rotation = [&](double t) {
        std::vector<std::pair<double, glm::dquat>> k;
        for (const auto& [tick, q] : rotations) k.push_back({tick / 10, glm::normalize(glm::dquat(glm::quat(q)))});
        if (t <= k.front().first) return k.front().second;
        if (t >= k.back().first) return k.back().second;
        std::size_t i = 1;
        while (k[i].first < t) ++i;
        const double u = (t - k[i - 1].first) / (k[i].first - k[i - 1].first);
        return glm::slerp(k[i - 1].second, k[i].second, u);  // the keys here are < 180° apart
    };
    const int j = joint_named(a, "J"), child = joint_named(a, "Child"), kept = joint_named(a, "K_$AssimpFbx$_Translation");
    REQUIRE(a.clips.size() == 1);
    // J's tracks: keys at the union of the helpers' key times.
    for (const anim::Track& t : a.clips[0].tracks)
        if (t.joint == j) CHECK(t.times == std::vector<float>{0.0f, 0.5f, 1.0f, 2.0f});
    for (double t : {0.0, 0.5, 1.0, 2.0}) {
        const glm::dvec3 tr = position(t);
        const glm::dmat4 local = T(tr.x, tr.y, tr.z) * glm::dmat4(1.0) * Rz(90) * glm::dmat4(glm::mat3_cast(rotation(t))) * j_rest;
        const anim::PoseBatch p = pose_at(a, 0, float(t));
        INFO("t = " << t << " s: J " << str(to_dmat4(p.local[std::size_t(j)])) << " expected " << str(local));
        // Float keys and a float decomposition of the product (entries up to 3): within 1e-5
        // (measured: 4.8e-7).
        CHECK(max_diff(to_dmat4(p.local[std::size_t(j)]), local) < 1e-5);
        CHECK(max_diff(to_dmat4(p.model[std::size_t(child)]), local * T(0, 1, 0)) < 1e-5);
        CHECK(max_diff(to_dmat4(p.model[std::size_t(kept)]), T(3, t / 2, 0)) < 1e-6);
    }
}

TEST_CASE("assimp quirks: bad scenes refused, naming the node, channel or bone", "[assimp][quirks]") {
    using quatvk::assimp::detail::convert_scene;
    const std::string p = kScenePath + ": ";
    SECTION("the rig itself is fine") { CHECK_NOTHROW(convert_scene(*rig(), kScenePath)); }
    SECTION("a null child") {
        auto s = rig();
        delete s->mRootNode->mChildren[1];  // Body: the scene holds a null pointer in its place
        s->mRootNode->mChildren[1] = nullptr;
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "node 'Root' child 1 is missing");
    }
    SECTION("a bone naming no node") {
        auto s = rig();
        s->mMeshes[0]->mBones[1]->mName.Set("Ghost");
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "mesh 0 'Skin' bone 'Ghost' names no node of the scene");
    }
    SECTION("a vertex id out of range") {
        auto s = rig();
        s->mMeshes[0]->mBones[1]->mWeights[1].mVertexId = 3;
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "mesh 0 'Skin' bone 'Knee' weight 1 names vertex 3 (the mesh has 3)");
    }
    SECTION("a NaN key") {
        auto s = rig();
        set_animation(*s, animation("A", 10, 10, {channel("Hip", {{0, {0, 1, 0}}, {10, {std::numeric_limits<double>::quiet_NaN(), 1, 0}}})}));
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "animation 'A' channel 'Hip' position key 1 is not finite (NaN or infinite)");
    }
    SECTION("a zero quaternion key") {
        auto s = rig();
        set_animation(*s, animation("A", 10, 10, {channel("Knee", {}, {{0, glm::dquat(1, 0, 0, 0)}, {10, glm::dquat(0, 0, 0, 0)}})}));
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "animation 'A' channel 'Knee' rotation key 1 has zero length");
    }
    SECTION("non-increasing key times") {
        auto s = rig();
        set_animation(*s, animation("A", 10, 10, {channel("Knee", {}, {{0, glm::dquat(1, 0, 0, 0)}, {10, glm::dquat(1, 0, 0, 0)}, {10, glm::dquat(1, 0, 0, 0)}})}));
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) ==
              p + "animation 'A' channel 'Knee' rotation key 2: time 1.000000 s is not after key 1's (1.000000 s)");
    }
    SECTION("decreasing key times") {
        auto s = rig();
        set_animation(*s, animation("A", 10, 10, {channel("Hip", {{5, {0, 1, 0}}, {2, {0, 1, 0}}})}));
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) ==
              p + "animation 'A' channel 'Hip' position key 1: time 0.200000 s is not after key 0's (0.500000 s)");
    }
    SECTION("a negative ticks per second") {
        auto s = rig();
        set_animation(*s, animation("A", -30, 10, {channel("Hip", {{0, {0, 1, 0}}})}));
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "animation 'A': ticks per second -30.000000 is not a positive number");
    }
    SECTION("a NaN key time") {
        auto s = rig();
        set_animation(*s, animation("A", 10, 10, {channel("Hip", {{std::numeric_limits<double>::quiet_NaN(), {0, 1, 0}}})}));
        const std::string msg = refusal([&] { convert_scene(*s, kScenePath); });
        CHECK(msg.rfind(p + "animation 'A' channel 'Hip' position key 0 is not a finite time (", 0) == 0);
    }
    SECTION("no root node") {
        auto s = rig();
        delete s->mRootNode;
        s->mRootNode = nullptr;
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "the scene has no root node");
    }
    SECTION("a node with two parents") {
        auto s = rig();
        delete s->mRootNode->mChildren[2];  // Prop's place now holds Hip a second time
        s->mRootNode->mChildren[2] = s->mRootNode->mChildren[0];
        const std::string msg = refusal([&] { convert_scene(*s, kScenePath); });
        s->mRootNode->mChildren[2] = nullptr;  // so that the scene deletes Hip once
        CHECK(msg == p + "node 'Hip' is reached twice in the node hierarchy (a cycle or two parents)");
    }
    SECTION("a mesh index out of range") {
        auto s = rig();
        s->mRootNode->mChildren[1]->mMeshes[0] = 5;
        CHECK(refusal([&] { convert_scene(*s, kScenePath); }) == p + "node 'Body' refers to mesh 5, which does not exist (the scene has 1)");
    }
}

TEST_CASE("assimp quirks: FBX unit and axis metadata", "[assimp][quirks]") {
    using quatvk::assimp::detail::convert_scene;
    // The rig, with the root animated (translation, rotation and non-uniform scale keys at 0 and
    // 1 s) so that the keys of a root are seen mapped too, and FBX metadata.
    const glm::dquat root_turn = glm::angleAxis(60 * kDegree, glm::normalize(glm::dvec3(1, 1, 0)));
    auto scene = [&](aiMetadata* meta) {
        auto s = rig();
        s->mMetaData = meta;
        set_animation(*s, animation("Move", 1, 1,
                                    {channel("Root", {{0, {0, 0, 0}}, {1, {1, 2, 3}}}, {{0, glm::dquat(1, 0, 0, 0)}, {1, root_turn}},
                                             {{0, {1, 1, 1}}, {1, {1, 2, 0.5}}}),
                                     channel("Hip", {}, {{0, glm::dquat(1, 0, 0, 0)}})}));
        return s;
    };
    // The file's model-space poses at the key times 0 and 1 s: Root = T·R·S of its keys,
    // Hip = Root·T(0,1,0), Knee = Hip·T(0,−0.5,0).
    auto file_pose = [&](double t, const std::string& joint) {
        const glm::dmat4 root = t == 0 ? glm::dmat4(1.0) : T(1, 2, 3) * glm::dmat4(glm::mat3_cast(glm::dquat(glm::quat(root_turn)))) * S(1, 2, 0.5);
        if (joint == "Root") return root;
        if (joint == "Hip") return root * T(0, 1, 0);
        return root * T(0, 1, 0) * T(0, -0.5, 0);
    };
    auto check_poses = [&](const gltf::Asset& a, const glm::dmat4& C) {
        for (double t : {0.0, 1.0})
            for (const char* name : {"Root", "Hip", "Knee"}) {
                const anim::PoseBatch p = pose_at(a, 0, float(t));
                INFO(name << " at t = " << t << " s");
                // Small values through float (a 60° key and the fold's quaternion product): within
                // 1e-6 (measured: 2.1e-7).
                CHECK(max_diff(to_dmat4(p.model[std::size_t(joint_named(a, name))]), C * file_pose(t, name)) < 1e-6);
            }
    };
    SECTION("UnitScaleFactor 100 (metres): scale 1") {
        aiMetadata* m = fbx_metadata();
        m->Add("UnitScaleFactor", 100.0f);
        const gltf::Asset a = convert_scene(*scene(m), kScenePath);
        CHECK(a.format == "Autodesk FBX Importer");
        CHECK(a.root_transform == glm::mat4(1.0f));
        CHECK(a.skeleton.joint_names.front() == "Root");
        check_poses(a, glm::dmat4(1.0));
    }
    SECTION("UnitScaleFactor 1 (centimetres) as a double: 0.01") {
        aiMetadata* m = fbx_metadata();
        m->Add("UnitScaleFactor", 1.0);
        const gltf::Asset a = convert_scene(*scene(m), kScenePath);
        CHECK(max_diff4(glm::dmat4(a.root_transform), S(0.01, 0.01, 0.01)) < 1e-9);
        check_poses(a, S(0.01, 0.01, 0.01));
    }
    SECTION("UpAxis 2: the Z-up rotation") {
        aiMetadata* m = fbx_metadata();
        m->Add("UnitScaleFactor", 100.0f);
        m->Add("CoordAxis", std::int32_t(0));
        m->Add("CoordAxisSign", std::int32_t(1));
        m->Add("UpAxis", std::int32_t(2));
        m->Add("UpAxisSign", std::int32_t(1));
        m->Add("FrontAxis", std::int32_t(1));
        m->Add("FrontAxisSign", std::int32_t(-1));
        const gltf::Asset a = convert_scene(*scene(m), kScenePath);
        // (right, up, front) = (x, z, −y): Rx(−90°).
        const glm::dmat4 C = rows3({1, 0, 0}, {0, 0, 1}, {0, -1, 0});
        CHECK(max_diff4(glm::dmat4(a.root_transform), C) < 1e-12);
        CHECK(max_diff4(C, Rx(-90)) < 1e-15);
        CHECK(a.skeleton.joint_names.front() == "Root");  // folded into the root: no extra joint
        check_poses(a, C);
    }
    SECTION("a mirror (CoordAxisSign −1): joint 0 'quatvk_root_transform', every index shifted") {
        const gltf::Asset plain = convert_scene(*scene(nullptr), kScenePath);
        // Y up (axes 0, 1, 2), and Z up (axes 0, 2, 1, front −1) with the mirrored x: rows
        // (−1,0,0),(0,1,0),(0,0,1) and (−1,0,0),(0,0,1),(0,−1,0), both of determinant −1.
        struct Axes {
            std::int32_t up, front, front_sign;
            glm::dmat4 C;
        };
        for (const Axes& axes : {Axes{1, 2, 1, rows3({-1, 0, 0}, {0, 1, 0}, {0, 0, 1})}, Axes{2, 1, -1, rows3({-1, 0, 0}, {0, 0, 1}, {0, -1, 0})}}) {
            INFO("UpAxis " << axes.up << ", FrontAxis " << axes.front << " sign " << axes.front_sign);
            aiMetadata* m = fbx_metadata();
            m->Add("UnitScaleFactor", 100.0f);
            m->Add("CoordAxis", std::int32_t(0));
            m->Add("CoordAxisSign", std::int32_t(-1));
            m->Add("UpAxis", axes.up);
            m->Add("UpAxisSign", std::int32_t(1));
            m->Add("FrontAxis", axes.front);
            m->Add("FrontAxisSign", axes.front_sign);
            const gltf::Asset a = convert_scene(*scene(m), kScenePath);
            INFO("notes:" << all_notes(a));
            const glm::dmat4& C = axes.C;
            CHECK(max_diff4(glm::dmat4(a.root_transform), C) < 1e-12);
            REQUIRE(a.skeleton.joint_count() == plain.skeleton.joint_count() + 1);
            CHECK(a.skeleton.joint_names.front() == "quatvk_root_transform");
            CHECK(a.skeleton.parents.front() == -1);
            const anim::Transform& r = a.skeleton.rest_pose.front();
            CHECK(r.scale.x * r.scale.y * r.scale.z < 0);  // a negative scale
            CHECK(max_diff(to_dmat4(r), C) < 1e-6);
            CHECK(has_note(a, "the root transform (a mirror) is joint 0, 'quatvk_root_transform'"));
            for (std::size_t j = 0; j < plain.skeleton.joint_count(); ++j) {
                CHECK(a.skeleton.joint_names[j + 1] == plain.skeleton.joint_names[j]);
                CHECK(a.skeleton.parents[j + 1] == plain.skeleton.parents[j] + 1);
                CHECK(a.node_of_joint[j + 1] == plain.node_of_joint[j]);
            }
            CHECK(a.node_of_joint.front() == -1);
            REQUIRE(a.joint_of_node.size() == plain.joint_of_node.size());
            for (std::size_t n = 0; n < a.joint_of_node.size(); ++n) CHECK(a.joint_of_node[n] == plain.joint_of_node[n] + 1);
            // Tracks: Root's and Hip's joints moved up by one.
            REQUIRE(a.clips.size() == 1);
            REQUIRE(a.clips[0].tracks.size() == plain.clips[0].tracks.size());
            for (std::size_t t = 0; t < a.clips[0].tracks.size(); ++t) CHECK(a.clips[0].tracks[t].joint == plain.clips[0].tracks[t].joint + 1);
            CHECK(a.clips[0].tracks.front().joint == joint_named(a, "Root"));
            // The mesh's joints and node joint moved up by one.
            REQUIRE(a.meshes.size() == 1);
            CHECK(a.meshes[0].node_joint == plain.meshes[0].node_joint + 1);
            for (std::size_t v = 0; v < a.meshes[0].vertex_count(); ++v) {
                CHECK(a.meshes[0].joints[v] == plain.meshes[0].joints[v] + glm::uvec4(1));
                CHECK(influences_of(a, a.meshes[0], v) == influences_of(plain, plain.meshes[0], v));
            }
            check_poses(a, C);
        }
    }
    SECTION("invalid axes and units refused") {
        auto refused = [&](std::initializer_list<std::pair<const char*, std::int32_t>> axes, float unit) {
            aiMetadata* m = fbx_metadata();
            m->Add("UnitScaleFactor", unit);
            for (const auto& [key, value] : axes) m->Add(key, value);
            auto s = scene(m);
            return refusal([&] { convert_scene(*s, kScenePath); });
        };
        const std::string p = kScenePath + ": ";
        CHECK(refused({{"UpAxis", 3}}, 1) == p + "metadata UpAxis 3 is not 0, 1 or 2");
        CHECK(refused({{"CoordAxis", -1}}, 1) == p + "metadata CoordAxis -1 is not 0, 1 or 2");
        CHECK(refused({{"UpAxis", 1}, {"UpAxisSign", 0}}, 1) == p + "metadata UpAxisSign 0 is not 1 or -1");
        CHECK(refused({{"CoordAxis", 0}, {"UpAxis", 0}, {"FrontAxis", 2}}, 1) ==
              p + "metadata CoordAxis, UpAxis and FrontAxis (0, 0, 2) are not three different axes");
        CHECK(refused({}, -1) == p + "metadata UnitScaleFactor -1.000000 is not a positive number");
        CHECK(refused({}, 0) == p + "metadata UnitScaleFactor 0.000000 is not a positive number");
    }
}

// =============================================================================================
// 3. Malformed files through quatvk::assimp::load
// =============================================================================================

namespace {

// The message load() gives `path`, checked to be one line that starts with the path.
std::string load_refusal(const fs::path& path) {
    const std::string msg = refusal([&] { quatvk::assimp::load(path.string()); });
    INFO(msg);
    CHECK(msg.rfind(path.string() + ": ", 0) == 0);
    CHECK(msg.find('\n') == std::string::npos);
    return msg;
}

}  // namespace

TEST_CASE("assimp quirks: malformed files refused in one line naming the problem", "[assimp][quirks]") {
    const Scratch scratch("malformed");
    const fs::path& dir = scratch.dir;
    const std::string valid = "0 0 0 0 0 0 0 0 0";
    SECTION("a BVH frame line with 10 values where 9 are declared") {
        // Lines 1-18 are the hierarchy, "Frames:" and "Frame Time:": frame 0 is line 19.
        const fs::path f = files::bvh_with_values(dir, "ten.bvh", {valid, "0 1 0 5 10 15 -5 20 10 7", valid});
        CHECK(load_refusal(f) == f.string() + ": line 20 (frame 1) has 10 values, but the CHANNELS declare 9");
    }
    SECTION("a BVH frame line with 10 values, the last one") {
        const fs::path f = files::bvh_with_values(dir, "ten_last.bvh", {valid, "0 1 0 5 10 15 -5 20 10 7"});
        CHECK(load_refusal(f) == f.string() + ": line 20 (frame 1) has 10 values, but the CHANNELS declare 9");
    }
    SECTION("a BVH frame line with 8 values") {
        const fs::path f = files::bvh_with_values(dir, "eight.bvh", {"0 1 0 5 10 15 -5 20", valid});
        CHECK(load_refusal(f) == f.string() + ": line 19 (frame 0) has 8 values, but the CHANNELS declare 9");
    }
    SECTION("a BVH with nan") {
        const fs::path f = files::bvh_with_values(dir, "nan.bvh", {valid, valid, "0 2 0 10 nan 30 -10 40 20"});
        CHECK(load_refusal(f) == f.string() + ": line 21: frame 2 value 4 'nan' is not a finite number");
    }
    SECTION("fewer BVH frame lines than Frames: declares") {
        // "Frames: 3" (one a line given) and two frame lines: the third is blank.
        const fs::path f = files::bvh_with_values(dir, "short.bvh", {valid, valid, ""});
        CHECK(load_refusal(f) == f.string() + ": the file declares 3 frames (Frames:) but has 2 frame lines");
    }
    SECTION("a Collada skin naming a missing weights source") {
        const fs::path f = files::collada_missing_skin_source(dir);
        CHECK(load_refusal(f) == f.string() + ": assimp cannot read it: Unable to resolve library reference \"skin-weights\".");
    }
    SECTION("a missing file") {
        const fs::path f = dir / "no_such_file.fbx";
        fs::remove(f);
        CHECK(load_refusal(f) == f.string() + ": cannot open the file");
    }
    SECTION("a truncated binary FBX") {
        const fs::path source = fs::path(models_dir) / "FBX" / "huesitos.fbx";
        if (models_dir.empty() || !fs::exists(source)) {
            WARN("SKIPPED: the assimp test models (Debian package assimp-testmodels, " << source.string() << ") are absent");
            return;
        }
        const fs::path f = files::fbx_truncated(dir, source);
        // assimp's own error, quoted (assimp_files.hpp: the tokenizer stops at the cut).
        CHECK(load_refusal(f) == f.string() + ": assimp cannot read it: FBX-Tokenize (offset 0x328a) block offset is out of range");
    }
}
