// What pipelines ship: the shared skinned models through gltfpack (quantized by default,
// meshopt-compressed with -c, with filters with -cc, 16-bit animation with -kn -ar 16 -at 16
// -as 16), imported and checked against the uncompressed quantized file (bit for bit, or within
// a measured bound) and against the float original (within the quantization step). Skipped, with
// the reason, where ../shared or gltfpack is absent.
#include "import/gltfpack_files.hpp"

#include <quatvk/gltf.hpp>
#include <quatvk/rotation.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

namespace gltf = quatvk::gltf;
namespace anim = quatvk::anim;
using quatvk::test::gltfpack_file;
using quatvk::test::shared_model;

namespace {

const char* const skinned_models[] = {"CesiumMan", "RiggedFigure"};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every clip's times sampled by the CPU reference: local transforms and model matrices.
anim::PoseBatch sample_all(const gltf::Asset& asset, int samples_per_clip) {
    anim::AnimationSet set{{asset.skeleton}, asset.clips};
    std::vector<anim::Instance> in;
    for (std::uint32_t c = 0; c < asset.clips.size(); ++c) {
        const anim::Clip& clip = asset.clips[c];
        for (int k = 0; k < samples_per_clip; ++k) {
            const float t = clip.start_time + (clip.end_time - clip.start_time) * float(k) / float(samples_per_clip - 1);
            in.push_back({0, c, t, anim::WrapMode::clamp});
        }
    }
    return anim::sample_cpu(set, in);
}

double rotation_angle(const glm::quat& a, const glm::quat& b) {
    return quatvk::angle_between(quatvk::Quat<double>{a.x, a.y, a.z, a.w}, quatvk::Quat<double>{b.x, b.y, b.z, b.w});
}

// A packed file's mesh in the float file's bind space. gltfpack stores positions as integers and
// folds the dequantization D into the inverse bind matrices (IBM' = IBM · D), which skinning
// applies as the spec says; in the bind pose, where each joint's model matrix is its original
// IBM's inverse, every joint's skinning matrix is that same D. D is found per joint (joints
// matched by name) and must agree across joints; the vertices are D · p'.
struct Dequantized {
    std::vector<glm::dvec3> points;
    double unit = 0;          // the length of one stored unit in bind space (D's column length)
    double disagreement = 0;  // largest difference between two joints' D
};
Dequantized dequantize(const gltf::Asset& original, const gltf::Asset& packed) {
    Dequantized out;
    bool first = true;
    glm::dmat4 d0(1.0);
    for (std::size_t jb = 0; jb < packed.skeleton.joint_count(); ++jb) {
        const std::string& name = packed.skeleton.joint_names[jb];
        const auto& names = original.skeleton.joint_names;
        const auto it = std::find(names.begin(), names.end(), name);
        if (name.empty() || it == names.end()) continue;
        const glm::dmat4 ibm_a(original.skeleton.inverse_bind[std::size_t(it - names.begin())]);
        const glm::dmat4 ibm_b(packed.skeleton.inverse_bind[jb]);
        if (ibm_a == glm::dmat4(1.0)) continue;  // not a joint of the skin
        const glm::dmat4 d = glm::inverse(ibm_a) * ibm_b;
        if (first) d0 = d, first = false;
        for (int c = 0; c < 4; ++c)
            out.disagreement = std::max(out.disagreement, glm::length(d[c] - d0[c]) / glm::length(d0[c]));
    }
    REQUIRE_FALSE(first);
    for (int c = 0; c < 3; ++c) out.unit = std::max(out.unit, glm::length(glm::dvec3(d0[c])));
    for (const auto& m : packed.meshes)
        for (const glm::vec3& p : m.positions) out.points.push_back(glm::dvec3(d0 * glm::dvec4(glm::dvec3(p), 1.0)));
    return out;
}

double nearest(const glm::dvec3& p, const std::vector<glm::dvec3>& set) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : set) best = std::min(best, glm::length(p - q));
    return best;
}

}  // namespace

TEST_CASE("gltfpack -c: meshopt decoding is lossless, the file imports and samples bit for bit as the uncompressed one",
          "[import][pipeline]") {
    for (const char* model : skinned_models) {
        INFO(model);
        const std::string plain = gltfpack_file(model, "default"), compressed = gltfpack_file(model, "c");
        if (plain.empty() || compressed.empty()) return;
        const gltf::Asset a = gltf::load(plain), b = gltf::load(compressed);
        CHECK(b.encodings.meshopt_views.count("ATTRIBUTES") == 1);
        CHECK(b.encodings.meshopt_views.count("TRIANGLES") == 1);
        CHECK(b.encodings.quantized == a.encodings.quantized);
        // The skeleton: rest pose and inverse bind matrices (both compressed views in the -c file).
        REQUIRE(a.skeleton.joint_count() == b.skeleton.joint_count());
        CHECK(a.skeleton.parents == b.skeleton.parents);
        CHECK(same_bits(a.skeleton.inverse_bind, b.skeleton.inverse_bind));
        // The clips: key times and values.
        REQUIRE(a.clips.size() == b.clips.size());
        for (std::size_t c = 0; c < a.clips.size(); ++c) {
            REQUIRE(a.clips[c].tracks.size() == b.clips[c].tracks.size());
            for (std::size_t t = 0; t < a.clips[c].tracks.size(); ++t) {
                CHECK(same_bits(a.clips[c].tracks[t].times, b.clips[c].tracks[t].times));
                CHECK(same_bits(a.clips[c].tracks[t].values, b.clips[c].tracks[t].values));
            }
        }
        // The mesh: every vertex attribute; triangles the same (the index codec keeps them in order
        // and may start a triangle at another corner, keeping its winding).
        REQUIRE(a.meshes.size() == b.meshes.size());
        for (std::size_t m = 0; m < a.meshes.size(); ++m) {
            const auto &ma = a.meshes[m], &mb = b.meshes[m];
            CHECK(same_bits(ma.positions, mb.positions));
            CHECK(same_bits(ma.normals, mb.normals));
            CHECK(same_bits(ma.texcoords, mb.texcoords));
            CHECK(same_bits(ma.joints, mb.joints));
            CHECK(same_bits(ma.weights, mb.weights));
            REQUIRE(ma.indices.size() == mb.indices.size());
            std::size_t different = 0;
            for (std::size_t t = 0; t < ma.indices.size(); t += 3) {
                bool same = false;
                for (int r = 0; r < 3; ++r)
                    same |= ma.indices[t] == mb.indices[t + std::size_t(r)] &&
                            ma.indices[t + 1] == mb.indices[t + std::size_t((r + 1) % 3)] &&
                            ma.indices[t + 2] == mb.indices[t + std::size_t((r + 2) % 3)];
                different += !same;
            }
            CHECK(different == 0);
        }
        const anim::PoseBatch pa = sample_all(a, 37), pb = sample_all(b, 37);
        CHECK(same_bits(pa.model, pb.model));
        CHECK(same_bits(pa.skinning, pb.skinning));
    }
}

TEST_CASE("gltfpack -cc: the filtered file samples within its measured bound of the unfiltered -c file",
          "[import][pipeline]") {
    // Measured values: the INFO lines on failure, and docs (the glTF section of the README).
    // The QUATERNION filter stores 3 components in 12 bits (gltfpack's default -ar 12) where
    // the unfiltered file stores normalized SHORTs rounded to 12 bits: two roundings of one
    // rotation, each up to half a step (2/4095 / 2) in 3 components, whose angle is twice the
    // vector part's error: 2·√3·4.9e-4 ≈ 1.7e-3 rad bounds their difference.
    const double rotation_bound = 1.7e-3;
    for (const char* model : skinned_models) {
        INFO(model);
        const std::string plain = gltfpack_file(model, "c"), filtered = gltfpack_file(model, "cc");
        if (plain.empty() || filtered.empty()) return;
        const gltf::Asset a = gltf::load(plain), b = gltf::load(filtered);
        CHECK(b.encodings.meshopt_views.count("ATTRIBUTES QUATERNION") == 1);
        CHECK(b.encodings.meshopt_views.count("ATTRIBUTES OCTAHEDRAL") == 1);
        const anim::PoseBatch pa = sample_all(a, 37), pb = sample_all(b, 37);
        REQUIRE(pa.local.size() == pb.local.size());
        double worst_rotation = 0, worst_position = 0, reach = 0;
        for (std::size_t i = 0; i < pa.local.size(); ++i) {
            worst_rotation = std::max(worst_rotation, rotation_angle(pa.local[i].rotation, pb.local[i].rotation));
            const glm::dvec3 ta(pa.model[i].rows[0].w, pa.model[i].rows[1].w, pa.model[i].rows[2].w);
            const glm::dvec3 tb(pb.model[i].rows[0].w, pb.model[i].rows[1].w, pb.model[i].rows[2].w);
            worst_position = std::max(worst_position, glm::length(ta - tb));
            reach = std::max(reach, glm::length(ta - glm::dvec3(pa.model[0].rows[0].w, pa.model[0].rows[1].w,
                                                               pa.model[0].rows[2].w)));
        }
        INFO("worst rotation " << worst_rotation << " rad, worst model-space position " << worst_position
                               << " (reach " << reach << ")");
        CHECK(worst_rotation <= rotation_bound);
        // A joint's position moves by at most its chain's rotation errors times the reach.
        CHECK(worst_position <= 2 * rotation_bound * reach);
        // The vertices are reordered, but positions and texture coordinates are not filtered: each
        // vertex of -cc has one of -c with the same bits, whose normal (unfiltered: normalized
        // BYTEs) is within two 8-bit roundings of the OCTAHEDRAL one, 2·√2/127 rad.
        REQUIRE(a.meshes.size() == b.meshes.size());
        for (std::size_t m = 0; m < a.meshes.size(); ++m) {
            const auto &ma = a.meshes[m], &mb = b.meshes[m];
            REQUIRE(ma.positions.size() == mb.positions.size());
            auto key = [](const anim::Mesh& mesh, std::size_t v) {
                std::array<float, 5> k{mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z, 0, 0};
                if (!mesh.texcoords.empty()) k[3] = mesh.texcoords[v].x, k[4] = mesh.texcoords[v].y;
                return k;
            };
            std::multimap<std::array<float, 5>, std::size_t> by_key;
            for (std::size_t v = 0; v < ma.positions.size(); ++v) by_key.emplace(key(ma, v), v);
            std::size_t unmatched = 0;
            double worst_normal = 0;
            for (std::size_t v = 0; v < mb.positions.size(); ++v) {
                const auto [lo, hi] = by_key.equal_range(key(mb, v));
                if (lo == hi) {
                    ++unmatched;
                    continue;
                }
                double best = 10;
                const glm::dvec3 nb = glm::normalize(glm::dvec3(mb.normals[v]));
                for (auto it = lo; it != hi; ++it) {
                    const glm::dvec3 na = glm::normalize(glm::dvec3(ma.normals[it->second]));
                    best = std::min(best, std::atan2(glm::length(glm::cross(na, nb)), glm::dot(na, nb)));
                }
                worst_normal = std::max(worst_normal, best);
            }
            INFO("worst normal " << worst_normal << " rad");
            CHECK(unmatched == 0);
            CHECK(worst_normal <= 2 * std::sqrt(2.0) / 127);
        }
    }
}

TEST_CASE("gltfpack -kn -ar 16 -at 16 -as 16: rotations at its resampled keys match the float original, joints by name",
          "[import][pipeline]") {
    for (const char* model : skinned_models) {
        INFO(model);
        const std::string original = shared_model(model), packed = gltfpack_file(model, "kn16");
        if (original.empty() || packed.empty()) return;
        const gltf::Asset a = gltf::load(original), b = gltf::load(packed);
        REQUIRE(a.clips.size() == b.clips.size());
        // gltfpack resamples every channel at 30 Hz; its keys are the original sampled there, then
        // quantized to 16-bit SHORTs: half a step, 1/65534, in each of 4 components, an angle of
        // at most 2·2·(1/65534) = 6.1e-5 rad (plus float32 sampling, 1e-6).
        const double bound = 4.0 / 65534 + 1e-6;
        double worst = 0;
        std::size_t compared = 0;
        for (std::size_t c = 0; c < b.clips.size(); ++c)
            for (const anim::Track& t : b.clips[c].tracks) {
                if (t.path != anim::TrackPath::rotation) continue;
                const std::string& name = b.skeleton.joint_names[std::size_t(t.joint)];
                const auto it = std::find(a.skeleton.joint_names.begin(), a.skeleton.joint_names.end(), name);
                REQUIRE(it != a.skeleton.joint_names.end());
                const auto ja = std::size_t(it - a.skeleton.joint_names.begin());
                anim::AnimationSet sa{{a.skeleton}, a.clips}, sb{{b.skeleton}, b.clips};
                std::vector<anim::Instance> in;
                for (float time : t.times) in.push_back({0, std::uint32_t(c), time, anim::WrapMode::clamp});
                const anim::PoseBatch pa = anim::sample_cpu(sa, in), pb = anim::sample_cpu(sb, in);
                for (std::size_t i = 0; i < in.size(); ++i) {
                    const glm::quat qa = pa.local[pa.first_joint[i] + ja].rotation;
                    const glm::quat qb = pb.local[pb.first_joint[i] + std::size_t(t.joint)].rotation;
                    worst = std::max(worst, rotation_angle(qa, qb));
                    ++compared;
                }
            }
        INFO("worst " << worst << " rad over " << compared << " keys");
        CHECK(compared > 30);
        CHECK(worst <= bound);
    }
}

TEST_CASE("gltfpack's quantized skinned meshes: dequantized by the inverse bind matrices, within the quantization step of the float file",
          "[import][pipeline]") {
    // Each stored coordinate is off by at most half a unit, so a vertex by at most √3/2 of the
    // unit's length in bind space; the float file's positions are float32 (1e-7 relative).
    for (const char* model : skinned_models)
        for (const char* variant : {"default", "kn16", "c", "cc"}) {
            INFO(model << " " << variant);
            const std::string original = shared_model(model), packed = gltfpack_file(model, variant);
            if (original.empty() || packed.empty()) return;
            const gltf::Asset a = gltf::load(original), b = gltf::load(packed);
            CHECK(b.encodings.quantized.count("POSITION UNSIGNED_SHORT") == 1);
            const Dequantized dq = dequantize(a, b);
            CHECK(dq.disagreement < 1e-5);  // one D for every joint: the IBMs carry it
            std::vector<glm::dvec3> float_points;
            double extent = 0;
            for (const auto& m : a.meshes)
                for (const glm::vec3& p : m.positions) {
                    float_points.emplace_back(p);
                    extent = std::max(extent, double(glm::length(p)));
                }
            const double bound = std::sqrt(3.0) / 2 * dq.unit + 2e-7 * extent;
            // gltfpack reorders (and may merge) vertices: each vertex of either file has one of the
            // other within the bound.
            double worst = 0, worst_back = 0;
            for (const auto& p : dq.points) worst = std::max(worst, nearest(p, float_points));
            for (const auto& p : float_points) worst_back = std::max(worst_back, nearest(p, dq.points));
            INFO("worst " << worst << ", back " << worst_back << ", bound " << bound << " (unit " << dq.unit << ")");
            CHECK(worst <= bound);
            CHECK(worst_back <= bound);
        }
}
