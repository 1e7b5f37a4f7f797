// libFuzzer harness: what quatvk does with assimp's output. The bytes do not go to assimp (whose
// parsers are assimp's to fuzz): they describe an aiScene, built here in memory as assimp's
// importers leave one, which convert_scene (src/import/assimp/convert.hpp) turns into a
// gltf::Asset; then what a user does with a loaded model, as fuzz_gltf.cpp: build the animation
// set, sample it on the CPU, and skin and morph every mesh at that pose (LBS and DQS). Every
// failure must be a quatvk::Error with a one-line message; anything else (a crash, a sanitizer
// report, another exception, a hang) is a bug.
//
// The bytes, read in this order (past the end every byte reads 0; counts are bounded so that an
// input runs in well under a millisecond):
//   flags      bit 0: hostile (then each object reads a faults byte: null arrays with counts,
//              null entries, a node reached twice, no root node, ...)
//   format     below 8: SourceAsset_Format none, "Autodesk FBX Importer", "BVH Importer",
//              "Collada Importer", "DirectX XFile Importer", "Valve SMD Importer", "glTF2
//              Importer", "FBX"
//   metadata   count below 8, each: key below 8 (UnitScaleFactor, UpAxis, UpAxisSign, FrontAxis,
//              FrontAxisSign, CoordAxis, CoordAxisSign, OriginalUnitScaleFactor), type below 6
//              (int32, float, double, aiString, bool, uint64), value
//   meshes     count below 4, each: [faults] name, attributes (bit 0 normals, 1 tangents and
//              bitangents, 2 texcoords, 3 primitive types from the next byte), vertices below 17
//              (positions, then normals, tangents, bitangents, texcoords), faces below 17 (size
//              from {3,3,3,3,1,2,4,0}, indices), bones below 7 ([faults] name, offset transform,
//              weights below 13: vertex, weight), anim meshes below 4 ([faults] vertex count
//              mode, attributes, positions, normals, weight)
//   nodes      count 1 + below 24, each: name, parent below i (i > 0), transform, mesh
//              references below 3 (index each); [hostile: graph faults]
//   animations count below 4, each: [faults] name, ticks per second (table or raw), channels
//              below 9 ([faults] node name, pre and post state, position keys below 7, rotation
//              keys below 7, scaling keys below 7: time and value each), morph channels below 3
//              ([faults] name, keys below 6: time, values below 5: target and weight), vertex
//              animation channels below 2 (no keys)
// A name is one byte: a base (low 4 bits: Hips, Chest, Neck, Head, LeftArm, LeftHand, RightLeg,
// RightFoot, Armature, Body, "", RootNode, EndSite_Head, Bone.001, bytes with a line break, Hips
// with a bare marker) and an FBX pivot part (high 4 bits: none, or "_$AssimpFbx$_" + Translation,
// RotationOffset, RotationPivot, PreRotation, Rotation, PostRotation, RotationPivotInverse,
// ScalingOffset, ScalingPivot, Scaling, ScalingPivotInverse, GeometricTranslation,
// GeometricRotation, GeometricScaling, nothing). A number is one byte: 0-200 → (b - 100) / 20, or
// a special (NaN, ±inf, ±1e30, 1e-30, FLT_MAX, -0, 1e-7, 100, 0.01, ±sqrt(1/2)), or 255 and a raw
// little-endian float. A key time is one byte b after the key before: 0 the same time, 1 one tick
// earlier, 2 NaN, 3 1e300 ticks, else b - 3 ticks later (the first key: at b - 4 ticks).
// The seeds in tests/fuzz/corpus/assimp mirror real files: a BVH chain, an FBX skin with pivot
// helpers and unit metadata, a Collada scene with a morph target (tests/fuzz/run.sh lists them).
// Regressions (tests/fuzz/regressions/assimp): root-transform-overflow.bin, an FBX
// UnitScaleFactor of 1e30 that took a translation key past float's range after Clip::build had
// checked it (convert_scene returned a clip with an infinite key).
#include "fuzz_asset.hpp"
#include "import/assimp/convert.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>
#include <quatvk/mesh.hpp>
#include <quatvk/rotation.hpp>

#include <assimp/anim.h>
#include <assimp/mesh.h>
#include <assimp/metadata.h>
#include <assimp/scene.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace {

class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    unsigned u8() { return at_ < size_ ? data_[at_++] : 0u; }
    unsigned below(unsigned n) { return u8() % n; }
    bool hostile = false;
    // A faults byte where the input is hostile, else none.
    unsigned faults() { return hostile ? u8() : 0u; }

    float raw_float() {
        std::uint32_t bits = 0;
        for (int i = 0; i < 4; ++i) bits |= std::uint32_t(u8()) << (8 * i);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }

    float number() {
        const unsigned b = u8();
        if (b <= 200) return float(int(b) - 100) / 20.0f;
        switch (b) {
            case 201: return std::numeric_limits<float>::quiet_NaN();
            case 202: return std::numeric_limits<float>::infinity();
            case 203: return -std::numeric_limits<float>::infinity();
            case 204: return 1e30f;
            case 205: return -1e30f;
            case 206: return 1e-30f;
            case 207: return FLT_MAX;
            case 208: return -0.0f;
            case 209: return 1e-7f;
            case 210: return 100.0f;
            case 211: return 0.01f;
            case 212: return 0.70710678f;
            case 213: return -0.70710678f;
            default: return raw_float();  // 255 (and the unassigned 214-254)
        }
    }

    // Key times in ticks: mostly increasing, sometimes not, sometimes not finite.
    double time(double before, bool first) {
        const unsigned b = u8();
        switch (b) {
            case 0: return before;
            case 1: return before - 1;
            case 2: return std::numeric_limits<double>::quiet_NaN();
            case 3: return 1e300;
        }
        return first ? double(b - 4) : before + double(b - 3);
    }

private:
    const std::uint8_t* data_;
    std::size_t size_, at_ = 0;
};

std::string name_of(unsigned b) {
    static const char* const bases[16] = {"Hips",     "Chest", "Neck", "Head",     "LeftArm",      "LeftHand", "RightLeg",   "RightFoot",
                                          "Armature", "Body",  "",     "RootNode", "EndSite_Head", "Bone.001", "a\nb\x01\xff", "Hips_$AssimpFbx$_"};
    static const char* const parts[16] = {nullptr,         "Translation",         "RotationOffset",       "RotationPivot",
                                          "PreRotation",   "Rotation",            "PostRotation",         "RotationPivotInverse",
                                          "ScalingOffset", "ScalingPivot",        "Scaling",              "ScalingPivotInverse",
                                          "GeometricTranslation", "GeometricRotation", "GeometricScaling", ""};
    std::string name = bases[b & 15];
    if (parts[b >> 4]) name += std::string(quatvk::assimp::detail::kPivotMarker) + parts[b >> 4];
    return name;
}

aiString ai_string(const std::string& s) {
    aiString out;
    out.Set(s);
    return out;
}

aiVector3D vec3(Bytes& in) {
    const float x = in.number(), y = in.number(), z = in.number();
    return {x, y, z};
}

aiMatrix4x4 transform(Bytes& in) {
    aiMatrix4x4 m;  // identity
    switch (in.below(6)) {
        case 0: break;
        case 1: aiMatrix4x4::Translation(vec3(in), m); break;
        case 2: {  // T · R · S, the quaternion as read (not normalized)
            const aiVector3D t = vec3(in);
            const float x = in.number(), y = in.number(), z = in.number(), w = in.number();
            const aiVector3D s = vec3(in);
            m = aiMatrix4x4(s, aiQuaternion(w, x, y, z), t);
            break;
        }
        case 3:
            for (unsigned r = 0; r < 4; ++r)
                for (unsigned c = 0; c < 4; ++c) m[r][c] = in.number();
            break;
        case 4: {  // about one axis (FBX's pre-rotations, BVH's channels)
            const unsigned axis = in.below(3);
            const float angle = in.number();
            if (axis == 0) aiMatrix4x4::RotationX(angle, m);
            else if (axis == 1) aiMatrix4x4::RotationY(angle, m);
            else aiMatrix4x4::RotationZ(angle, m);
            break;
        }
        case 5: {
            const float s = in.number();
            aiMatrix4x4::Scaling(aiVector3D(s, s, s), m);
            break;
        }
    }
    return m;
}

// What the harness allocated, freed by it (not by ~aiScene, which a node reached twice or a
// missing array would confuse): the objects' own destructors free what they hold.
struct Built {
    std::unique_ptr<aiScene> scene;
    std::vector<aiNode*> nodes;
    std::vector<aiMesh*> meshes;
    std::vector<aiAnimation*> animations;
    aiMetadata* metadata = nullptr;

    Built() : scene(std::make_unique<aiScene>()) {}
    Built(const Built&) = delete;
    Built& operator=(const Built&) = delete;
    ~Built() {
        for (aiNode* n : nodes) {  // children lists are the harness's, not the nodes'
            delete[] n->mChildren;
            n->mChildren = nullptr;
            n->mNumChildren = 0;
            delete n;
        }
        for (aiMesh* m : meshes) delete m;
        for (aiAnimation* a : animations) delete a;
        delete metadata;
        delete[] scene->mMeshes;
        delete[] scene->mAnimations;
        scene->mRootNode = nullptr;
        scene->mMeshes = nullptr;
        scene->mNumMeshes = 0;
        scene->mAnimations = nullptr;
        scene->mNumAnimations = 0;
        scene->mMetaData = nullptr;
    }
};

void read_metadata(Bytes& in, Built& b) {
    static const char* const formats[8] = {nullptr,          "Autodesk FBX Importer",  "BVH Importer",  "Collada Importer",
                                           "DirectX XFile Importer", "Valve SMD Importer", "glTF2 Importer", "FBX"};
    static const char* const keys[8] = {"UnitScaleFactor", "UpAxis",    "UpAxisSign",    "FrontAxis",
                                        "FrontAxisSign",   "CoordAxis", "CoordAxisSign", "OriginalUnitScaleFactor"};
    static const std::int32_t ints[8] = {0, 1, 2, 3, -1, -2, 100, std::numeric_limits<std::int32_t>::min()};
    const char* format = formats[in.below(8)];
    const unsigned count = in.below(8);
    if (!format && !count) return;
    b.metadata = aiMetadata::Alloc(count + (format ? 1 : 0));
    unsigned at = 0;
    if (format) b.metadata->Set(at++, "SourceAsset_Format", ai_string(format));
    for (unsigned i = 0; i < count; ++i) {  // each index set once: Set() of another type in place overflows
        const std::string key = keys[in.below(8)];
        switch (in.below(6)) {
            case 0: b.metadata->Set(at++, key, ints[in.below(8)]); break;
            case 1: b.metadata->Set(at++, key, in.number()); break;
            case 2: b.metadata->Set(at++, key, double(in.number())); break;
            case 3: b.metadata->Set(at++, key, ai_string(name_of(in.u8()))); break;
            case 4: b.metadata->Set(at++, key, bool(in.u8() & 1)); break;
            default: b.metadata->Set(at++, key, std::uint64_t(in.u8())); break;
        }
    }
    b.scene->mMetaData = b.metadata;
}

// A vertex index: mostly one of the mesh's, sometimes just past it or far out of range.
unsigned vertex_index(Bytes& in, unsigned vertices) {
    const unsigned b = in.u8();
    if (b < 250) return vertices ? b % vertices : 0;
    return b == 250 ? vertices : std::numeric_limits<unsigned>::max() - (b - 251);
}

aiVector3D* vec3s(Bytes& in, unsigned count) {
    if (!count) return nullptr;
    auto* v = new aiVector3D[count];
    for (unsigned i = 0; i < count; ++i) v[i] = vec3(in);
    return v;
}

aiMesh* read_mesh(Bytes& in) {
    const unsigned faults = in.faults();
    if (faults & 1) return nullptr;  // a null entry in the scene's list
    auto* m = new aiMesh();
    m->mName = ai_string(name_of(in.u8()));
    const unsigned attributes = in.u8();
    const unsigned vertices = in.below(17);
    m->mNumVertices = vertices;
    m->mPrimitiveTypes = (attributes & 8) ? in.u8() & 15 : aiPrimitiveType_TRIANGLE;
    m->mVertices = (faults & 2) ? nullptr : vec3s(in, vertices);
    if (attributes & 1) m->mNormals = vec3s(in, vertices);
    if (attributes & 2) {
        m->mTangents = vec3s(in, vertices);
        m->mBitangents = vec3s(in, vertices);
    }
    if ((attributes & 4) && vertices) {
        m->mNumUVComponents[0] = 2;
        m->mTextureCoords[0] = new aiVector3D[vertices];
        for (unsigned v = 0; v < vertices; ++v) {
            const float s = in.number(), t = in.number();
            m->mTextureCoords[0][v] = aiVector3D(s, t, 0);
        }
    }
    static const unsigned face_sizes[8] = {3, 3, 3, 3, 1, 2, 4, 0};
    m->mNumFaces = in.below(17);
    if (m->mNumFaces && !(faults & 4)) {
        m->mFaces = new aiFace[m->mNumFaces];
        for (unsigned f = 0; f < m->mNumFaces; ++f) {
            aiFace& face = m->mFaces[f];
            face.mNumIndices = face_sizes[in.below(8)];
            if (face.mNumIndices && !(faults & 8)) {
                face.mIndices = new unsigned[face.mNumIndices];
                for (unsigned k = 0; k < face.mNumIndices; ++k) face.mIndices[k] = vertex_index(in, vertices);
            }
        }
    }
    m->mNumBones = in.below(7);
    if (m->mNumBones && !(faults & 16)) {
        m->mBones = new aiBone*[m->mNumBones];
        for (unsigned i = 0; i < m->mNumBones; ++i) {
            const unsigned bone_faults = in.faults();
            if (bone_faults & 1) {
                m->mBones[i] = nullptr;
                continue;
            }
            auto* bone = m->mBones[i] = new aiBone();
            bone->mName = ai_string(name_of(in.u8()));
            bone->mOffsetMatrix = transform(in);
            bone->mNumWeights = in.below(13);
            if (bone->mNumWeights && !(bone_faults & 2)) {
                bone->mWeights = new aiVertexWeight[bone->mNumWeights];
                for (unsigned k = 0; k < bone->mNumWeights; ++k) {
                    bone->mWeights[k].mVertexId = vertex_index(in, vertices);
                    bone->mWeights[k].mWeight = in.number();
                }
            }
        }
    }
    m->mNumAnimMeshes = in.below(4);
    if (m->mNumAnimMeshes && !(faults & 32)) {
        m->mAnimMeshes = new aiAnimMesh*[m->mNumAnimMeshes];
        for (unsigned i = 0; i < m->mNumAnimMeshes; ++i) {
            const unsigned mode = in.below(8);  // 0: a null entry (hostile only), 1: one vertex more than the mesh
            if (mode == 0 && in.hostile) {
                m->mAnimMeshes[i] = nullptr;
                continue;
            }
            auto* am = m->mAnimMeshes[i] = new aiAnimMesh();
            am->mName = ai_string(name_of(in.u8()));
            am->mNumVertices = mode == 1 ? vertices + 1 : vertices;
            const unsigned which = in.u8();
            if (which & 1) am->mVertices = vec3s(in, am->mNumVertices);
            if (which & 2) am->mNormals = vec3s(in, am->mNumVertices);
            am->mWeight = in.number();
        }
    }
    return m;
}

void read_nodes(Bytes& in, Built& b, unsigned meshes) {
    const unsigned count = 1 + in.below(24);
    std::vector<std::vector<aiNode*>> children(count);
    std::vector<unsigned> parent(count, 0);
    for (unsigned i = 0; i < count; ++i) {
        auto* n = new aiNode();
        b.nodes.push_back(n);
        n->mName = ai_string(name_of(in.u8()));
        if (i) parent[i] = in.below(i);
        n->mTransformation = transform(in);
        n->mNumMeshes = in.below(3);
        if (n->mNumMeshes) {
            n->mMeshes = new unsigned[n->mNumMeshes];
            for (unsigned k = 0; k < n->mNumMeshes; ++k) {
                const unsigned x = in.u8();
                n->mMeshes[k] = x < 250 ? (meshes ? x % meshes : 0) : meshes + (x - 250);
            }
        }
        if (i) children[parent[i]].push_back(n);
    }
    const unsigned faults = in.faults();
    if (faults & 1) children[in.below(count)].push_back(b.nodes[in.below(count)]);  // a cycle or a second parent
    if (faults & 2) children[in.below(count)].push_back(nullptr);
    for (unsigned i = 0; i < count; ++i) {
        aiNode* n = b.nodes[i];
        if (i) n->mParent = b.nodes[parent[i]];
        if (children[i].empty()) continue;
        n->mNumChildren = unsigned(children[i].size());
        n->mChildren = new aiNode*[n->mNumChildren];
        std::copy(children[i].begin(), children[i].end(), n->mChildren);
    }
    if (faults & 4) {  // a count without its list
        aiNode* n = b.nodes[in.below(count)];
        delete[] n->mChildren;
        n->mChildren = nullptr;
        n->mNumChildren = 1 + in.below(3);
    }
    if (faults & 8) {  // mesh references without their list
        aiNode* n = b.nodes[in.below(count)];
        delete[] n->mMeshes;
        n->mMeshes = nullptr;
        n->mNumMeshes = 1;
    }
    b.scene->mRootNode = (faults & 16) ? nullptr : b.nodes[0];
}

template <class Key, class Value>
Key* keys(Bytes& in, unsigned count, bool null, Value (*value)(Bytes&)) {
    if (!count || null) return nullptr;
    auto* k = new Key[count];
    double t = 0;
    for (unsigned i = 0; i < count; ++i) {
        t = in.time(t, i == 0);
        k[i].mTime = t;
        k[i].mValue = value(in);
    }
    return k;
}

aiQuaternion quaternion(Bytes& in) {
    const float x = in.number(), y = in.number(), z = in.number(), w = in.number();
    return aiQuaternion(w, x, y, z);
}

aiAnimation* read_animation(Bytes& in) {
    const unsigned faults = in.faults();
    if (faults & 1) return nullptr;
    auto* a = new aiAnimation();
    a->mName = ai_string(name_of(in.u8()));
    static const double ticks[16] = {0, 1, 24, 25, 30, 1000, 4800, 46186158000.0, -1, -0.0, 1e-300, 120,
                                     std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 60,
                                     1 / 0.0333333};  // (BVH: 1 / Frame Time)
    const unsigned t = in.below(17);
    a->mTicksPerSecond = t < 16 ? ticks[t] : double(in.raw_float());
    static const aiAnimBehaviour states[8] = {aiAnimBehaviour_DEFAULT, aiAnimBehaviour_DEFAULT, aiAnimBehaviour_DEFAULT,
                                              aiAnimBehaviour_CONSTANT, aiAnimBehaviour_CONSTANT, aiAnimBehaviour_LINEAR,
                                              aiAnimBehaviour_REPEAT, aiAnimBehaviour(7)};
    a->mNumChannels = in.below(9);
    if (a->mNumChannels && !(faults & 2)) {
        a->mChannels = new aiNodeAnim*[a->mNumChannels];
        for (unsigned c = 0; c < a->mNumChannels; ++c) {
            const unsigned cf = in.faults();
            if (cf & 1) {
                a->mChannels[c] = nullptr;
                continue;
            }
            auto* ch = a->mChannels[c] = new aiNodeAnim();
            ch->mNodeName = ai_string(name_of(in.u8()));
            ch->mPreState = states[in.below(8)];
            ch->mPostState = states[in.below(8)];
            ch->mNumPositionKeys = in.below(7);
            ch->mPositionKeys = keys<aiVectorKey>(in, ch->mNumPositionKeys, cf & 2, &vec3);
            ch->mNumRotationKeys = in.below(7);
            ch->mRotationKeys = keys<aiQuatKey>(in, ch->mNumRotationKeys, cf & 4, &quaternion);
            ch->mNumScalingKeys = in.below(7);
            ch->mScalingKeys = keys<aiVectorKey>(in, ch->mNumScalingKeys, cf & 8, &vec3);
        }
    }
    a->mNumMorphMeshChannels = in.below(3);
    if (a->mNumMorphMeshChannels && !(faults & 4)) {
        a->mMorphMeshChannels = new aiMeshMorphAnim*[a->mNumMorphMeshChannels];
        for (unsigned c = 0; c < a->mNumMorphMeshChannels; ++c) {
            const unsigned mf = in.faults();
            if (mf & 1) {
                a->mMorphMeshChannels[c] = nullptr;
                continue;
            }
            auto* m = a->mMorphMeshChannels[c] = new aiMeshMorphAnim();
            m->mName = ai_string(name_of(in.u8()));
            m->mNumKeys = in.below(6);
            if (!m->mNumKeys || (mf & 2)) continue;
            m->mKeys = new aiMeshMorphKey[m->mNumKeys];
            double time = 0;
            for (unsigned k = 0; k < m->mNumKeys; ++k) {
                aiMeshMorphKey& key = m->mKeys[k];
                key.mTime = time = in.time(time, k == 0);
                key.mNumValuesAndWeights = in.below(5);
                if (!key.mNumValuesAndWeights || (mf & 4)) continue;  // (~aiMeshMorphKey frees both or neither)
                key.mValues = new unsigned[key.mNumValuesAndWeights];
                key.mWeights = new double[key.mNumValuesAndWeights];
                for (unsigned v = 0; v < key.mNumValuesAndWeights; ++v) {
                    const unsigned x = in.u8();
                    key.mValues[v] = x < 250 ? x % 4 : std::numeric_limits<unsigned>::max() - (x - 250);
                    key.mWeights[v] = in.number();
                }
            }
        }
    }
    a->mNumMeshChannels = in.below(2);  // vertex animation: ignored, with a note
    if (a->mNumMeshChannels) {
        a->mMeshChannels = new aiMeshAnim*[a->mNumMeshChannels];
        for (unsigned c = 0; c < a->mNumMeshChannels; ++c) {
            a->mMeshChannels[c] = new aiMeshAnim();
            a->mMeshChannels[c]->mName = ai_string(name_of(in.u8()));
        }
    }
    return a;
}

void build(Bytes& in, Built& b) {
    in.hostile = in.u8() & 1;
    read_metadata(in, b);
    const unsigned meshes = in.below(4);
    for (unsigned i = 0; i < meshes; ++i) b.meshes.push_back(read_mesh(in));
    read_nodes(in, b, meshes);
    const unsigned animations = in.below(4);
    for (unsigned i = 0; i < animations; ++i) b.animations.push_back(read_animation(in));
    const unsigned faults = in.faults();
    b.scene->mNumMeshes = meshes;
    if (meshes && !(faults & 1)) {
        b.scene->mMeshes = new aiMesh*[meshes];
        std::copy(b.meshes.begin(), b.meshes.end(), b.scene->mMeshes);
    }
    b.scene->mNumAnimations = animations;
    if (animations && !(faults & 2)) {
        b.scene->mAnimations = new aiAnimation*[animations];
        std::copy(b.animations.begin(), b.animations.end(), b.scene->mAnimations);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quatvk;
    Bytes in(data, size);
    Built built;
    build(in, built);
    try {
        const gltf::Asset asset = assimp::detail::convert_scene(*built.scene, "fuzz.fbx");
        // What convert_scene returns is what the library accepts as it is: a skeleton that
        // validates and clips that Clip::build takes back (convert_scene changes them after
        // building them: the FBX root transform). A refusal here is a bug, not an Error.
        try {
            asset.skeleton.validate();
            for (const anim::Clip& c : asset.clips) (void)anim::Clip::build(c.name, c.tracks, asset.skeleton.joint_count(), c.weight_tracks);
        } catch (const Error&) {
            __builtin_trap();
        }
        fuzz::use_asset(asset);
    } catch (const Error& e) {
        if (std::strchr(e.what(), '\n')) __builtin_trap();  // messages are one line
    }
    return 0;
}
