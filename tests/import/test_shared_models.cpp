// The glTF sample models in ../shared/gltf (see its README.md): structure, and CPU sampling of
// every LINEAR rotation channel against reference_rotations.csv (float64 reference). Skipped with
// a visible warning where the folder is absent.
#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace gltf = quatvk::gltf;
namespace anim = quatvk::anim;

namespace {

const std::filesystem::path shared_dir = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";

bool have_shared() {
    if (std::filesystem::is_directory(shared_dir)) return true;
    WARN("skipped: " << shared_dir.string() << " is absent (the glTF sample models are not part of the project)");
    return false;
}

std::string model_path(const std::string& dir, const std::string& file) {
    return (shared_dir / dir / file).string();
}

struct RefRow {
    int animation, channel, node;
    double time;
    double q[4];  // x, y, z, w
};

std::vector<RefRow> read_reference(const std::string& dir) {
    std::ifstream f(shared_dir / dir / "reference_rotations.csv");
    std::vector<RefRow> rows;
    std::string line;
    std::getline(f, line);
    REQUIRE(line == "animation,channel,node,time,x,y,z,w");
    while (std::getline(f, line)) {
        if (line.empty()) continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream in(line);
        RefRow r{};
        in >> r.animation >> r.channel >> r.node >> r.time >> r.q[0] >> r.q[1] >> r.q[2] >> r.q[3];
        REQUIRE(in);
        rows.push_back(r);
    }
    return rows;
}

const anim::Track& track_of_channel(const anim::Clip& clip, int channel) {
    for (const auto& t : clip.tracks)
        if (t.source_channel == channel) return t;
    FAIL("no track for channel " << channel);
    throw 0;
}

// Local rotation of `node` in animation `a` at `time` (clamped), sampled by the CPU reference.
std::vector<glm::quat> sample_node(const gltf::Asset& asset, int a, int node, const std::vector<float>& times) {
    anim::AnimationSet set{{asset.skeleton}, asset.clips};
    std::vector<anim::Instance> inst;
    for (float t : times) inst.push_back({0, std::uint32_t(a), t, anim::WrapMode::clamp});
    anim::PoseBatch pose = anim::sample_cpu(set, inst);
    std::vector<glm::quat> out;
    for (std::size_t i = 0; i < times.size(); ++i)
        out.push_back(pose.local[pose.first_joint[i] + std::size_t(asset.joint_of_node[std::size_t(node)])].rotation);
    return out;
}

// Largest component difference between q and ±ref (q ≡ −q).
double diff_up_to_sign(const glm::quat& q, const double* ref) {
    double dot = q.x * ref[0] + q.y * ref[1] + q.z * ref[2] + q.w * ref[3];
    double s = dot < 0 ? -1 : 1;
    double d = std::abs(s * q.x - ref[0]);
    d = std::max(d, std::abs(s * q.y - ref[1]));
    d = std::max(d, std::abs(s * q.z - ref[2]));
    d = std::max(d, std::abs(s * q.w - ref[3]));
    return d;
}

struct ModelInfo {
    const char* dir;
    const char* file;
    std::size_t nodes;
    int depth;
    std::size_t animations;
    std::size_t linear_rotation_channels;
};
const ModelInfo models[] = {
    {"InterpolationTest", "InterpolationTest.glb", 12, 1, 9, 1},
    {"BoxAnimated", "BoxAnimated.glb", 4, 3, 1, 1},
    {"AnimatedTriangle", "AnimatedTriangle.gltf", 1, 1, 1, 1},
    {"CesiumMan", "CesiumMan.glb", 22, 8, 1, 19},
    {"RiggedFigure", "RiggedFigure.glb", 22, 8, 1, 19},
    {"RecursiveSkeletons", "RecursiveSkeletons.glb", 924, 30, 1, 840},
};

// Reference tolerance: the CSV is float64; the sampler is float32 with float32 times (0.1 and
// 1.733 are not exact in float32). Measured maximum over all six models: see the printed line.
constexpr double reference_tolerance = 2e-6;

}  // namespace

TEST_CASE("shared models: CPU sampling of every LINEAR rotation channel matches reference_rotations.csv") {
    if (!have_shared()) return;
    const double requested[6] = {0, 0.1, 0.37, 0.5, 1.0, 1.733};
    for (const ModelInfo& m : models) {
        const std::string path = model_path(m.dir, m.file);
        INFO(path);
        gltf::Asset asset = gltf::load(path);
        std::vector<RefRow> rows = read_reference(m.dir);
        REQUIRE(rows.size() == 7 * m.linear_rotation_channels);
        anim::AnimationSet set{{asset.skeleton}, asset.clips};
        // One instance per distinct (animation, time): every joint of it is sampled at once.
        std::vector<anim::Instance> inst;
        std::map<std::pair<int, float>, std::size_t> instance_of;
        std::vector<std::size_t> row_instance(rows.size());
        for (std::size_t i = 0; i < rows.size(); ++i) {
            // Rows come in sevens: t = 0, 0.1, 0.37, 0.5, 1.0, 1.733 s and the channel's last key.
            float t = i % 7 < 6 ? float(requested[i % 7]) : float(rows[i].time);
            auto [it, fresh] = instance_of.emplace(std::pair{rows[i].animation, t}, inst.size());
            if (fresh) inst.push_back({0, std::uint32_t(rows[i].animation), t, anim::WrapMode::clamp});
            row_instance[i] = it->second;
        }
        anim::PoseBatch pose = anim::sample_cpu(set, inst);
        double max_diff = 0, max_angle = 0;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const RefRow& r = rows[i];
            INFO("row " << i + 2 << ": animation " << r.animation << " channel " << r.channel << " t " << r.time);
            REQUIRE(std::size_t(r.animation) < asset.clips.size());
            const anim::Clip& clip = asset.clips[std::size_t(r.animation)];
            const anim::Track& track = track_of_channel(clip, r.channel);
            CHECK(track.path == anim::TrackPath::rotation);
            CHECK(track.interpolation == anim::Interpolation::linear);
            CHECK(asset.node_of_joint[std::size_t(track.joint)] == r.node);
            // The CSV's time column is the time after clamping to the clip's range.
            const std::size_t k = row_instance[i];
            CHECK(anim::clip_time(clip, inst[k].time, anim::WrapMode::clamp) == float(r.time));
            glm::quat q = pose.local[pose.first_joint[k] + std::size_t(track.joint)].rotation;
            double d = diff_up_to_sign(q, r.q);
            max_diff = std::max(max_diff, d);
            max_angle = std::max(max_angle, quatvk::angle_between(glm::dquat(q), glm::dquat(r.q[3], r.q[0], r.q[1], r.q[2])));
            CHECK(d < reference_tolerance);
        }
        std::printf("reference_rotations.csv %-18s %5zu rows: max component difference (up to sign) %.3g, max rotation angle %.3g rad\n",
                    m.dir, rows.size(), max_diff, max_angle);
    }
}

TEST_CASE("shared models: structure") {
    if (!have_shared()) return;
    for (const ModelInfo& m : models) {
        const std::string path = model_path(m.dir, m.file);
        INFO(path);
        gltf::Asset asset = gltf::load(path);
        CHECK(asset.skeleton.joint_count() == m.nodes);
        CHECK(asset.joint_of_node.size() == m.nodes);
        CHECK(asset.node_of_joint.size() == m.nodes);
        CHECK(asset.skeleton.depth() == m.depth);
        CHECK(asset.clips.size() == m.animations);
        CHECK(asset.animations.size() == m.animations);
        for (std::size_t j = 0; j < m.nodes; ++j) {
            CHECK(asset.skeleton.parents[j] < int(j));
            CHECK(asset.joint_of_node[std::size_t(asset.node_of_joint[j])] == int(j));
        }
    }
    {
        gltf::Asset a = gltf::load(model_path("RecursiveSkeletons", "RecursiveSkeletons.glb"));
        CHECK(a.animations[0].rotation_channels == 840);
        CHECK(a.animations[0].min_keys == 3);
        CHECK(a.animations[0].max_keys == 3);
        CHECK(a.skeleton.inverse_bind.size() == 924);
        CHECK(a.clips[0].start_time == 0.0f);
        CHECK(a.clips[0].end_time == Approx(2.0));
    }
    {
        gltf::Asset a = gltf::load(model_path("CesiumMan", "CesiumMan.glb"));
        const auto& s = a.animations[0];
        CHECK(s.rotation_channels == 19);
        CHECK(s.translation_channels == 19);
        CHECK(s.scale_channels == 19);
        CHECK(s.linear_channels == 57);
        CHECK(s.min_keys == 48);
        CHECK(s.max_keys == 48);
        CHECK(a.skeleton.inverse_bind.size() == 22);
        // The clip starts at its first key, not at 0: t = 0 is clamped to it.
        CHECK(a.clips[0].start_time == Approx(0.04167).margin(1e-5));
        CHECK(a.clips[0].end_time == Approx(2.0).margin(1e-5));
        CHECK(anim::clip_time(a.clips[0], 0.0f, anim::WrapMode::clamp) == a.clips[0].start_time);
    }
    {
        gltf::Asset a = gltf::load(model_path("InterpolationTest", "InterpolationTest.glb"));
        int step = 0, linear = 0, cubic = 0;
        for (const auto& s : a.animations) {
            step += s.step_channels;
            linear += s.linear_channels;
            cubic += s.cubic_spline_channels;
        }
        CHECK(step == 3);
        CHECK(linear == 3);
        CHECK(cubic == 3);
        CHECK(a.clips[0].start_time == Approx(0.04167).margin(1e-5));  // the scale animations start later
        CHECK(a.clips[3].start_time == 0.0f);
        CHECK(a.clips[3].end_time == Approx(1.70833).margin(1e-5));
        CHECK(a.skeleton.inverse_bind.empty());
    }
    {
        gltf::Asset a = gltf::load(model_path("BoxAnimated", "BoxAnimated.glb"));
        CHECK(a.clips[0].start_time == 0.0f);
        CHECK(a.clips[0].end_time == Approx(3.70833).margin(1e-5));
        const anim::Track& r = track_of_channel(a.clips[0], 0);
        REQUIRE(r.path == anim::TrackPath::rotation);
        CHECK(r.times.front() == 1.25f);
        CHECK(r.times.back() == 2.5f);
    }
}

TEST_CASE("BoxAnimated: the 180° turn whose dot product is −4.5e-11 takes the shortest path") {
    if (!have_shared()) return;
    gltf::Asset a = gltf::load(model_path("BoxAnimated", "BoxAnimated.glb"));
    const anim::Track& r = track_of_channel(a.clips[0], 0);
    int node = a.node_of_joint[std::size_t(r.joint)];
    // Keys (−0, −0, −0, −1) at 1.25 s and (1, 0, 0, 4.49e−11) at 2.5 s: the dot is −4.49e−11 < 0, so
    // the second key is negated and the box turns through (−x) with w: at the midpoint the rotation
    // is ±(−0.7071, 0, 0, −0.7071), i.e. +90° about x. A sampler that treats the tiny dot as 0 (or
    // ignores its sign) turns the other way: ±(0.7071, 0, 0, −0.7071).
    auto q = sample_node(a, 0, node, {1.25f + 0.625f, 1.25f + 0.3125f, 0.0f, 3.7f});
    CHECK(q[0].x * q[0].w > 0);
    CHECK(std::abs(q[0].x) == Approx(std::sqrt(0.5)).margin(1e-6));
    CHECK(std::abs(q[0].w) == Approx(std::sqrt(0.5)).margin(1e-6));
    CHECK(q[1].x * q[1].w > 0);
    CHECK(std::abs(q[1].x) == Approx(std::sin(M_PI / 8)).margin(1e-6));
    // Before its first key (the clip starts at 0) and after its last, the channel holds its keys.
    CHECK(std::abs(q[2].w) == Approx(1).margin(1e-6));
    CHECK(std::abs(q[3].x) == Approx(1).margin(1e-6));
}

TEST_CASE("AnimatedTriangle: the sign flip of the last interval continues the spin") {
    if (!have_shared()) return;
    gltf::Asset a = gltf::load(model_path("AnimatedTriangle", "AnimatedTriangle.gltf"));
    // Keys 0°, 90°, 180°, 270°, 360° about z at t = 0, 0.25, 0.5, 0.75, 1. Between 270° (stored
    // (0, 0, .707, −.707)) and 360° (stored (0, 0, 0, 1)) the dot is −0.707: shortest path goes on
    // to 315° at t = 0.875, not back through 135°.
    auto q = sample_node(a, 0, 0, {0.875f, 0.625f, 0.125f});
    const double angles[3] = {315, 225, 45};
    for (int i = 0; i < 3; ++i) {
        INFO("expected " << angles[i] << "° about z");
        double h = angles[i] * M_PI / 360;
        double dot = q[std::size_t(i)].z * std::sin(h) + q[std::size_t(i)].w * std::cos(h);
        CHECK(std::abs(dot) == Approx(1).margin(1e-6));
        CHECK(std::abs(q[std::size_t(i)].x) < 1e-7);
        CHECK(std::abs(q[std::size_t(i)].y) < 1e-7);
    }
}

TEST_CASE("InterpolationTest: STEP and CUBICSPLINE rotations against hand computation from the keys") {
    if (!have_shared()) return;
    gltf::Asset a = gltf::load(model_path("InterpolationTest", "InterpolationTest.glb"));
    // Both channels have keys at 0, 0.41667, 0.875, 1.25, 1.70833 s about z (the file's values).
    const double times[5] = {0.0, 0.4166666567325592, 0.875, 1.25, 1.7083333730697632};
    const double z[5] = {-0.0, -0.3826834559440613, -0.7071068286895752, -0.9238795042037964, -1.0};
    const double w[5] = {1.0, 0.9238795638084412, 0.7071068286895752, 0.38268348574638367, -4.371138828673793e-08};

    SECTION("animation 3 'Step Rotation' (node 5): each key held until the next") {
        REQUIRE(a.clips[3].tracks.size() == 1);
        CHECK(a.clips[3].tracks[0].interpolation == anim::Interpolation::step);
        std::vector<float> t = {0.0f, 0.2f, 0.41666666f, 0.6f, 0.875f, 1.0f, 1.3f, 1.70833337f, 5.0f};
        std::vector<int> key = {0, 0, 1, 1, 2, 2, 3, 4, 4};
        auto q = sample_node(a, 3, 5, t);
        for (std::size_t i = 0; i < t.size(); ++i) {
            INFO("t = " << t[i] << " expects key " << key[i]);
            const double ref[4] = {0, 0, z[key[i]], w[key[i]]};
            CHECK(diff_up_to_sign(q[i], ref) < 1e-6);
        }
    }
    SECTION("animation 4 'CubicSpline Rotation' (node 6): glTF Hermite, tangents × interval, normalized") {
        REQUIRE(a.clips[4].tracks.size() == 1);
        CHECK(a.clips[4].tracks[0].interpolation == anim::Interpolation::cubic_spline);
        // (in-tangent, value, out-tangent) z and w per key, from the file.
        const double in_z[5] = {-0.0, -0.04789090156555176, -0.035464316606521606, -0.050318874418735504, -0.0};
        const double in_w[5] = {1.0, 0.9988526701927185, 0.9993709921836853, 0.9987332224845886, 1.0};
        const double* out_z = in_z;  // the file's out-tangents equal its in-tangents
        const double* out_w = in_w;
        std::vector<float> t = {0.1f, 0.3f, 0.6f, 0.875f, 1.0f, 1.5f, 1.70833337f};
        auto q = sample_node(a, 4, 6, t);
        for (std::size_t i = 0; i < t.size(); ++i) {
            std::size_t k = 0;
            while (k + 1 < 4 && times[k + 1] <= t[i]) ++k;
            if (t[i] >= times[4]) k = 3;
            double td = times[k + 1] - times[k];
            double u = std::min(1.0, (double(t[i]) - times[k]) / td);
            double u2 = u * u, u3 = u2 * u;
            double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
            double pz = h00 * z[k] + h10 * td * out_z[k] + h01 * z[k + 1] + h11 * td * in_z[k + 1];
            double pw = h00 * w[k] + h10 * td * out_w[k] + h01 * w[k + 1] + h11 * td * in_w[k + 1];
            double len = std::sqrt(pz * pz + pw * pw);
            const double ref[4] = {0, 0, pz / len, pw / len};
            INFO("t = " << t[i] << " interval " << k << " u = " << u << " expected z " << ref[2] << " w " << ref[3]);
            CHECK(diff_up_to_sign(q[i], ref) < 2e-6);
        }
    }
}

TEST_CASE("shared models: the skinned meshes of CesiumMan and RiggedFigure", "[import][shared][mesh]") {
    if (!std::filesystem::is_directory(shared_dir)) {
        WARN("skipped: " << shared_dir.string() << " is absent");
        return;
    }
    for (const char* name : {"CesiumMan", "RiggedFigure"}) {
        INFO(name);
        const gltf::Asset asset = gltf::load((shared_dir / name / (std::string(name) + ".glb")).string());
        REQUIRE_FALSE(asset.meshes.empty());
        for (const auto& m : asset.meshes) {
            const std::size_t n = m.positions.size();
            CHECK(n > 100);
            CHECK(m.normals.size() == n);
            CHECK(m.joints.size() == n);
            CHECK(m.weights.size() == n);
            CHECK(m.indices.size() % 3 == 0);
            CHECK(m.indices.size() >= n);
            for (std::uint32_t i : m.indices) REQUIRE(i < n);
            double worst = 0;
            for (std::size_t v = 0; v < n; ++v) {
                // Weights of a vertex sum to 1 (glTF requires it; stored here as 8- or 32-bit values).
                const glm::vec4 w = m.weights[v];
                worst = std::max(worst, std::abs(double(w.x + w.y + w.z + w.w) - 1.0));
                for (int k = 0; k < 4; ++k) REQUIRE(m.joints[v][k] < asset.skeleton.joint_count());
            }
            CHECK(worst < 1e-2);
        }
        // In the bind pose (every joint at its inverse bind's inverse), skinning is the identity:
        // model · inverse bind = I for a rest pose that matches the bind pose; here only that the
        // skinned vertices stay finite and near the skeleton at time 0.
        anim::AnimationSet set{{asset.skeleton}, asset.clips};
        const std::vector<anim::Instance> in = {{0, 0, 0.0f, anim::WrapMode::clamp}};
        const anim::PoseBatch pose = anim::sample_cpu(set, in);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const anim::Mat3x4& j : pose.model) {
            const glm::vec3 p(j.rows[0].w, j.rows[1].w, j.rows[2].w);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const float reach = glm::length(hi - lo);
        std::size_t outside = 0;
        const auto& m = asset.meshes.front();
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            glm::vec3 q(0.0f);
            for (int k = 0; k < 4; ++k) {
                const anim::Mat3x4& s = pose.skinning[m.joints[v][k]];
                const glm::vec4 p(m.positions[v], 1.0f);
                q += m.weights[v][k] * glm::vec3(glm::dot(s.rows[0], p), glm::dot(s.rows[1], p), glm::dot(s.rows[2], p));
            }
            REQUIRE(std::isfinite(q.x + q.y + q.z));
            outside += glm::distance(q, glm::clamp(q, lo, hi)) > 0.5f * reach;
        }
        CHECK(outside == 0);  // every skinned vertex within half the skeleton's size of its box
    }
}
