// Morph targets and weights channels: hand-made files (deltas in float, quantized and sparse;
// mesh, node and channel weights; JOINTS_1), the refusals that name the accessor, and the shared
// morph models' float64 references (reference_weights.csv) through the CPU sampler.
#include "import/gltf_writer.hpp"

#include <quatvk/animation.hpp>
#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gltf = quatvk::gltf;
namespace anim = quatvk::anim;
using quatvk::test::GltfWriter;
using quatvk::test::load_error;
using Catch::Matchers::Contains;

namespace {

constexpr int UBYTE = 5121, SHORT = 5122, FLOAT = 5126;

// Node 0 holds mesh 0: one triangle with two morph targets. Target 0 moves vertex 1 by (0, 2, 0)
// in float and turns its normal; target 1 is a sparse, normalized-SHORT POSITION delta of vertex 2
// (16383 / 32767 ≈ 0.499985 in x). mesh.weights [0.5, 0.25]; animation 0 drives the weights
// LINEAR from (0, 1) at 0 s to (1, 0) at 2 s.
GltfWriter morph_triangle() {
    GltfWriter w;
    w.add_node({{"name", "morphed"}, {"mesh", 0}});
    const int pos = w.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    const int nrm = w.add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
    const int d0 = w.add_floats({0, 0, 0, 0, 2, 0, 0, 0, 0}, "VEC3");
    const int n0 = w.add_floats({0, 0, 0, 1, 0, -1, 0, 0, 0}, "VEC3");
    // Sparse: no bufferView (zeros) with one substituted element, vertex 2.
    const std::vector<std::uint8_t> index = {2};
    const std::vector<std::int16_t> value = {16383, 0, 0};
    const int iv = w.add_view(index.data(), index.size());
    const int vv = w.add_view(value.data(), value.size() * 2);
    w.j["accessors"].push_back({{"componentType", SHORT},
                                {"normalized", true},
                                {"count", 3},
                                {"type", "VEC3"},
                                {"sparse",
                                 {{"count", 1},
                                  {"indices", {{"bufferView", iv}, {"componentType", UBYTE}}},
                                  {"values", {{"bufferView", vv}}}}}});
    const int d1 = int(w.j["accessors"].size()) - 1;
    w.j["meshes"] = {{{"name", "tri"},
                      {"weights", {0.5, 0.25}},
                      {"primitives",
                       {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
                         {"targets", {{{"POSITION", d0}, {"NORMAL", n0}}, {{"POSITION", d1}}}}}}}}};
    w.j["extensionsUsed"] = {"KHR_mesh_quantization"};
    w.j["extensionsRequired"] = {"KHR_mesh_quantization"};
    const int t = w.add_floats({0, 2}, "SCALAR");
    const int k = w.add_floats({0, 1, 1, 0}, "SCALAR");
    w.add_animation({{0, "weights", t, k}}, "blink");
    return w;
}

}  // namespace

TEST_CASE("morph targets import: deltas in float and sparse quantized, mesh weights as defaults, weights channels as tracks",
          "[import][morph]") {
    const gltf::Asset a = gltf::load(morph_triangle().write_glb("morph.glb"));
    REQUIRE(a.meshes.size() == 1);
    const anim::Mesh& m = a.meshes[0];
    CHECK_FALSE(m.skinned);
    CHECK(m.file_normals);
    CHECK(m.mesh == 0);
    CHECK(m.primitive == 0);
    CHECK(m.node_joint == 0);
    REQUIRE(m.targets.size() == 2);
    CHECK(m.targets[0].positions == std::vector<glm::vec3>{{0, 0, 0}, {0, 2, 0}, {0, 0, 0}});
    CHECK(m.targets[0].normals == std::vector<glm::vec3>{{0, 0, 0}, {1, 0, -1}, {0, 0, 0}});
    CHECK(m.targets[0].tangents.empty());
    REQUIRE(m.targets[1].positions.size() == 3);
    CHECK(m.targets[1].positions[2].x == Approx(16383.0 / 32767.0).epsilon(1e-7));
    CHECK(m.targets[1].positions[0] == glm::vec3(0));
    CHECK(m.targets[1].normals.empty());
    CHECK(m.default_weights == std::vector<float>{0.5f, 0.25f});
    REQUIRE(a.skeleton.morph_slots.size() == 1);
    CHECK(a.skeleton.morph_slots[0].joint == 0);
    CHECK(a.skeleton.weight_count() == 2);
    REQUIRE(a.clips.size() == 1);
    REQUIRE(a.clips[0].weight_tracks.size() == 1);
    const anim::WeightTrack& w = a.clips[0].weight_tracks[0];
    CHECK(w.targets == 2);
    CHECK(w.source_channel == 0);
    CHECK(w.values == std::vector<float>{0, 1, 1, 0});
    CHECK(a.animations[0].weights_channels == 1);
    CHECK(a.clips[0].end_time == 2.0f);
    CHECK(a.notes.empty());

    // Sampled: at 0.5 s a quarter of the way, by hand (0.25, 0.75); past the end the last key.
    anim::AnimationSet set{{a.skeleton}, a.clips};
    const std::vector<anim::Instance> at = {{0, 0, 0.5f}, {0, 0, 5.0f}};
    const anim::PoseBatch p = anim::sample_cpu(set, at);
    REQUIRE(p.weights.size() == 4);
    CHECK(p.first_weight == std::vector<std::uint32_t>{0, 2});
    CHECK(p.weights[0] == Approx(0.25f).margin(1e-7));
    CHECK(p.weights[1] == Approx(0.75f).margin(1e-7));
    CHECK(p.weights[2] == 1.0f);
    CHECK(p.weights[3] == 0.0f);
}

TEST_CASE("node weights override the mesh's, and without a channel the defaults are sampled", "[import][morph]") {
    GltfWriter w = morph_triangle();
    w.j["nodes"][0]["weights"] = {0.125, 1.5};
    w.j.erase("animations");
    const gltf::Asset a = gltf::load(w.write_gltf("morph_node_weights.gltf"));
    REQUIRE(a.skeleton.morph_slots.size() == 1);
    CHECK(a.skeleton.morph_slots[0].defaults == std::vector<float>{0.125f, 1.5f});
    CHECK(a.meshes[0].default_weights == std::vector<float>{0.125f, 1.5f});
    GltfWriter none = morph_triangle();
    none.j["meshes"][0].erase("weights");
    CHECK(gltf::load(none.write_gltf("morph_no_weights.gltf")).skeleton.morph_slots[0].defaults ==
          std::vector<float>{0.0f, 0.0f});
    // A clip without a weights channel samples the defaults (a translation animation here).
    const int t = w.add_floats({0, 1}, "SCALAR");
    const int tr = w.add_floats({0, 0, 0, 1, 1, 1}, "VEC3");
    w.add_animation({{0, "translation", t, tr}});
    const gltf::Asset b = gltf::load(w.write_gltf("morph_defaults.gltf"));
    anim::AnimationSet set{{b.skeleton}, b.clips};
    const std::vector<anim::Instance> at = {{0, 0, 0.5f}};
    CHECK(anim::sample_cpu(set, at).weights == std::vector<float>{0.125f, 1.5f});
}

TEST_CASE("STEP and CUBICSPLINE weights channels", "[import][morph]") {
    for (const char* interp : {"STEP", "CUBICSPLINE"}) {
        GltfWriter w = morph_triangle();
        w.j.erase("animations");
        const int t = w.add_floats({0, 2}, "SCALAR");
        const bool cubic = std::string(interp) == "CUBICSPLINE";
        // CUBICSPLINE: per key in-tangents (2), values (2), out-tangents (2).
        const int k = cubic ? w.add_floats({0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0}, "SCALAR")
                            : w.add_floats({0, 1, 1, 0}, "SCALAR");
        w.add_animation({{0, "weights", t, k, interp}});
        const gltf::Asset a = gltf::load(w.write_glb("morph_interp.glb"));
        anim::AnimationSet set{{a.skeleton}, a.clips};
        const std::vector<anim::Instance> at = {{0, 0, 0.5f}};
        const anim::PoseBatch p = anim::sample_cpu(set, at);
        INFO(interp);
        if (!cubic) {
            CHECK(p.weights == std::vector<float>{0.0f, 1.0f});
        } else {
            // Hermite with zero tangents at u = 1/4: h00 = 2u³ − 3u² + 1 = 0.84375, h01 = 0.15625.
            CHECK(p.weights[0] == Approx(0.15625).margin(1e-7));
            CHECK(p.weights[1] == Approx(0.84375).margin(1e-7));
        }
    }
}

TEST_CASE("malformed morph and skin data is refused with one line naming the accessor", "[import][morph]") {
    auto refused = [](const GltfWriter& w, const std::string& name, const std::string& what) {
        const std::string msg = load_error(w.write_gltf(name));
        INFO(msg);
        CHECK(msg.find('\n') == std::string::npos);
        CHECK_THAT(msg, Contains(what));
    };
    {  // a second primitive with another target count
        GltfWriter w = morph_triangle();
        nlohmann::json p = w.j["meshes"][0]["primitives"][0];
        p["targets"].erase(1);
        w.j["meshes"][0]["primitives"].push_back(p);
        refused(w, "morph_prims.gltf", "mesh 0 primitive 1 has 1 morph targets, primitive 0 has 2");
    }
    {
        GltfWriter w = morph_triangle();
        w.j["meshes"][0]["weights"] = {0.5};
        refused(w, "morph_mesh_weights.gltf", "mesh 0 has 1 weights for 2 morph targets");
    }
    {
        GltfWriter w = morph_triangle();
        w.j["nodes"][0]["weights"] = {0.5, 0.5, 0.5};
        refused(w, "morph_node_weights.gltf", "node 0 has 3 weights for the 2 morph targets of mesh 0");
    }
    {  // a channel of 3 weights a key for 2 targets
        GltfWriter w = morph_triangle();
        w.j.erase("animations");
        const int t = w.add_floats({0, 2}, "SCALAR");
        const int k = w.add_floats({0, 1, 1, 0, 1, 1}, "SCALAR");
        w.add_animation({{0, "weights", t, k}});
        refused(w, "morph_channel.gltf", "output accessor " + std::to_string(k) + " has 6 weights for 2 LINEAR keys");
    }
    {
        GltfWriter w = morph_triangle();
        w.add_node({{"name", "plain"}});
        w.j.erase("animations");
        const int t = w.add_floats({0, 2}, "SCALAR");
        const int k = w.add_floats({0, 1}, "SCALAR");
        w.add_animation({{1, "weights", t, k}});
        refused(w, "morph_no_mesh.gltf", "weights channel of node 1, which has no mesh with morph targets");
    }
    {  // a NaN delta, named by its accessor
        GltfWriter w = morph_triangle();
        const int nan = w.add_floats({0, 0, 0, std::nanf(""), 0, 0, 0, 0, 0}, "VEC3");
        w.j["meshes"][0]["primitives"][0]["targets"][1]["POSITION"] = nan;
        refused(w, "morph_nan.gltf", "mesh 0 primitive 0 target 1 POSITION accessor " + std::to_string(nan) +
                                         ": vertex 1 is not finite");
    }
    {  // a delta accessor of another count than POSITION
        GltfWriter w = morph_triangle();
        const int short_delta = w.add_floats({0, 0, 0}, "VEC3");
        w.j["meshes"][0]["primitives"][0]["targets"][0]["NORMAL"] = short_delta;
        refused(w, "morph_count.gltf", "target 0 NORMAL accessor " + std::to_string(short_delta) + " has another count");
    }
}

namespace {

// Joint nodes 0 and 1, node 2 holds a skinned triangle (mesh 0, skin 0 over nodes 0 and 1).
GltfWriter skinned_triangle(const std::vector<std::uint8_t>& joints, const std::vector<float>& weights,
                            const std::vector<std::uint8_t>& joints1 = {}, const std::vector<float>& weights1 = {}) {
    GltfWriter w;
    w.add_node({{"name", "a"}, {"children", {1}}});
    w.add_node({{"name", "b"}, {"translation", {0, 1, 0}}});
    w.add_node({{"mesh", 0}, {"skin", 0}});
    nlohmann::json attributes = {{"POSITION", w.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3")},
                                 {"JOINTS_0", w.add_ints(joints, UBYTE, "VEC4", false)},
                                 {"WEIGHTS_0", w.add_floats(weights, "VEC4")}};
    if (!joints1.empty()) attributes["JOINTS_1"] = w.add_ints(joints1, UBYTE, "VEC4", false);
    if (!weights1.empty()) attributes["WEIGHTS_1"] = w.add_floats(weights1, "VEC4");
    w.j["meshes"] = {{{"primitives", {{{"attributes", attributes}}}}}};
    w.j["skins"] = {{{"joints", {0, 1}}}};
    return w;
}

}  // namespace

TEST_CASE("eight influences (JOINTS_1, WEIGHTS_1) import, and zero-sum and out-of-range influences are refused",
          "[import][morph][skin]") {
    const std::vector<std::uint8_t> j0 = {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
    const std::vector<float> w0 = {0.5f, 0.25f, 0, 0, 1, 0, 0, 0, 0.5f, 0, 0, 0};
    const std::vector<std::uint8_t> j1 = {1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
    const std::vector<float> w1 = {0.25f, 0, 0, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0};
    const gltf::Asset a = gltf::load(skinned_triangle(j0, w0, j1, w1).write_glb("eight.glb"));
    REQUIRE(a.meshes.size() == 1);
    const anim::Mesh& m = a.meshes[0];
    CHECK(m.skinned);
    CHECK(m.influences() == 8);
    CHECK(m.node_joint == 2);
    CHECK(m.joints[0] == glm::uvec4(0, 1, 0, 0));
    CHECK(m.joints1[0] == glm::uvec4(1, 0, 0, 0));
    CHECK(m.weights1[2] == glm::vec4(0.5f, 0, 0, 0));
    CHECK(gltf::load(skinned_triangle(j0, w0).write_glb("four.glb")).meshes[0].influences() == 4);

    auto refused = [](const GltfWriter& w, const std::string& name, const std::string& what) {
        const std::string msg = load_error(w.write_gltf(name));
        INFO(msg);
        CHECK(msg.find('\n') == std::string::npos);
        CHECK_THAT(msg, Contains(what));
    };
    std::vector<float> zero = w0;
    zero[4] = 0;
    refused(skinned_triangle(j0, zero), "zero_sum.gltf", "mesh 0 primitive 0 WEIGHTS_0 accessor 2: the weights of vertex 1 sum to 0");
    std::vector<float> negative = w0;
    negative[1] = -0.25f;
    refused(skinned_triangle(j0, negative), "negative.gltf", "WEIGHTS_0 accessor 2: vertex 0 has a weight that is negative");
    std::vector<std::uint8_t> far = j0;
    far[9] = 7;
    refused(skinned_triangle(far, w0), "far_joint.gltf", "JOINTS_0 accessor 1: vertex 2 names skin joint 7 (the skin has 2)");
    refused(skinned_triangle(j0, w0, j1), "half_set.gltf", "has JOINTS_1 without WEIGHTS_1");
}

// ---------------------------------------------------------------------------------------------
// The shared morph models against their float64 references
// ---------------------------------------------------------------------------------------------
namespace {

const std::filesystem::path shared_dir = std::filesystem::path(QUATVK_SOURCE_DIR) / ".." / "shared" / "gltf";

struct WeightRow {
    int animation, channel, node;
    double time;
    std::vector<double> w;
};

std::vector<WeightRow> read_weights(const std::filesystem::path& file) {
    std::ifstream f(file);
    std::string line;
    std::getline(f, line);  // header
    std::vector<WeightRow> rows;
    while (std::getline(f, line)) {
        std::stringstream s(line);
        std::string cell;
        WeightRow r;
        std::getline(s, cell, ',');
        r.animation = std::stoi(cell);
        std::getline(s, cell, ',');
        r.channel = std::stoi(cell);
        std::getline(s, cell, ',');
        r.node = std::stoi(cell);
        std::getline(s, cell, ',');
        r.time = std::stod(cell);
        while (std::getline(s, cell, ',')) r.w.push_back(std::stod(cell));
        rows.push_back(std::move(r));
    }
    return rows;
}

}  // namespace

// Tolerance: 1e-6 absolute per weight (weights are O(1); a float32 sampler is within a few float
// roundings of the float64 lerp, and the times 0.1, 0.37, 1.733 are not floats). Measured maxima
// are printed.
TEST_CASE("shared morph models: sampled weights match reference_weights.csv (float64) within 1e-6", "[import][morph][shared]") {
    if (!std::filesystem::is_directory(shared_dir)) {
        WARN("skipped: " << shared_dir.string() << " is absent (the glTF sample models are not part of the project)");
        return;
    }
    const std::pair<const char*, const char*> models[] = {{"AnimatedMorphCube", "AnimatedMorphCube.glb"},
                                                          {"SimpleMorph", "SimpleMorph.gltf"},
                                                          {"MorphStressTest", "MorphStressTest.glb"}};
    for (const auto& [dir, file] : models) {
        const gltf::Asset a = gltf::load((shared_dir / dir / file).string());
        const std::vector<WeightRow> rows = read_weights(shared_dir / dir / "reference_weights.csv");
        REQUIRE_FALSE(rows.empty());
        anim::AnimationSet set{{a.skeleton}, a.clips};
        double worst = 0;
        for (const WeightRow& r : rows) {
            const std::vector<anim::Instance> at = {{0, std::uint32_t(r.animation), float(r.time)}};
            const anim::PoseBatch p = anim::sample_cpu(set, at);
            const std::ptrdiff_t slot = a.skeleton.weight_offset(a.joint_of_node[std::size_t(r.node)]);
            REQUIRE(slot >= 0);
            // The channel is the one the file names (source_channel), driving this node.
            bool found = false;
            for (const anim::WeightTrack& t : a.clips[std::size_t(r.animation)].weight_tracks)
                found = found || (t.source_channel == r.channel && t.joint == a.joint_of_node[std::size_t(r.node)]);
            CHECK(found);
            REQUIRE(p.weights.size() >= std::size_t(slot) + r.w.size());
            for (std::size_t k = 0; k < r.w.size(); ++k) {
                const double e = std::abs(double(p.weights[std::size_t(slot) + k]) - r.w[k]);
                worst = std::max(worst, e);
                CHECK(e <= 1e-6);
            }
        }
        WARN("reference_weights.csv " << dir << ": " << rows.size() << " rows, max |Δw| " << worst);
    }
}

// The fuzz seeds of morph and skin data (tests/fuzz/corpus/gltf, made by hand): the valid one
// loads with what it says it holds, each malformed one is refused with its one line.
TEST_CASE("the morph and skin fuzz seeds: one valid file, four refused with the accessor named", "[import][morph][fuzz]") {
    const auto corpus = std::filesystem::path(QUATVK_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf";
    const gltf::Asset a = gltf::load((corpus / "skinned_morph.gltf").string());
    REQUIRE(a.meshes.size() == 1);
    CHECK(a.meshes[0].skinned);
    CHECK(a.meshes[0].influences() == 8);
    CHECK(a.meshes[0].targets.size() == 2);
    CHECK(a.meshes[0].default_weights == std::vector<float>{0.5f, 0.25f});  // the node's, over the mesh's
    REQUIRE(a.clips.size() == 1);
    REQUIRE(a.clips[0].weight_tracks.size() == 1);
    CHECK(a.clips[0].weight_tracks[0].interpolation == anim::Interpolation::cubic_spline);
    const std::pair<const char*, const char*> refused[] = {
        {"morph_weights_count.gltf", "mesh 0 has 1 weights for 2 morph targets"},
        {"skin_joint_range.gltf", "JOINTS_0 accessor 13: vertex 1 names skin joint 7 (the skin has 2)"},
        {"skin_zero_weights.gltf", "WEIGHTS_0 accessor 14 (with WEIGHTS_1): the weights of vertex 1 sum to 0"},
        {"morph_nan_delta.gltf", "target 0 POSITION accessor 16: vertex 1 is not finite"}};
    for (const auto& [file, what] : refused) {
        const std::string msg = load_error((corpus / file).string());
        INFO(msg);
        CHECK(msg.find('\n') == std::string::npos);
        CHECK_THAT(msg, Contains(what));
    }
}
